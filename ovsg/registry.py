"""Name -> factory registries, one per kind of pluggable component.

Components register with ``@REGISTRY.register("name")``; lookups normalise the
name (case, ``-``/``_``/spaces) and fail with a ``ValueError`` that lists the
valid choices, so a typo in a config or on the command line is caught at once.
An entry may also be *lazy* (``add_lazy(name, "module.path")``): its name is listed at
once, and the module that registers it is imported only when the entry is first looked
up, so an architecture or scorer that needs a heavy package costs nothing until used.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from ovsg.quoting import excerpt

T = TypeVar("T")


def normalise_name(name: str) -> str:
    """Canonical registry key: lower case, separators folded to ``-``."""
    return "-".join(name.strip().lower().replace("_", " ").replace("-", " ").split())


class Registry(Generic[T]):
    """A named collection of factories of one kind (encoders, scorers, ...)."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._entries: dict[str, T] = {}
        #: name -> module that registers it when imported (until it has been imported)
        self._lazy: dict[str, str] = {}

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
        self._lazy.pop(key, None)

    def add_lazy(self, name: str, module: str) -> None:
        """List ``name`` now; import ``module`` (which must register it) on its first lookup."""
        key = normalise_name(name)
        if not key:
            raise ValueError(f"cannot register a {self.kind} under an empty name")
        if key in self._entries or self._lazy.get(key, module) != module:
            raise ValueError(f"a {self.kind} named {key!r} is already registered")
        self._lazy[key] = module

    def get(self, name: str) -> T:
        key = normalise_name(name)
        if key in self._lazy:
            importlib.import_module(self._lazy[key])
            if key not in self._entries:
                raise RuntimeError(f"module {self._lazy[key]} did not register the {self.kind} {key!r}")
        if key not in self._entries:
            raise ValueError(f"unknown {self.kind} {excerpt(name)}; choose one of: {', '.join(self.names())}")
        return self._entries[key]

    def names(self) -> list[str]:
        return sorted({*self._entries, *self._lazy})

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and normalise_name(name) in {*self._entries, *self._lazy}

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())
