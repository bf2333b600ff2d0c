"""Other tools' scene outputs, read as ovsg scenes: ConceptGraphs, OVIR-3D, ScanRefer boxes, raw ScanNet scans.

Each reader turns its tool's files into a version-1 scene document (docs/scene_format.md) and
``parse_scene`` validates it like any scene file, so ``ovsg convert`` (which writes the document)
and ``FORMAT:PATH`` as SCENE (which loads it) can never disagree. Readers register lazily: plyfile
and the pickle reader load only when a format that needs them is used.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from ovsg.registry import Registry
from ovsg.scenes.scannet import default_data_root
from ovsg.scenes.scene_file import parse_scene
from ovsg.scenes.spec import SceneSpec

#: A reader: (input path, data root) -> version-1 scene document.
Reader = Callable[[Path, Path], dict[str, Any]]

SCENE_FORMATS: Registry[Reader] = Registry("scene format")
SCENE_FORMATS.add_lazy("conceptgraphs", "ovsg.scenes.formats.conceptgraphs")
SCENE_FORMATS.add_lazy("ovir3d", "ovsg.scenes.formats.ovir3d")
SCENE_FORMATS.add_lazy("scanrefer-boxes", "ovsg.scenes.formats.scanrefer_boxes")
SCENE_FORMATS.add_lazy("scannet-scan", "ovsg.scenes.formats.scannet_scan")


def read_document(format_name: str, path: str | Path, data_root: str | Path | None = None) -> dict[str, Any]:
    """The version-1 document a tool's output reads as, not yet validated (an unknown format lists the known ones).

    ``data_root`` holds ``scannet/scannetv2-labels.combined.tsv`` (ScanRefer boxes name their nyu40 ids from it).
    """
    reader = SCENE_FORMATS.get(format_name)
    return reader(Path(path), Path(data_root) if data_root is not None else default_data_root())


def load_format(format_name: str, path: str | Path, data_root: str | Path | None = None) -> SceneSpec:
    """A tool's output as a validated scene, exactly what ``ovsg convert`` writes for it."""
    return parse_scene(read_document(format_name, path, data_root), source=str(path))


def split_source(source: str) -> tuple[str, str] | None:
    """``("conceptgraphs", "map.pkl.gz")`` for ``conceptgraphs:map.pkl.gz``; None for anything else."""
    prefix, colon, rest = source.partition(":")
    if colon and prefix in SCENE_FORMATS:
        return prefix, rest
    return None
