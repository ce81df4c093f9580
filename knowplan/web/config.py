"""The options of ``knowplan serve``, checked before the world is built.

Why so strict about the host: the API moves a robot. On 127.0.0.1 only this machine can
reach it; any other address (``0.0.0.0``, a LAN address, a name) needs a token, and then
every request must carry it (``Authorization: Bearer TOKEN``, or ``?token=`` for the
page's EventSource and audio, which cannot set headers).
"""

from __future__ import annotations

import ipaddress
import numbers
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from core.errors import OptionError, shown
from knowplan.options import check_seed

DEFAULT_HOST, DEFAULT_PORT = "127.0.0.1", 8000
DEFAULT_DATA_DIR = ".knowplan-serve"
# URL-safe, so a token can go into ?token= and into the page's asset links unescaped
TOKEN_PATTERN = re.compile(r"[A-Za-z0-9._~-]{8,200}\Z")
HOST_PATTERN = re.compile(r"[A-Za-z0-9.:-]{1,253}\Z")


@dataclass(frozen=True)
class ServeConfig:
    """What ``create_app`` and ``serve`` need; build it with ``check_serve_options``."""

    scene: Any = "grocery"
    host: str = DEFAULT_HOST
    port: int = DEFAULT_PORT
    seed: int = 0
    token: str | None = None
    data_dir: Path = Path(DEFAULT_DATA_DIR)
    mute: bool = False
    speech_wait_s: float = 2.0  # how long the robot waits for the page to fetch a sentence
    images: bool = True  # the robot camera's image and an overview snapshot after each action
    hand_over: bool = False  # a customer takes each served item from the home place (it leaves world and KB)
    restock: bool = False  # idle between orders, the robot restocks its displays (worker.py, issue 31)
    store: str | None = None  # the shared world-model store the worker's Engine mirrors into (kb.store)


def is_loopback(host: str) -> bool:
    """True for ``localhost`` and loopback addresses (127.0.0.0/8, ::1)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check_serve_options(*, scene: Any = "grocery", host: Any = DEFAULT_HOST, port: Any = DEFAULT_PORT,
                        seed: Any = 0, token: Any = None, data_dir: Any = DEFAULT_DATA_DIR,
                        mute: Any = False, speech_wait_s: Any = 2.0, images: Any = True,
                        hand_over: Any = False, restock: Any = False, store: Any = None) -> ServeConfig:
    """A ``ServeConfig``, or ``OptionError`` naming the option, its value and what was expected.

    A host other than loopback without a token is refused: the server does not start.
    """
    if not isinstance(host, str) or not HOST_PATTERN.match(host):
        raise OptionError(f"--host: expected an IP address or host name, got {shown(host)}")
    if isinstance(port, bool) or not isinstance(port, numbers.Integral) or not 0 <= port <= 65535:
        raise OptionError(f"--port: expected an integer in 0..65535 (0: any free port), got {shown(port)}")
    if token is not None and (not isinstance(token, str) or not TOKEN_PATTERN.match(token)):
        raise OptionError("--token: expected 8 to 200 characters of A-Z a-z 0-9 . _ ~ - "
                          f"(it travels in URLs), got {len(str(token))} characters")
    if token is None and not is_loopback(host):
        raise OptionError(f"--host {host}: a host other than loopback (127.0.0.1) exposes the robot to the network; "
                          "give --token TOKEN (then every request needs 'Authorization: Bearer TOKEN')")
    if not isinstance(data_dir, (str, Path)) or not str(data_dir).strip():
        raise OptionError(f"--data: expected a folder path, got {shown(data_dir)}")
    data_path = Path(data_dir)
    if data_path.exists() and not data_path.is_dir():
        raise OptionError(f"--data {data_path}: exists and is not a folder")
    for option, value in (("--mute", mute), ("images", images), ("--hand-over", hand_over), ("--restock", restock)):
        if not isinstance(value, bool):
            raise OptionError(f"{option}: expected a boolean, got {shown(value)}")
    if isinstance(speech_wait_s, bool) or not isinstance(speech_wait_s, numbers.Real) or not 0 <= speech_wait_s <= 60:
        raise OptionError(f"speech_wait_s: expected seconds in 0..60, got {shown(speech_wait_s)}")
    if store is not None and (not isinstance(store, str) or not store.strip()):
        raise OptionError(f"--store: expected a store directory or an http:// SPARQL endpoint URL, got {shown(store)}")
    return ServeConfig(scene=scene, host=host, port=int(port), seed=check_seed(seed, "--seed"), token=token,
                       data_dir=data_path, mute=mute, speech_wait_s=float(speech_wait_s), images=images,
                       hand_over=hand_over, restock=restock, store=store)
