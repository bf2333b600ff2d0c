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
    row = dict(scan_id="scene0000_00", stimulus_id=stim, instance_type="trash can", anchors_types="['toilet']")
    rows = [
        dict(row, target_id=closest, utterance="the trash can closest to the toilet", reference_type="closest"),
        dict(row, target_id=farthest, utterance="the trash can farthest from the toilet", reference_type="farthest"),
        # a reference type the oracle has no reading for: not parsed, counted as a miss
        dict(row, target_id=closest, utterance="the trash can sideways of the toilet", reference_type="sideways"),
    ]
    path = tmp_path / "sr3d_small.csv"
    _write(path, rows)
    out = tmp_path / "predictions.jsonl"
    argv = ["eval", "referit3d", "--utterances", str(path), "--oracle-parse", "--json", "--predictions", str(out)]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["n"] == 3 and report["accuracy"] == 66.67 and report["failed_to_parse"] == 1
    assert report["breakdown"]["reference_type"]["closest"] == {"accuracy": 100.0, "n": 1}
    assert report["breakdown"]["reference_type"]["farthest"] == {"accuracy": 100.0, "n": 1}
    assert report["breakdown"]["difficulty"]["hard" if n > 2 else "easy"]["n"] == 3
    assert report["breakdown"]["view"]["view-independent"]["n"] == 3

    records = [json.loads(line) for line in out.read_text().splitlines()]
    assert [r["utterance"] for r in records] == [r["utterance"] for r in rows]
    first, _, unread = records
    assert first == {
        "scan_id": "scene0000_00",
        "utterance": "the trash can closest to the toilet",
        "graph": "target @ trash can {object}\ntrash can {object} -- closest to [superlative] -- toilet {object}",
        "parsed": True,
        "unread": [],
        "predicted_id": closest,
        "true_id": closest,
        "correct": True,
        "error": None,
        "warnings": [],
    }
    assert unread["parsed"] is False and unread["graph"] is None and unread["correct"] is False
    assert unread["predicted_id"] is None and unread["true_id"] == closest
    assert unread["unread"] == [unread["error"]] and "unknown Sr3D reference type 'sideways'" in unread["error"]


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
