# Labelled spoken commands for benchmarks/commands.py.
#
# category: what a person means, by the thesis's four task categories (the Test Action Bank thesis, chapter 3):
#   pass (bring/hand an object to the user), move (help the user move an object, or move
#   one somewhere), feed (help the user eat or drink), support (support the user by the
#   arm: stand, sit, walk), or unclassified (no meaningful verb, not a task of the four,
#   not English: the thesis's "invalid command", asked again).
# grounded (optional): where the command names an item of domains/scenes/grocery.yaml, the
#   class the grounding's best candidates must all have; "ambiguous" when several classes
#   fit ("a can"); "unknown" when the noun names nothing in the store.
# source: thesis (chapter 3 / 5 examples) or written (phrasings, synonyms, polite forms,
#   commands without a verb, distractors) -- written before running the classifier.
commands:
  # ---- the thesis's own examples (sections 3.3.4 and 5.4)
  - {text: "Please give me a glass of water.", category: pass, source: thesis}
  - {text: "Can you pass me the newspaper?", category: pass, source: thesis}
  - {text: "Please bring me a cup of tea.", category: pass, source: thesis}
  - {text: "Give me an apple.", category: pass, source: thesis}
  - {text: "please bring me a glass of water", category: pass, source: thesis}
  - {text: "could you give me a pint of beer", category: pass, source: thesis}
  - {text: "please give me an apple", category: pass, source: thesis}
  - {text: "please give me a hamburger", category: pass, source: thesis}
  - {text: "give me some pizza", category: pass, source: thesis}
  - {text: "bring me some salad", category: pass, source: thesis}
  - {text: "please pass me a cup of tea", category: pass, source: thesis}
  - {text: "Could you help me stand up?", category: support, source: thesis}
  - {text: "Please help me sit down.", category: support, source: thesis}
  - {text: "Help me walk to the upstairs.", category: support, source: thesis}
  - {text: "Could you help me walk forward?", category: support, source: thesis}
  - {text: "please help me walk downstairs", category: support, source: thesis}
  - {text: "could you help me walk upstairs", category: support, source: thesis}
  - {text: "Please feed some pizza to me.", category: feed, source: thesis}
  - {text: "I need some water.", category: feed, source: thesis}
  - {text: "Could you help me drink my soup?", category: feed, source: thesis}
  - {text: "Could you feed some more rice to me?", category: feed, source: thesis}
  - {text: "Could you help me take this TV?", category: move, source: thesis}
  - {text: "Please help me move this bed.", category: move, source: thesis}
  - {text: "Help me carry this bucket of water.", category: move, source: thesis}
  - {text: "Let us take the fridge together.", category: move, source: thesis}
  - {text: "please help me carry this TV", category: move, source: thesis}
  - {text: "help me take this table", category: move, source: thesis}
  - {text: "bring a glass of water to me", category: pass, source: thesis}

  # ---- pass: items of the grocery store, varied phrasings
  - {text: "please bring me a coffee can", category: pass, grounded: CoffeeCan}
  - {text: "bring me the coffee can", category: pass, grounded: CoffeeCan}
  - {text: "give me a coffee can please", category: pass, grounded: CoffeeCan}
  - {text: "could you pass me the soup can", category: pass, grounded: SoupCan}
  - {text: "pass the cookie box to me", category: pass, grounded: CookieBox}
  - {text: "please hand me the tea box", category: pass, grounded: TeaBox}
  - {text: "would you hand me a mug", category: pass, grounded: Mug}
  - {text: "fetch me a water bottle", category: pass, grounded: WaterBottle}
  - {text: "fetch the juice bottle", category: pass, grounded: JuiceBottle}
  - {text: "bring me the cereal box", category: pass, grounded: CerealBox}
  - {text: "give me a snack can", category: pass, grounded: SnackCan}
  - {text: "please give me the chips tube", category: pass, grounded: ChipsTube}
  - {text: "can you bring me a soda can", category: pass, grounded: SodaCan}
  - {text: "I would like you to bring me the milk carton", category: pass, grounded: MilkCarton}
  - {text: "hand me some crisps", category: pass, grounded: ChipsTube}
  - {text: "pass me the biscuits", category: pass, grounded: CookieBox}
  - {text: "please fetch me a can of soda", category: pass, grounded: SodaCan}
  - {text: "bring me a can", category: pass, grounded: ambiguous}
  - {text: "give me a box", category: pass, grounded: ambiguous}
  - {text: "please bring me a bottle", category: pass, grounded: ambiguous}
  - {text: "give me the milk", category: pass, grounded: MilkCarton}
  - {text: "bring me some juice", category: pass, grounded: JuiceBottle}
  - {text: "could you please give me the mug", category: pass, grounded: Mug}
  - {text: "would you mind giving me the tea box", category: pass, grounded: TeaBox}
  - {text: "would you mind bringing me a soup can", category: pass, grounded: SoupCan}
  - {text: "can you hand over the cereal box", category: pass, grounded: CerealBox}
  - {text: "deliver a coffee can to me", category: pass, grounded: CoffeeCan}
  - {text: "please deliver the cookie box", category: pass, grounded: CookieBox}
  - {text: "bring over the water bottle", category: pass, grounded: WaterBottle}
  - {text: "kindly pass the salt", category: pass, grounded: unknown}
  - {text: "give me a unicorn", category: pass, grounded: unknown}
  - {text: "bring me the remote control", category: pass, grounded: unknown}
  - {text: "pass me my glasses", category: pass}
  - {text: "give me the book on the table", category: pass}
  - {text: "bring the newspaper to me", category: pass}
  - {text: "please bring me my phone", category: pass}
  - {text: "hand me that towel", category: pass}
  - {text: "could you pass the pepper", category: pass}
  - {text: "give me a pen", category: pass}
  - {text: "please give the letter to me", category: pass}
  - {text: "bring me two apples", category: pass}
  - {text: "give me the keys", category: pass}
  - {text: "fetch my slippers", category: pass}
  - {text: "Please, bring me the tools.", category: pass}
  - {text: "pass me the beer", category: pass}
  - {text: "can you give me a banana", category: pass}
  - {text: "bring me a bottle of milk", category: pass, grounded: MilkCarton}
  - {text: "GIVE ME THE SOUP CAN", category: pass, grounded: SoupCan}
  - {text: "  please   give me   the mug  ", category: pass, grounded: Mug}

  # ---- move: heavy things, together, somewhere
  - {text: "help me move the sofa", category: move}
  - {text: "please help me move this table to the kitchen", category: move}
  - {text: "could you help me carry the box upstairs", category: move}
  - {text: "carry the chair with me", category: move}
  - {text: "help me carry the suitcase", category: move}
  - {text: "let us move the wardrobe", category: move}
  - {text: "move the bed to the window", category: move}
  - {text: "please move the fridge a little", category: move}
  - {text: "help me take the desk outside", category: move}
  - {text: "take this box to the garage", category: move}
  - {text: "help me lift the box", category: move}
  - {text: "could you lift the table with me", category: move}
  - {text: "please help me push the sofa", category: move}
  - {text: "push the cart", category: move}
  - {text: "help me shift the bookcase", category: move}
  - {text: "carry the cereal box to the counter", category: move, grounded: CerealBox}
  - {text: "move the coffee can to the counter", category: move, grounded: CoffeeCan}
  - {text: "please move the soup can", category: move, grounded: SoupCan}
  - {text: "put the mug on the shelf", category: move, grounded: Mug}
  - {text: "put the tea box on the counter", category: move, grounded: TeaBox}
  - {text: "place the juice bottle on the counter", category: move, grounded: JuiceBottle}
  - {text: "carry the water bottle to the storage", category: move, grounded: WaterBottle}
  - {text: "move the chips tube to the display", category: move, grounded: ChipsTube}
  - {text: "help me transport the boxes", category: move}
  - {text: "let's carry the mattress together", category: move}
  - {text: "would you help me move the piano", category: move}
  - {text: "could you take the bin out", category: move}
  - {text: "help me drag the table", category: move}
  - {text: "please haul the crate", category: move}
  - {text: "we need to move the fridge", category: move}
  - {text: "move the box to the left", category: move}
  - {text: "help me raise the table", category: move}
  - {text: "carry these bags for me", category: move}
  - {text: "please carry the heavy box", category: move}
  - {text: "lift the crate onto the shelf", category: move}

  # ---- feed: eating and drinking
  - {text: "please feed me", category: feed}
  - {text: "feed me some soup", category: feed}
  - {text: "could you feed me some porridge", category: feed}
  - {text: "help me eat my dinner", category: feed}
  - {text: "help me eat the soup", category: feed}
  - {text: "please help me drink some water", category: feed}
  - {text: "I need my medicine", category: feed}
  - {text: "I need a drink of water", category: feed}
  - {text: "I want some soup", category: feed}
  - {text: "I would like to drink some juice", category: feed}
  - {text: "could you help me drink this tea", category: feed}
  - {text: "help me drink my milk", category: feed}
  - {text: "feed the soup to me slowly", category: feed}
  - {text: "please feed me the apple", category: feed}
  - {text: "I want to eat an apple", category: feed}
  - {text: "help me have my breakfast", category: feed}
  - {text: "spoon feed me the porridge", category: feed}
  - {text: "could you feed me", category: feed}
  - {text: "I need some food", category: feed}
  - {text: "let me drink some water", category: feed}
  - {text: "help me finish my soup", category: feed}
  - {text: "I need water", category: feed}
  - {text: "can you help me eat", category: feed}
  - {text: "help me to drink", category: feed}
  - {text: "please feed me some rice", category: feed}
  - {text: "I want a drink", category: feed}

  # ---- support: standing, sitting, walking
  - {text: "help me stand up", category: support}
  - {text: "please help me to stand", category: support}
  - {text: "could you help me get up", category: support}
  - {text: "help me sit", category: support}
  - {text: "I want to sit down", category: support}
  - {text: "please help me walk", category: support}
  - {text: "help me walk to the kitchen", category: support}
  - {text: "walk with me to the door", category: support}
  - {text: "could you support me", category: support}
  - {text: "please support me while I walk", category: support}
  - {text: "support my arm", category: support}
  - {text: "help me walk up the stairs", category: support}
  - {text: "help me walk down the stairs", category: support}
  - {text: "could you help me sit on the chair", category: support}
  - {text: "I need to stand up", category: support}
  - {text: "help me stand", category: support}
  - {text: "let me lean on you", category: support}
  - {text: "would you help me walk around the room", category: support}
  - {text: "help me walk backward", category: support}
  - {text: "please help me sit on the bed", category: support}
  - {text: "help me stroll in the garden", category: support}
  - {text: "assist me to stand up", category: support}
  - {text: "hold my arm while I walk", category: support}
  - {text: "help me rise from the chair", category: support}
  - {text: "walk me to the bathroom", category: support}
  - {text: "I'd like to sit down please", category: support}
  - {text: "help me step forward", category: support}
  - {text: "Could you help me walk a little?", category: support}

  # ---- object fragments (relabelled 2026-12-25, issue 31, docs/commands.md "Fragments"): a
  # person who says "Water please." means "bring me water"; these three were labelled
  # unclassified after the thesis's "invalid command". They are now read as the request with
  # its verb left out, by the same rule as "I'd like ...": pass, or feed when the object's
  # column of Table 3.1 allows feed ("water"); a container ("a glass of ...", "the coffee can") pass.
  - {text: "the coffee can", category: pass}
  - {text: "a glass of water", category: pass}
  - {text: "water please", category: feed}

  # ---- unclassified: no meaningful verb, distractors, not English
  - {text: "hello", category: unclassified}
  - {text: "hello robot", category: unclassified}
  - {text: "thank you", category: unclassified}
  - {text: "help me", category: unclassified}
  - {text: "could you", category: unclassified}
  - {text: "please", category: unclassified}
  - {text: "what time is it", category: unclassified}
  - {text: "sing me a song", category: unclassified}
  - {text: "tell me a joke", category: unclassified}
  - {text: "good morning", category: unclassified}
  - {text: "yes", category: unclassified}
  - {text: "no thanks", category: unclassified}
  - {text: "das ist ein Haus", category: unclassified}
  - {text: "je voudrais une pomme", category: unclassified}
  - {text: "xqzv plorf blick", category: unclassified}
  - {text: "the weather is nice today", category: unclassified}
  - {text: "my name is Anna", category: unclassified}
  - {text: "I am tired", category: unclassified}
  - {text: "where is the kitchen", category: unclassified}
  - {text: "read me the news", category: unclassified}
  - {text: "call my daughter", category: unclassified}
  - {text: "remind me about my appointment", category: unclassified}
  - {text: "what is on the shelf", category: unclassified}
