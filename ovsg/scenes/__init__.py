"""Scene builders: scene files, ScanNet ground truth, and the bundled demo scene."""

from __future__ import annotations

from pathlib import Path

from ovsg.scenes.scannet import ScanNetScenes, default_data_root
from ovsg.scenes.scene_file import SceneFileError, decode_json, load_scene_file, parse_scene, scene_to_dict
from ovsg.scenes.spec import SceneSpec

DEMO_SCENE = Path(__file__).resolve().parent.parent / "data" / "demo_scene.json"
DEMO_QUERIES = DEMO_SCENE.with_name("demo_queries.txt")
SCANNET_PREFIX = "scannet:"

__all__ = [
    "DEMO_QUERIES",
    "DEMO_SCENE",
    "ScanNetScenes",
    "SceneFileError",
    "SceneSpec",
    "decode_json",
    "default_data_root",
    "load_scene_file",
    "load_scene_spec",
    "parse_scene",
    "scene_to_dict",
]


def load_scene_spec(source: str | Path, data_root: str | Path | None = None) -> SceneSpec:
    """A scene from a file path, ``scannet:<scene_id>``, or ``demo`` (the bundled demo scene)."""
    text = str(source)
    if text.startswith(SCANNET_PREFIX):
        return ScanNetScenes(data_root).load(text[len(SCANNET_PREFIX) :])
    if text == "demo":
        return load_scene_file(DEMO_SCENE)
    return load_scene_file(source)
