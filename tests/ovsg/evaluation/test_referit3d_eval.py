"""ReferIt3D-format evaluation on a small CSV the test writes, over the shared ScanNet boxes."""

from __future__ import annotations

import csv
import json

import pytest

from ovsg.cli import main
from ovsg.evaluation.referit3d import read_utterances
from ovsg.scenes import default_data_root

DATA = default_data_root()
needs_data = pytest.mark.skipif(
    not (DATA / "scannet" / "objects.jsonl.gz").is_file(), reason=f"ScanNet ground truth not found under {DATA}"
)
COLUMNS = ["scan_id", "target_id", "utterance", "stimulus_id", "reference_type", "instance_type", "anchors_types"]


def _write(path, rows):
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)


def _closest_and_farthest(anchor_label: str, target_label: str):
    """The ground truth computed independently of ovsg's superlative code: box gap to the anchor."""
    import numpy as np

    from ovsg.graph.box import box_gap
    from ovsg.scenes import ScanNetScenes

    spec = ScanNetScenes(DATA).load("scene0000_00")
    anchor = next(n for n in spec.nodes if n.text == anchor_label)
    targets = [n for n in spec.nodes if n.text == target_label]
    gaps = np.array([float(box_gap(t.box, anchor.box)) for t in targets])
    return targets[int(gaps.argmin())].id, targets[int(gaps.argmax())].id, len(targets)


@needs_data
def test_oracle_parse_on_a_small_csv(tmp_path, capsys, encoders):
    closest, farthest, n = _closest_and_farthest("toilet", "trash can")
    stim = f"scene0000_00-trash can-{n}-{closest}-x"
    rows = [
        dict(
            scan_id="scene0000_00",
            target_id=closest,
            utterance="the trash can closest to the toilet",
            stimulus_id=stim,
            reference_type="closest",
            instance_type="trash can",
            anchors_types="['toilet']",
        ),
        dict(
            scan_id="scene0000_00",
            target_id=farthest,
            utterance="the trash can farthest from the toilet",
            stimulus_id=stim,
            reference_type="farthest",
            instance_type="trash can",
            anchors_types="['toilet']",
        ),
    ]
    path = tmp_path / "sr3d_small.csv"
    _write(path, rows)
    assert main(["eval", "referit3d", "--utterances", str(path), "--oracle-parse", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["n"] == 2 and report["accuracy"] == 100.0
    assert set(report["breakdown"]["reference_type"]) == {"closest", "farthest"}
    assert report["breakdown"]["difficulty"]["hard" if n > 2 else "easy"]["n"] == 2
    assert report["breakdown"]["view"]["view-independent"]["n"] == 2


def test_tags_come_from_optional_columns(tmp_path):
    path = tmp_path / "nr3d_like.csv"
    with path.open("w", newline="") as f:
        f.write("scan_id,target_id,utterance,stimulus_id\n")
        f.write("scene0000_00,3,facing the bed it is the chair on the left,scene0000_00-chair-4-3-1-2-5\n")
    (item,) = read_utterances([path])
    assert item.tags == {"difficulty": "hard", "view": "view-dependent"}
    assert item.analysis == {}


def test_missing_columns_and_bad_ids_are_named(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("scan_id,utterance\nscene0000_00,the chair\n")
    with pytest.raises(ValueError, match="missing column.*target_id"):
        read_utterances([bad])
    bad.write_text("scan_id,target_id,utterance\nscene0000_00,seven,the chair\n")
    with pytest.raises(ValueError, match=r"bad.csv:2: target_id 'seven'"):
        read_utterances([bad])
    with pytest.raises(FileNotFoundError, match="nope.csv"):
        read_utterances([tmp_path / "nope.csv"])
