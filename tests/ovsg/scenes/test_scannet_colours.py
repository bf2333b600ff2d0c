"""ScanNet objects carry their mean colour (``rgba`` without alpha) into the scene graph; other nodes carry NaN."""

from __future__ import annotations

import gzip
import json

import numpy as np
import pytest

from ovsg.graph.scene_graph import SceneGraph
from ovsg.scenes.scannet import OBJECTS_FILE, ScanNetScenes, default_data_root

DATA = default_data_root()
needs_data = pytest.mark.skipif(
    not (DATA / OBJECTS_FILE).is_file(), reason=f"ScanNet ground truth not found under {DATA}"
)


def _raw_scan(scene_id: str) -> dict:
    with gzip.open(DATA / OBJECTS_FILE, "rt", encoding="utf-8") as f:
        return next(scan for scan in map(json.loads, f) if scan["scene_id"] == scene_id)


@needs_data
def test_scannet_objects_have_their_rgba_colour(encoders) -> None:
    raw = {obj["id"]: obj["rgba"][:3] for obj in _raw_scan("scene0000_00")["objects"]}
    spec = ScanNetScenes(DATA).load("scene0000_00")
    graph = SceneGraph(spec.nodes, spec.relations, encoders, name=spec.name)
    for i, node in enumerate(spec.nodes):
        if node.type == "object":
            assert graph.colors[i].tolist() == raw[node.id]
        else:  # the room region has no colour
            assert np.isnan(graph.colors[i]).all()
