"""A ConceptGraphs map reads as its objects: boxes bound their points, labels, colours and CLIP features kept."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ovsg.cli import main
from ovsg.scenes.formats import load_format
from ovsg.scenes.scene_file import SceneFileError
from tests.ovsg.scenes.formats.samples import conceptgraphs_object, sample_objects, write_conceptgraphs_map

CLASSES = ["wall", "chair", "mug", "table"]


def _map(tmp_path: Path, edit=None, **changes) -> tuple[Path, list]:
    objects = sample_objects(np.random.default_rng(0))
    entries = [conceptgraphs_object(o, i, CLASSES) for i, o in enumerate(objects)]
    if edit is not None:
        edit(entries)
    return write_conceptgraphs_map(tmp_path / "pcd_mapping.pkl.gz", entries, CLASSES, **changes), objects


def test_objects_keep_their_boxes_labels_colours_and_features(tmp_path: Path) -> None:
    path, objects = _map(tmp_path)
    spec = load_format("conceptgraphs", path)
    assert spec.name == "pcd_mapping"
    assert [n.id for n in spec.nodes] == [0, 1, 2]
    for node, obj in zip(spec.nodes, objects):
        assert node.type == "object" and node.text == obj.label
        np.testing.assert_allclose(node.box, np.concatenate([obj.points.min(0), obj.points.max(0)]), atol=1e-6)
        np.testing.assert_allclose(node.color, obj.colors.mean(0) * 255, atol=1e-4)
        np.testing.assert_allclose(node.feature, obj.feature, atol=1e-6)


def test_older_maps_name_objects_by_their_detections(tmp_path: Path) -> None:
    """Older versions keep one class_name per detection; a visualisation save keeps only class_id."""

    def edit(entries):
        entries[0]["class_name"] = ["table", "mug", "table"]
        del entries[1]["class_name"]
        entries[1]["class_id"] = [2, 2, 3]  # mug twice, table once

    path, _ = _map(tmp_path, edit)
    assert [n.text for n in load_format("conceptgraphs", path).nodes] == ["table", "mug", "chair"]


@pytest.mark.parametrize(
    ("edit", "says"),
    [
        (lambda e: e[1].pop("pcd_np"), r"objects\[1\]: missing 'pcd_np'"),
        (lambda e: e[2].update(pcd_np=np.zeros((0, 3)), pcd_color_np=np.zeros((0, 3))), r"objects\[2\].*has no points"),
        (lambda e: e[0]["pcd_np"].__setitem__((3, 1), np.nan), r"objects\[0\].*NaN"),
        (lambda e: [(o.pop("class_name"), o.update(class_id=[9])) for o in e], "class_id 9 is not an index"),
    ],
)
def test_broken_objects_are_named(tmp_path: Path, edit, says: str) -> None:
    path, _ = _map(tmp_path, edit)
    with pytest.raises(SceneFileError, match=says) as err:
        load_format("conceptgraphs", path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_the_older_pipelines_map_with_its_hydra_config_and_tensors_reads(tmp_path: Path) -> None:
    """``cfslam_pipeline_batch.py`` pickles its Hydra DictConfig as ``cfg`` and may leave ``text_ft`` a tensor."""
    omegaconf = pytest.importorskip("omegaconf")
    import torch

    def edit(entries):
        for entry in entries:
            entry["text_ft"] = torch.from_numpy(entry["text_ft"])
            entry["class_name"] = [entry["class_name"]]

    cfg = omegaconf.OmegaConf.create({"dataset_root": "/data", "scene_id": "room0", "classes": CLASSES})
    path, objects = _map(tmp_path, edit, cfg=cfg, bg_objects=None)
    spec = load_format("conceptgraphs", path)
    assert [n.text for n in spec.nodes] == [o.label for o in objects]


def test_a_maps_clip_features_name_what_its_labels_do_not(tmp_path: Path, capsys, encoders, tiny_clip) -> None:
    """``clip_ft`` reaches the grounding: two objects ConceptGraphs called 'thing', one whose feature is a guitar's."""
    import open_clip
    import torch

    with torch.no_grad():
        tokens = open_clip.get_tokenizer(tiny_clip.name)(["guitar", "thing"])
        guitar, thing = tiny_clip.model.encode_text(tokens, normalize=True).numpy()

    def edit(entries):
        for entry, feature in zip(entries, (thing, guitar, thing)):
            entry.update(class_name="thing", clip_ft=feature, text_ft=feature)

    path, _ = _map(tmp_path, edit)
    argv = ["ground", f"conceptgraphs:{path}", "target @ guitar", "--spatial-scorer", "rules", "--json"]
    assert main([*argv, *tiny_clip.flags()]) == 0
    assert json.loads(capsys.readouterr().out)["results"][0]["id"] == 1
