"""Word tables shipped as JSON in ``ovsg/data``: read once, checked against the shape the code expects.

Word lists and phrase tables are data, not code: a file holds one JSON object with a ``note``
(what the tables are for) and one entry per table. The module that uses the tables reads the
file once at import, takes each table with the type it expects (``list[str]``,
``dict[str, list[str]]``, a ``TypedDict`` row, ...) and closes it; a table of the wrong shape,
a missing one or one no code takes is a ``ValueError`` naming the file and the entry. This
module imports nothing of ovsg, so every layer can use it.
"""

from __future__ import annotations

import json
import types
import typing
from pathlib import Path
from typing import Any

DATA_DIR = Path(__file__).resolve().parent / "data"


class WordTables:
    """The tables of one data file; ``take`` each with its type, then ``close``."""

    def __init__(self, path: Path) -> None:
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise FileNotFoundError(f"word table file {path} is missing (it ships with ovsg: reinstall)") from None
        except json.JSONDecodeError as err:
            raise ValueError(f"{path}: not valid JSON ({err})") from None
        if not isinstance(doc, dict) or not isinstance(doc.get("note"), str):
            raise ValueError(f"{path}: expected a JSON object with a 'note' and one entry per table")
        self.path = path
        self._doc: dict[str, Any] = doc
        self._taken = {"note"}

    @classmethod
    def packaged(cls, name: str) -> WordTables:
        """The tables of ``ovsg/data/<name>.json``."""
        return cls(DATA_DIR / f"{name}.json")

    def take(self, name: str, shape: Any) -> Any:
        """The table ``name``, checked against ``shape`` (a type such as ``dict[str, list[str]]``)."""
        if name not in self._doc:
            raise ValueError(f"{self.path}: no table {name!r}")
        self._taken.add(name)
        check_shape(self._doc[name], shape, f"{self.path}: {name}")
        return self._doc[name]

    def close(self) -> None:
        """Fail on tables that no code took (a misspelt or stale entry)."""
        unknown = sorted(set(self._doc) - self._taken)
        if unknown:
            raise ValueError(f"{self.path}: unknown table(s) {', '.join(unknown)}")


def check_shape(value: Any, shape: Any, where: str) -> None:
    """Raise ``ValueError`` unless JSON ``value`` has ``shape``.

    Shapes: ``str`` (non-empty), ``int``, ``bool``, ``None``, ``Literal``, unions, ``list[X]``,
    ``tuple[X, Y]`` (a list of that length), ``dict[str, X]`` and ``TypedDict`` classes (their
    required keys, no others; optional keys come from a ``total=False`` subclass).
    """
    origin, args = typing.get_origin(shape), typing.get_args(shape)
    if origin in (typing.Union, types.UnionType):
        if not any(_fits(value, option) for option in args):
            raise ValueError(f"{where}: expected {_describe(shape)}, got {value!r}")
    elif origin is typing.Literal:
        if value not in args:
            raise ValueError(f"{where}: expected one of {', '.join(map(repr, args))}, got {value!r}")
    elif shape is None or shape is type(None):
        if value is not None:
            raise ValueError(f"{where}: expected null, got {value!r}")
    elif shape is str:
        if not isinstance(value, str) or not value:
            raise ValueError(f"{where}: expected a non-empty string, got {value!r}")
    elif shape in (int, bool):
        if not isinstance(value, shape) or (shape is int and isinstance(value, bool)):
            raise ValueError(f"{where}: expected {shape.__name__}, got {value!r}")
    elif typing.is_typeddict(shape):
        _check_row(value, shape, where)
    elif origin is list:
        _check_type(value, list, shape, where)
        for i, item in enumerate(value):
            check_shape(item, args[0], f"{where}[{i}]")
    elif origin is tuple:
        if not isinstance(value, list) or len(value) != len(args):
            raise ValueError(f"{where}: expected {_describe(shape)}, got {value!r}")
        for i, (item, item_shape) in enumerate(zip(value, args)):
            check_shape(item, item_shape, f"{where}[{i}]")
    elif origin is dict:
        _check_type(value, dict, shape, where)
        for key, item in value.items():
            check_shape(item, args[1], f"{where}[{key!r}]")
    else:
        raise TypeError(f"check_shape cannot check {shape!r}")


def _check_row(value: Any, row: Any, where: str) -> None:
    _check_type(value, dict, row, where)
    missing = sorted(row.__required_keys__ - set(value))
    unknown = sorted(set(value) - row.__required_keys__ - row.__optional_keys__)
    if missing or unknown:
        raise ValueError(f"{where}: missing key(s) {missing}, unknown key(s) {unknown}")
    hints = typing.get_type_hints(row)
    for key, item in value.items():
        check_shape(item, hints[key], f"{where}.{key}")


def _check_type(value: Any, kind: type, shape: Any, where: str) -> None:
    if not isinstance(value, kind):
        raise ValueError(f"{where}: expected {_describe(shape)}, got {value!r}")


def _fits(value: Any, shape: Any) -> bool:
    try:
        check_shape(value, shape, "")
    except ValueError:
        return False
    return True


def _describe(shape: Any) -> str:
    if shape is None or shape is type(None):
        return "null"
    if typing.get_origin(shape) is None and hasattr(shape, "__name__"):
        return str(shape.__name__)
    return str(shape).replace("typing.", "")
