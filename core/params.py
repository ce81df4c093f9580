"""What every frozen parameters object (``tmi.TmiParams``, ``motion.MotionParams``) does alike:
defaults with named overrides, read from a mapping or a YAML file, each value checked to be
of its default's kind. The error class and the words naming the parameters are the caller's."""

from __future__ import annotations

from dataclasses import fields, replace
from pathlib import Path
from typing import Any, Callable, Mapping

import yaml

from core.errors import shown


def with_overrides(cls, overrides: Mapping[str, Any] | None, *, source: str, what: str, error: type[Exception],
                   optional: tuple[str, ...] = ()):
    """``cls()`` with ``overrides`` applied; an unknown name raises ``error`` listing the known
    ones (``what``: "TMI parameters"), a value of the wrong kind names its parameter.
    ``optional``: parameters that may be None."""
    if not overrides:
        return cls()
    if not isinstance(overrides, Mapping):
        raise error(f"{source}: expected a mapping of parameter -> value, got {shown(overrides)}")
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise error(f"{source}: unknown {what} {unknown}; known: {', '.join(sorted(known))}")
    default = cls()
    values = {name: value_like(getattr(default, name), value, f"{source}: {name}", error,
                               optional=name in optional)
              for name, value in overrides.items()}
    return replace(default, **values)


def read_overrides(path: str | Path, *, what: str, error: type[Exception], build: Callable[[Any, str], Any]):
    """``build(mapping, source)`` of the YAML mapping in ``path``; an unreadable file raises ``error``."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as failure:
        raise error(f"{path}: cannot read {what}: {failure}") from None
    return build(data or {}, str(path))


def value_like(default, value, where: str, error: type[Exception], *, optional: bool = False):
    """``value`` in the kind and shape of ``default``: tuples stay tuples, an integer stays an
    integer, other numbers become floats; None only where ``optional``."""
    if value is None and optional:
        return None
    if isinstance(default, tuple):
        if not isinstance(value, (list, tuple)):
            raise error(f"{where}: expected a list like {list(default)!r}, got {shown(value)}")
        inner = default[0] if default else 0.0
        return tuple(value_like(inner, v, where, error) for v in value)
    if isinstance(default, int) and not isinstance(default, bool):
        if not isinstance(value, int) or isinstance(value, bool):
            raise error(f"{where}: expected an integer, got {shown(value)}")
        return value
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise error(f"{where}: expected a number, got {shown(value)}")
    return float(value)
