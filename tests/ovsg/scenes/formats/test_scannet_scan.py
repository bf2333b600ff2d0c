"""A raw ScanNet scan reads as its annotated instances: aligned vertex bounds, vertex indices, mean colours."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import pytest

from ovsg.scenes.formats import load_format
from ovsg.scenes.scene_file import SceneFileError
from tests.ovsg.scenes.formats.samples import SCAN, aligned, mesh_points, sample_objects, write_scannet_scan

pytest.importorskip("plyfile")


def test_instances_bound_their_aligned_vertices(tmp_path: Path) -> None:
    objects = sample_objects(np.random.default_rng(5))
    folder = write_scannet_scan(tmp_path, objects)
    xyz, rgb, indices = mesh_points(objects)
    for source in (folder, folder / f"{SCAN}_vh_clean_2.ply"):
        spec = load_format("scannet-scan", source)
        assert spec.name == SCAN and [(n.id, n.text) for n in spec.nodes] == [(0, "table"), (1, "mug"), (2, "chair")]
        for node, idx in zip(spec.nodes, indices):
            points = aligned(xyz[idx])
            np.testing.assert_allclose(node.box, np.concatenate([points.min(0), points.max(0)]), atol=1e-6)
            np.testing.assert_array_equal(node.points, idx)
            np.testing.assert_allclose(node.color, rgb[idx].mean(0), atol=1e-4)


def _edit_groups(folder: Path, edit) -> None:
    path = folder / f"{SCAN}.aggregation.json"
    data = json.loads(path.read_text())
    edit(data["segGroups"])
    path.write_text(json.dumps(data))


def test_a_later_group_wins_a_shared_segment_and_an_empty_group_is_skipped(tmp_path: Path, caplog) -> None:
    """As the writer reads it: vertices take the last group that claims their segment; no vertex, no box."""
    objects = sample_objects(np.random.default_rng(6))
    folder = write_scannet_scan(tmp_path, objects)
    _, _, indices = mesh_points(objects)

    def edit(groups):
        groups[2]["segments"].append(1)  # the chair also claims one of the table's two segments
        groups.append({"id": 3, "objectId": 3, "segments": [555], "label": "lamp"})

    _edit_groups(folder, edit)
    with caplog.at_level(logging.WARNING):
        spec = load_format("scannet-scan", folder)
    assert [n.id for n in spec.nodes] == [0, 1, 2]
    table, chair = indices[0], indices[2]
    np.testing.assert_array_equal(spec.nodes[0].points, table[1::2])
    np.testing.assert_array_equal(spec.nodes[2].points, np.sort(np.concatenate([table[0::2], chair])))
    assert "objectId 3, 'lamp') covers no mesh vertex; skipped" in caplog.text


def test_segments_that_do_not_match_the_mesh_are_refused(tmp_path: Path) -> None:
    folder = write_scannet_scan(tmp_path, sample_objects(np.random.default_rng(7)))
    path = folder / f"{SCAN}_vh_clean_2.0.010000.segs.json"
    data = json.loads(path.read_text())
    data["segIndices"] = data["segIndices"][:-1]
    path.write_text(json.dumps(data))
    with pytest.raises(SceneFileError, match="122 segIndices for a mesh of 123 vertices"):
        load_format("scannet-scan", folder)


def test_a_group_without_an_object_id_is_named(tmp_path: Path) -> None:
    folder = write_scannet_scan(tmp_path, sample_objects(np.random.default_rng(8)))
    _edit_groups(folder, lambda groups: groups[1].pop("objectId"))
    with pytest.raises(SceneFileError, match=r"segGroups\[1\] needs objectId"):
        load_format("scannet-scan", folder)
