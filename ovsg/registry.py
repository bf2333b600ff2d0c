"""Name -> factory registries, one per kind of pluggable component.

Components register with ``@REGISTRY.register("name")``; lookups normalise the
name (case, ``-``/``_``/spaces) and fail with a ``ValueError`` that lists the
valid choices, so a typo in a config or on the command line is caught at once.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

T = TypeVar("T")


def normalise_name(name: str) -> str:
    """Canonical registry key: lower case, separators folded to ``-``."""
    return "-".join(name.strip().lower().replace("_", " ").replace("-", " ").split())


class Registry(Generic[T]):
    """A named collection of factories of one kind (encoders, scorers, ...)."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._entries: dict[str, T] = {}

    def register(self, name: str) -> Callable[[T], T]:
        """Decorator that registers ``obj`` under ``name``; names never change once published."""

        def decorator(obj: T) -> T:
            self.add(name, obj)
            return obj

        return decorator

    def add(self, name: str, obj: T) -> None:
        key = normalise_name(name)
        if not key:
            raise ValueError(f"cannot register a {self.kind} under an empty name")
        if key in self._entries and self._entries[key] is not obj:
            raise ValueError(f"a {self.kind} named {key!r} is already registered")
        self._entries[key] = obj

    def get(self, name: str) -> T:
        key = normalise_name(name)
        if key not in self._entries:
            raise ValueError(f"unknown {self.kind} {name!r}; choose one of: {', '.join(self.names())}")
        return self._entries[key]

    def names(self) -> list[str]:
        return sorted(self._entries)

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and normalise_name(name) in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())
