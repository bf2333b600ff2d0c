"""Scene builders: scene files, ScanNet ground truth, other tools' outputs (``FORMAT:PATH``), the demo scene."""

from __future__ import annotations

import re
from pathlib import Path

from ovsg.scenes.formats import SCENE_FORMATS, load_format, split_source
from ovsg.scenes.scannet import ScanNetScenes, default_data_root
from ovsg.scenes.scene_file import SceneFileError, decode_json, load_scene_file, parse_scene, scene_to_dict
from ovsg.scenes.spec import SceneSpec

DEMO_SCENE = Path(__file__).resolve().parent.parent / "data" / "demo_scene.json"
DEMO_QUERIES = DEMO_SCENE.with_name("demo_queries.txt")
SCANNET_PREFIX = "scannet:"
#: What SCENE may be, for every command's help.
SCENE_HELP = "scene JSON file, scannet:<scene_id>, FORMAT:PATH (another tool's output; see ovsg convert), or 'demo'"
_PREFIX = re.compile(r"([A-Za-z][A-Za-z0-9_-]*):")

__all__ = [
    "DEMO_QUERIES",
    "DEMO_SCENE",
    "SCENE_FORMATS",
    "SCENE_HELP",
    "ScanNetScenes",
    "SceneFileError",
    "SceneSpec",
    "decode_json",
    "default_data_root",
    "load_scene_file",
    "load_scene_spec",
    "parse_scene",
    "scene_to_dict",
    "source_name",
]


def load_scene_spec(source: str | Path, data_root: str | Path | None = None) -> SceneSpec:
    """A scene from a file path, ``scannet:<scene_id>``, ``FORMAT:PATH`` or ``demo`` (the bundled demo scene).

    ``FORMAT`` names another tool's output (``ovsg.scenes.SCENE_FORMATS``: conceptgraphs, ovir3d, ...), read as
    ``ovsg convert`` would convert it.
    """
    text = str(source)
    if text.startswith(SCANNET_PREFIX):
        return ScanNetScenes(data_root).load(text[len(SCANNET_PREFIX) :])
    if text == "demo":
        return load_scene_file(DEMO_SCENE)
    tool = split_source(text)
    if tool is not None:
        return load_format(*tool, data_root=data_root)
    prefix = _PREFIX.match(text)
    if prefix and not Path(text).exists():
        SCENE_FORMATS.get(prefix.group(1))  # a mistyped format fails listing the known ones
    return load_scene_file(source)


def source_name(source: str) -> str:
    """What a scene loaded from ``source`` is called: a file's name without its extensions, else ``source``."""
    tool = split_source(source)
    if tool is not None:
        return Path(tool[1]).name.split(".")[0] or source
    return Path(source).stem if source.endswith(".json") else source
