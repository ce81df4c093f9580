"""Backends chosen by name: name -> "module:Class", imported on first use.

Modelled on unified-planning's engine factory and rdflib's plugin registry. Each
kind of backend (task planner, motion planner, ontology loader, simulator) has one
``Registry``; an unknown name raises ``BackendError`` listing the known names.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any

from core.errors import BackendError


@dataclass
class Registry:
    """Maps backend names of one kind to lazily imported objects."""

    kind: str
    entries: dict[str, str] = field(default_factory=dict)
    default_preference: list[str] = field(default_factory=list)

    def register(self, name: str, target: str) -> None:
        """Register ``name`` for ``target`` given as "package.module:Attribute"."""
        if ":" not in target:
            raise BackendError(f"{self.kind} backend {name!r}: target {target!r} is not 'module:Attribute'")
        self.entries[name] = target

    def names(self) -> list[str]:
        return sorted(self.entries)

    def load(self, name: str) -> Any:
        """Import and return the object registered as ``name``."""
        if name not in self.entries:
            raise BackendError(f"Unknown {self.kind} {name!r}; known: {', '.join(self.names())}")
        module_name, attribute = self.entries[name].split(":", 1)
        try:
            module = importlib.import_module(module_name)
            return getattr(module, attribute)
        except (ImportError, AttributeError) as error:
            raise BackendError(f"{self.kind} {name!r} could not be loaded from {self.entries[name]}: {error}") from error

    def default(self) -> str:
        """The first preferred name that loads."""
        for name in self.default_preference:
            try:
                self.load(name)
                return name
            except BackendError:
                continue
        raise BackendError(f"No {self.kind} of {self.default_preference} is usable")
