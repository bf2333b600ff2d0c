"""Read the pickles other tools write without running any code they could carry.

``pickle.load`` calls whatever global a file names (``os.system`` as easily as ``numpy.ndarray``),
so a downloaded map could run anything. ``load_pickle`` resolves only the numpy and builtin globals
that arrays, numpy scalars and dicts of them need; a networkx graph (how OVIR-3D saves its
instances) becomes an inert ``PickledObject`` holding its state, so networkx itself never runs, and
so do the Hydra config and torch tensors some ConceptGraphs maps carry beside their arrays.
Any other global is refused with one line naming the file and the global.
"""

from __future__ import annotations

import _compat_pickle
import collections
import gzip
import io
import pickle
import uuid
from pathlib import Path
from typing import Any

import numpy as np
from numpy._core import multiarray, numeric

from ovsg.scenes.scene_file import SceneFileError

#: Most bytes a pickle may hold once decompressed (a ConceptGraphs map of a large room is ~100 MB).
MAX_PICKLE_BYTES = 2 * 2**30
_GZIP_MAGIC = b"\x1f\x8b"

#: What ``numpy.ndarray`` resolves to: a marker the array reconstructor takes, not a class a pickle can call.
_NDARRAY = object()


def _reconstruct(subtype: Any, shape: Any, dtype: Any) -> np.ndarray:
    """numpy's array reconstructor, for the empty ndarray every array pickle starts from (its data come after)."""
    if subtype is not _NDARRAY or tuple(shape) != (0,):
        raise pickle.UnpicklingError(f"an array is rebuilt from an empty ndarray, not {subtype!r} of shape {shape!r}")
    return multiarray._reconstruct(np.ndarray, shape, dtype)


def _latin1(text: str, encoding: str) -> bytes:
    """``codecs.encode`` as protocol 2 uses it: array bytes written as latin-1 text (no other codec is looked up)."""
    if encoding != "latin1":
        raise pickle.UnpicklingError(f"bytes are encoded as latin1 in a pickle, not {encoding!r}")
    return text.encode("latin1")


_ALLOWED: dict[tuple[str, str], Any] = {
    ("numpy", "ndarray"): _NDARRAY,
    ("numpy", "dtype"): np.dtype,
    ("_codecs", "encode"): _latin1,
    ("builtins", "set"): set,
    ("builtins", "frozenset"): frozenset,
    ("builtins", "complex"): complex,
    ("collections", "OrderedDict"): collections.OrderedDict,
    ("uuid", "UUID"): uuid.UUID,  # ConceptGraphs gives each object a uuid4
    ("uuid", "SafeUUID"): uuid.SafeUUID,
}
# What arrays and numpy scalars pickle as, under numpy 1.x's module names (numpy.core) and 2.x's (numpy._core);
# _frombuffer is protocol 5's (Python 3.14's default protocol).
for _root in ("numpy.core", "numpy._core"):
    _ALLOWED[(f"{_root}.multiarray", "_reconstruct")] = _reconstruct
    _ALLOWED[(f"{_root}.multiarray", "scalar")] = multiarray.scalar
    _ALLOWED[(f"{_root}.numeric", "_frombuffer")] = numeric._frombuffer

#: Globals kept as inert ``PickledObject`` data, never imported or run: a networkx graph (OVIR-3D's instances),
#: the Hydra config ConceptGraphs' older pipeline pickles beside its map (omegaconf nodes typed ``typing.Any``)
#: and a torch tensor some ConceptGraphs versions leave in ``text_ft`` (its bytes are not read).
_INERT_MODULES = ("networkx.classes.", "omegaconf.")
_INERT = {("typing", "Any"), ("torch._utils", "_rebuild_tensor_v2"), ("torch.storage", "_load_from_bytes")}
#: Builtin types an omegaconf config names as its keys' and values' types (calling them runs nothing).
_ALLOWED.update({("builtins", t.__name__): t for t in (dict, list, tuple, int, float, str, bool)})
_ALLOWED[("collections", "defaultdict")] = collections.defaultdict


class PickledObject:
    """What a pickle gave an object of a class ovsg does not run (a networkx graph, a Hydra config): data only."""

    def __init__(self, *args: Any) -> None:
        self.args = args
        self.state: Any = None

    def __setstate__(self, state: Any) -> None:
        self.state = state


class _RestrictedUnpickler(pickle.Unpickler):
    def __init__(self, data: bytes, source: Path, what: str) -> None:
        super().__init__(io.BytesIO(data))
        self._source, self._what = source, what

    def find_class(self, module: str, name: str) -> Any:
        # protocols 0-2 spell Python 2's names (__builtin__.set): read them as pickle itself does
        module, name = _compat_pickle.NAME_MAPPING.get((module, name), (module, name))
        module = _compat_pickle.IMPORT_MAPPING.get(module, module)
        if (module, name) in _ALLOWED:
            return _ALLOWED[(module, name)]
        if (module, name) in _INERT or module.startswith(_INERT_MODULES):
            return PickledObject
        raise SceneFileError(
            f"{self._source}: refused to unpickle the global {module}.{name}: {self._what} holds only numpy "
            "arrays, numbers, strings, lists and dicts, and ovsg runs no code from a pickle"
        )


def load_pickle(path: Path, what: str) -> Any:
    """The object a pickle (gzipped or not) holds, built from allowed globals only.

    ``what`` names the expected file in errors ("a ConceptGraphs map").
    """
    if not path.is_file():
        raise FileNotFoundError(f"{what} {str(path)!r} does not exist")
    data = _read_bytes(path, what)
    try:
        return _RestrictedUnpickler(data, path, what).load()
    except SceneFileError:
        raise
    except (
        pickle.UnpicklingError,
        EOFError,
        ValueError,
        TypeError,
        AttributeError,
        IndexError,
        KeyError,
        MemoryError,
    ) as err:
        raise SceneFileError(f"{path}: not a readable pickle of {what} ({type(err).__name__}: {err})") from None


def _read_bytes(path: Path, what: str) -> bytes:
    """The file's bytes, gunzipped when it starts with gzip's magic number, at most ``MAX_PICKLE_BYTES``."""
    with path.open("rb") as raw:
        gzipped = raw.read(2) == _GZIP_MAGIC
    try:
        with gzip.open(path, "rb") if gzipped else path.open("rb") as f:
            data = f.read(MAX_PICKLE_BYTES + 1)
    except (OSError, EOFError) as err:
        raise SceneFileError(f"{path}: not a readable gzip file of {what} ({err})") from None
    if len(data) > MAX_PICKLE_BYTES:
        raise SceneFileError(f"{path}: more than {MAX_PICKLE_BYTES:,} bytes of pickle; {what} is read up to that")
    return data
