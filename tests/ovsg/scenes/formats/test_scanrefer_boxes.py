"""ScanRefer's aligned boxes read as ScanNet instances: boxes, ids and nyu40 names as the file and table say."""

from __future__ import annotations

import csv
import gzip
import json
from pathlib import Path

import numpy as np
import pytest

from ovsg.cli import main
from ovsg.scenes.formats import load_format
from ovsg.scenes.formats.scanrefer_boxes import LABELS_FILE
from ovsg.scenes.scannet import OBJECTS_FILE, default_data_root
from ovsg.scenes.scene_file import SceneFileError
from tests.ovsg.scenes.formats.samples import write_label_table

DATA = default_data_root()
BOXES = DATA / "scanrefer" / "aligned_bbox"
needs_data = pytest.mark.skipif(
    not (BOXES.is_dir() and (DATA / OBJECTS_FILE).is_file()), reason=f"ScanRefer boxes not found under {DATA}"
)
#: centre xyz, size xyz, nyu40 id (5 chair, 7 table), ScanNet object id, as load_scannet_data.py writes a row.
ROWS = np.array([[1.0, 2.0, 0.4, 0.5, 0.5, 0.8, 5, 3], [0.0, 0.0, 0.375, 1.2, 0.8, 0.75, 7, 0]])


def _sample(tmp_path: Path, rows: np.ndarray) -> tuple[Path, Path]:
    write_label_table(tmp_path / LABELS_FILE)
    path = tmp_path / "scene0999_00_aligned_bbox.npy"
    np.save(path, rows)
    return path, tmp_path


def test_rows_become_objects_named_by_their_nyu40_class(tmp_path: Path) -> None:
    path, root = _sample(tmp_path, ROWS)
    spec = load_format("scanrefer-boxes", path, data_root=root)
    assert spec.name == "scene0999_00"
    assert [(n.id, n.text) for n in spec.nodes] == [(3, "chair"), (0, "table")]
    np.testing.assert_allclose(spec.nodes[0].box, [0.75, 1.75, 0.0, 1.25, 2.25, 0.8])


@pytest.mark.parametrize(
    ("rows", "says"),
    [
        (ROWS[:, :7], r"\(N, 8\) number array .* shape \(2, 7\)"),
        (np.where(np.arange(8) == 1, np.nan, ROWS), "row 0 has a NaN"),
        (np.vstack([ROWS, np.zeros(8)]), "row 2: nyu40 class id 0 is not in"),
        (ROWS * np.array([1, 1, 1, 1, 1, 0, 1, 1]), r"objects\[0\]: box has zero size on axis z"),
    ],
)
def test_broken_box_files_are_named(tmp_path: Path, rows: np.ndarray, says: str) -> None:
    path, root = _sample(tmp_path, rows)
    with pytest.raises(SceneFileError, match=says) as err:
        load_format("scanrefer-boxes", path, data_root=root)
    assert str(path) in str(err.value)


def _ground_truth(scene_ids: set[str]) -> dict[str, dict[int, dict]]:
    with gzip.open(DATA / OBJECTS_FILE, "rt", encoding="utf-8") as f:
        scans = (json.loads(line) for line in f)
        return {s["scene_id"]: {o["id"]: o for o in s["objects"]} for s in scans if s["scene_id"] in scene_ids}


@needs_data
def test_the_real_scanrefer_files_agree_with_scannet_ground_truth(capsys) -> None:
    """Each box of the shared samples is a ScanNet instance (id, box, its raw label's nyu40 class); ground works."""
    files = sorted(BOXES.glob("*_aligned_bbox.npy"))
    assert files
    with (DATA / LABELS_FILE).open(encoding="utf-8", newline="") as f:
        nyu40 = {r["raw_category"]: r["nyu40class"] for r in csv.DictReader(f, delimiter="\t")}
    truth = _ground_truth({p.name.removesuffix("_aligned_bbox.npy") for p in files})
    for path in files:
        spec = load_format("scanrefer-boxes", path)
        assert len(spec.nodes) == len(np.load(path))
        for node in spec.nodes:
            gt = truth[spec.name][node.id]
            assert node.text == nyu40[gt["label"]]
            np.testing.assert_allclose(node.box, gt["min"] + gt["max"], atol=1e-4)
        label = spec.nodes[0].text
        assert main(["ground", f"scanrefer-boxes:{path}", f"the {label}", "--json", "--top-k", "1"]) == 0
        assert json.loads(capsys.readouterr().out)["results"][0]["label"] == label
