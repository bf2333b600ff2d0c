"""OVIR-3D predictions read as OVSG read them: points of the aligned scan, first vocabulary word, fused feature."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

from ovsg.scenes.formats import load_format
from ovsg.scenes.scene_file import SceneFileError
from tests.ovsg.scenes.formats.samples import SCAN, aligned, mesh_points, sample_objects, write_ovir3d

pytest.importorskip("plyfile")


def test_instances_are_boxed_in_the_aligned_scan(tmp_path: Path) -> None:
    objects = sample_objects(np.random.default_rng(1))
    path = write_ovir3d(tmp_path, objects)
    spec = load_format("ovir3d", path)
    xyz, rgb, indices = mesh_points(objects)
    assert spec.name == SCAN and [n.id for n in spec.nodes] == [0, 1, 2]
    for node, obj, idx in zip(spec.nodes, objects, indices):
        points = aligned(xyz[idx])
        assert node.text == obj.label
        np.testing.assert_allclose(node.box, np.concatenate([points.min(0), points.max(0)]), atol=1e-6)
        np.testing.assert_array_equal(node.points, idx)
        np.testing.assert_allclose(node.color, rgb[idx].mean(0), atol=1e-4)
        np.testing.assert_allclose(node.feature, obj.feature.astype(np.float16), atol=1e-6)


def test_a_list_of_instance_dicts_reads_too(tmp_path: Path) -> None:
    """OVSG's ground-truth converter writes a list of dicts with instance_id and feature None."""
    objects = sample_objects(np.random.default_rng(2))
    path = write_ovir3d(tmp_path, objects)
    _, _, indices = mesh_points(objects)
    instances = [
        {"instance_id": 40 + i, "feature": None, "detections": None, "pt_indices": idx, "top5_vocabs": [o.label]}
        for i, (o, idx) in enumerate(zip(objects, indices))
    ]
    path.write_bytes(pickle.dumps(instances))
    spec = load_format("ovir3d", path)
    assert [(n.id, n.text, n.feature) for n in spec.nodes] == [
        (40, "table", None),
        (41, "mug", None),
        (42, "chair", None),
    ]


def test_indices_past_the_scan_are_refused(tmp_path: Path) -> None:
    objects = sample_objects(np.random.default_rng(3))
    path = write_ovir3d(tmp_path, objects)
    path.write_bytes(pickle.dumps([{"instance_id": 0, "pt_indices": np.array([0, 10_000]), "top5_vocabs": ["mug"]}]))
    with pytest.raises(SceneFileError, match="instance 0: 'pt_indices' point past the 120 vertices"):
        load_format("ovir3d", path)


def test_a_missing_scan_mesh_says_where_it_looked(tmp_path: Path) -> None:
    path = write_ovir3d(tmp_path, sample_objects(np.random.default_rng(4)))
    (tmp_path / SCAN / f"{SCAN}_vh_clean_2.ply").unlink()
    with pytest.raises(FileNotFoundError, match="no scan mesh"):
        load_format("ovir3d", path)
