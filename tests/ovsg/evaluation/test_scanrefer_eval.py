"""ScanRefer-format evaluation on a small JSON file the test writes, over the shared ScanNet boxes."""

from __future__ import annotations

import json

import pytest

from ovsg.cli import main
from ovsg.evaluation.scanrefer import read_descriptions
from ovsg.scenes import ScanNetScenes, default_data_root

DATA = default_data_root()
needs_data = pytest.mark.skipif(
    not (DATA / "scannet" / "objects.jsonl.gz").is_file(), reason=f"ScanNet ground truth not found under {DATA}"
)


@needs_data
def test_scanrefer_descriptions_on_a_real_scan(tmp_path, capsys, encoders):
    spec = ScanNetScenes(DATA).load("scene0000_00")
    by_label = {}
    for n in spec.nodes:
        by_label.setdefault(n.text, []).append(n)
    fridge, toilet = by_label["refrigerator"][0], by_label["toilet"][0]
    entries = [
        {
            "scene_id": "scene0000_00",
            "object_id": str(fridge.id),
            "object_name": "refrigerator",
            "description": "this is a tall white refrigerator. it is in the kitchen.",
        },
        {
            "scene_id": "scene0000_00",
            "object_id": str(toilet.id),
            "object_name": "toilet",
            "description": "the toilet in the bathroom area.",
        },
    ]
    path = tmp_path / "scanrefer_small.json"
    path.write_text(json.dumps(entries))
    out = tmp_path / "predictions.jsonl"
    assert main(["eval", "scanrefer", "--descriptions", str(path), "--json", "--predictions", str(out)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["n"] == 2 and report["accuracy"] == 100.0
    assert report["breakdown"]["uniqueness"]["unique"]["n"] == 2
    records = [json.loads(line) for line in out.read_text().splitlines()]
    assert [(r["true_id"], r["predicted_id"], r["correct"], r["parsed"]) for r in records] == [
        (fridge.id, fridge.id, True, True),
        (toilet.id, toilet.id, True, True),
    ]
    assert all(r["unread"] == [] and r["error"] is None and r["graph"].startswith("target @ ") for r in records)
    assert records[1]["utterance"] == "the toilet in the bathroom area." and records[1]["scan_id"] == "scene0000_00"


@needs_data
def test_predictions_folder_is_checked_before_the_run(tmp_path, capsys):
    path = tmp_path / "one.json"
    path.write_text(json.dumps([{"scene_id": "scene0000_00", "object_id": "1", "description": "the chair"}]))
    argv = ["eval", "scanrefer", "--descriptions", str(path), "--predictions", str(tmp_path / "nope" / "p.jsonl")]
    assert main(argv) == 2
    assert "--predictions: folder" in capsys.readouterr().err


def test_malformed_descriptions_are_named(tmp_path):
    scans = None  # never reached: each file fails before a scene is read
    bad = tmp_path / "bad.json"
    bad.write_text('{"scene_id": "scene0000_00"}')
    with pytest.raises(ValueError, match="expected a JSON list"):
        read_descriptions(bad, scans)
    bad.write_text('[{"scene_id": "scene0000_00", "description": "a chair"}]')
    with pytest.raises(ValueError, match="entry 0 needs scene_id, object_id and description"):
        read_descriptions(bad, scans)
    bad.write_text('[{"scene_id": "scene0000_00", "object_id": "x", "description": "a chair"}]')
    with pytest.raises(ValueError, match="object_id 'x' is not an integer"):
        read_descriptions(bad, scans)
    bad.write_text("[not json")
    with pytest.raises(ValueError, match="not valid JSON"):
        read_descriptions(bad, scans)
