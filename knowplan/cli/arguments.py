"""What the ``knowplan`` command's modules share about their arguments: the text a shell
hands over becomes checked values here, once, for ``main``, ``say`` and ``bank`` alike."""

from __future__ import annotations

import os
from typing import Sequence

from core.errors import OptionError, shown
from knowplan.options import check_seed

__all__ = ["check_text_arguments", "seed_argument"]


def seed_argument(text: str, option: str = "--seed") -> int:
    """``text`` (a ``--seed``-like argument) as an int in 0..2**32-1 (``options.check_seed``);
    OptionError naming ``option`` otherwise."""
    try:
        value = int(text, 10)
    except ValueError:
        value = text  # check_seed refuses it, naming the option and the text
    return check_seed(value, option)


def check_text_arguments(argv: Sequence[str]) -> None:
    """OptionError naming the first argument that is not valid UTF-8, else nothing.

    Python hands an undecodable byte of the command line over as a lone surrogate
    (``os.fsdecode``); nothing downstream can encode it (pyswip encodes ``sys.argv`` on
    import), so it is bad input, told in one line, before any argument is parsed.
    """
    for position, argument in enumerate(argv, start=1):
        raw = os.fsencode(argument)
        try:
            raw.decode("utf-8")
        except UnicodeDecodeError as error:
            before = argv[position - 2] if position > 1 else ""
            where = f" (after {shown(before)})" if before.startswith("-") else ""
            raise OptionError(f"argument {position} {shown(raw)}{where}: expected UTF-8 text; "
                              f"byte {raw[error.start]:#04x} at offset {error.start} is not UTF-8") from None
