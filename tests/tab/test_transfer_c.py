"""Issue 31, sixth round: what set C (written for transfer) changed, on phrasings in no set.

* a verb the table and the mapping miss is read by its arguments when its most frequent sense
  is a physical action, though a rarer dominant sense is not ("steer": verb.motion, then
  verb.social);
* WordNet's sense counts and synset lookups are read once per process (the classification's
  median time), with the answers nltk gives.
"""

from nltk.corpus.reader.wordnet import WordNetCorpusReader

from tab import classify, wordnet
from tab.wordnet import dominant_senses, reader


def test_a_verb_whose_most_frequent_sense_is_motion_is_read_by_its_arguments():
    senses = dominant_senses("steer", "v", 0.25)
    assert senses[0].lexname() == "verb.motion" and {s.lexname() for s in senses} - {"verb.motion"}
    helped = classify("Could you steer me over to the piano stool?", learned=False)
    assert helped.category == "support"
    assert any(step.startswith("arguments: 'steer' is a physical action (verb.motion") for step in helped.steps)
    assert classify("Steer the trolley into the corner.", learned=False).category == "move"


def test_a_verb_whose_most_frequent_sense_is_not_physical_stays_rejected():
    assert dominant_senses("coax", "v", 0.25)[0].lexname() == "verb.communication"
    result = classify("Would you coax me into the armchair?", learned=False)
    assert result.category == "unclassified"
    assert not any(step.startswith("arguments") for step in result.steps)


def test_sense_counts_are_nltks_read_once():
    wn = reader()
    lemmas = [lem for s in WordNetCorpusReader.synsets(wn, "hold", "v") for lem in s.lemmas()]
    expected = [WordNetCorpusReader.lemma_count(wn, lem) for lem in lemmas]  # nltk's own search
    assert [lem.count() for lem in lemmas] == expected and sum(expected) > 0
    assert [lem.count() for lem in lemmas] == expected  # the second time from memory


def test_synset_lookups_are_nltks_and_each_caller_gets_its_own_list():
    wn = reader()
    first = wn.synsets("blanket", "n")
    assert first == WordNetCorpusReader.synsets(wn, "blanket", "n")
    first.clear()
    assert wn.synsets("blanket", "n") == WordNetCorpusReader.synsets(wn, "blanket", "n") != []


def test_a_full_cache_starts_again(monkeypatch):
    monkeypatch.setattr(wordnet, "_CACHE_ENTRIES", 2)
    cache: dict = {}
    for key in "abc":
        wordnet._remember(cache, key, key.upper())
    assert cache == {"c": "C"}
    wn = reader()
    for word in ("kettle", "teapot", "saucer"):
        assert wn.synsets(word, "n") == WordNetCorpusReader.synsets(wn, word, "n")


def test_food_sent_into_the_speaker_goes_by_mouth():
    fed = classify("Please tip a little porridge into me.", learned=False)
    assert fed.category == "feed"
    assert fed.steps[0].startswith("mouth: something goes 'into' the speaker ('me')")
    assert classify("Could you pour the cocoa into me slowly?", learned=False).category == "feed"


def test_into_a_place_or_onto_the_speaker_is_no_feeding():
    assert classify("Pour the cocoa into the mug.", learned=False).category == "move"
    assert classify("Help me into the bath.", learned=False).category == "support"
    assert not classify("Put the blanket over me.", learned=False).steps[0].startswith("mouth")


def test_the_speaker_moving_while_the_robot_acts_on_them_is_support():
    flanked = classify("Flank me while I amble to the garden gate.", learned=False)
    assert flanked.category == "support"
    assert flanked.steps[0].startswith("alongside: 'flank' 'me' while the speaker 'amble's")
    assert classify("Chaperone me as I wander down to the pond.", learned=False).category == "support"


def test_no_support_alongside_for_words_another_time_or_a_thing_given():
    for text in ("Tell me as I arrive.", "Tell me when I arrive.", "Give me the keys as I leave."):
        assert not any(step.startswith("alongside") for step in classify(text, learned=False).steps), text
    assert classify("Give me the keys as I leave.", learned=False).category == "pass"
