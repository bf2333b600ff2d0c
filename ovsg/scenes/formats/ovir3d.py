"""OVIR-3D's instance predictions, read as the OVSG paper's code read them.

OVIR-3D's ``src/proposed_fusion.py`` pickles a networkx ``DiGraph`` whose nodes hold ``pt_indices``
(indices into the scan's ``<scan>_vh_clean_2.ply``), ``feature`` (the fused 512-d Detic/CLIP feature),
``top5_vocabs`` (the five closest vocabulary words) and ``detections``; OVSG's ``ovimap.py`` also
reads a plain list of such dicts with an ``instance_id``. An object is labelled with its first
vocabulary word, boxed by its points in the scan aligned by ``<scan>.txt`` (as OVSG aligns it),
and coloured by their mean. The pickle goes through the restricted unpickler, never ``pickle.load``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ovsg.scenes.formats import SCENE_FORMATS
from ovsg.scenes.formats.document import document, points_entry
from ovsg.scenes.formats.safe_pickle import PickledObject, load_pickle
from ovsg.scenes.formats.scan_mesh import read_scan, scan_id
from ovsg.scenes.scene_file import SceneFileError

WHAT = "an OVIR-3D prediction file"
#: OVIR-3D writes predictions to <scan>/detic_output/<experiment>/predictions/; the mesh is in <scan>/.
_MESH_LEVELS_UP = 3


@SCENE_FORMATS.register("ovir3d")
def read(path: Path, data_root: Path) -> dict[str, Any]:
    """The instances of an OVIR-3D prediction pickle, boxed in the scan mesh found beside it or in its scan folder."""
    instances = _instances(path, load_pickle(path, WHAT))
    mesh = find_mesh(path)
    points = read_scan(mesh)
    objects = []
    for object_id, node in instances:
        where = f"{path}: instance {object_id}"
        indices = _indices(node.get("pt_indices"), len(points.xyz), where, mesh)
        label = _label(node.get("top5_vocabs"), where)
        rgb = None if points.rgb is None else points.rgb[indices]
        feature = node.get("feature")
        entry = points_entry(where, object_id, label, points.xyz[indices], rgb, feature, point_indices=indices)
        objects.append(entry)
    return document(scan_id(mesh), objects)


def find_mesh(path: Path) -> Path:
    """The one ``*_vh_clean_2.ply`` beside the predictions, else in the scan folder of OVIR-3D's layout."""
    places = [path.parent]
    if len(path.parents) > _MESH_LEVELS_UP:
        places.append(path.parents[_MESH_LEVELS_UP])
    for place in places:
        meshes = sorted(place.glob("*_vh_clean_2.ply"))
        if len(meshes) > 1:
            raise SceneFileError(f"{path}: {place} holds {len(meshes)} *_vh_clean_2.ply meshes; keep the scan's one")
        if meshes:
            return meshes[0]
    raise FileNotFoundError(
        f"{path}: no scan mesh *_vh_clean_2.ply beside it or in {places[-1]} (OVIR-3D's point indices index it)"
    )


def _instances(path: Path, data: Any) -> list[tuple[int | str, dict[str, Any]]]:
    """(id, attributes) of each instance: the nodes of a pickled DiGraph, or a list's dicts by ``instance_id``."""
    if isinstance(data, PickledObject) and isinstance(data.state, dict) and isinstance(data.state.get("_node"), dict):
        found = list(data.state["_node"].items())
    elif isinstance(data, list) and all(isinstance(d, dict) for d in data):
        found = [(d.get("instance_id", i), d) for i, d in enumerate(data)]
    else:
        raise SceneFileError(
            f"{path}: {WHAT} is a networkx DiGraph of instances or a list of instance dicts, got {type(data).__name__}"
        )
    if not found:
        raise SceneFileError(f"{path}: holds no instances")
    for object_id, node in found:
        if not isinstance(node, dict) or isinstance(object_id, bool) or not isinstance(object_id, (int, np.integer)):
            raise SceneFileError(f"{path}: instance {object_id!r} needs an integer id and a dict of attributes")
    return [(int(object_id), node) for object_id, node in found]


def _indices(value: Any, size: int, where: str, mesh: Path) -> np.ndarray:
    if value is None:
        raise SceneFileError(f"{where}: has no 'pt_indices' (the indices of its points in the scan)")
    indices = np.asarray(value)
    if indices.ndim != 1 or (indices.size and not np.issubdtype(indices.dtype, np.integer)):
        raise SceneFileError(f"{where}: 'pt_indices' must be a 1-d array of integers, got shape {indices.shape}")
    if indices.size and (indices.min() < 0 or indices.max() >= size):
        raise SceneFileError(f"{where}: 'pt_indices' point past the {size:,} vertices of {mesh}; is it the right scan?")
    return indices.astype(np.int64)


def _label(vocabs: Any, where: str) -> str:
    if not isinstance(vocabs, (list, tuple)) or not vocabs or not isinstance(vocabs[0], str):
        raise SceneFileError(f"{where}: 'top5_vocabs' must be a non-empty list of words (its first is the label)")
    return vocabs[0]
