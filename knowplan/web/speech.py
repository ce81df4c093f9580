"""Spoken annotations: each action's sentence as a WAV file, by espeak-ng (paper IV, TTS).

The sentence is an action's annotation (``domains/pddl/*/annotations.yaml``, rendered by
``planners.task`` over KB ids). espeak-ng runs with an argv list and reads the text on
stdin, so no sentence is ever parsed by a shell or taken for an option. Ids are spoken as
words (``coffee_can_1`` -> "coffee can 1"). Files are cached per sentence (the name is a
hash of the text), so a sentence repeated by a later plan is synthesised once.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import threading
import wave
from pathlib import Path

from core.errors import OptionError, SpeechError

ESPEAK = "espeak-ng"
MAX_SENTENCE_CHARS = 1000


def spoken_text(sentence: str) -> str:
    """What is said aloud: ids read as words."""
    return " ".join(sentence.replace("_", " ").split())


class Speech:
    """WAV files of sentences in ``folder``; with ``mute`` nothing is synthesised."""

    def __init__(self, folder: str | Path, *, mute: bool = False, voice: str = "en"):
        self.folder, self.mute, self.voice = Path(folder), mute, voice
        self._lock = threading.Lock()
        if not mute:
            if shutil.which(ESPEAK) is None:
                raise OptionError(f"speech: {ESPEAK} is not installed (Debian package espeak-ng); "
                                  "install it or start with --mute")
            self.folder.mkdir(parents=True, exist_ok=True)

    def path_of(self, sentence: str) -> Path:
        digest = hashlib.sha256(spoken_text(sentence).encode()).hexdigest()[:20]
        return self.folder / f"{digest}.wav"

    def wav(self, sentence: str) -> Path:
        """The WAV of ``sentence``, synthesised on first use. Raises SpeechError."""
        if self.mute:
            raise SpeechError("speech is off (--mute)")
        text = spoken_text(sentence)[:MAX_SENTENCE_CHARS]
        path = self.path_of(sentence)
        with self._lock:
            if path.is_file():
                return path
            partial = path.with_suffix(f".{os.getpid()}.part")
            try:
                done = subprocess.run([ESPEAK, "-v", self.voice, "-w", str(partial), "--stdin"], input=text.encode(),
                                      capture_output=True, timeout=30, check=False)
            except (OSError, subprocess.TimeoutExpired) as error:
                raise SpeechError(f"{ESPEAK} failed on {text!r}: {error}") from error
            if done.returncode != 0 or not partial.is_file():
                raise SpeechError(f"{ESPEAK} failed on {text!r}: exit {done.returncode} "
                                  f"{done.stderr.decode(errors='replace').strip()}")
            partial.replace(path)  # atomic: a reader never sees half a file
        return path


def wav_seconds(path: str | Path) -> float:
    """The duration of a WAV file (``wave`` module)."""
    with wave.open(str(path)) as audio:
        return audio.getnframes() / float(audio.getframerate())
