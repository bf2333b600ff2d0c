"""``ovsg eval ablations``: each part switched off in turn, on small development-style files the test writes."""

from __future__ import annotations

import csv
import json

import pytest

from ovsg.cli import main
from ovsg.evaluation.ablations import FULL, format_table
from ovsg.evaluation.grounding_eval import GroundingItem
from ovsg.evaluation.referit3d import standard_items
from ovsg.scenes import default_data_root

DATA = default_data_root()
needs_data = pytest.mark.skipif(
    not (DATA / "scannet" / "objects.jsonl.gz").is_file(), reason=f"ScanNet ground truth not found under {DATA}"
)


def _item(mentions: str, guessed: str) -> GroundingItem:
    return GroundingItem("s", 1, "the mug", analysis={"mentions_target_class": mentions, "correct_guess": guessed})


def test_standard_filter_keeps_rows_true_in_both_columns():
    items = [_item("True", "True"), _item("True", "False"), _item("False", "True"), _item("true", "TRUE")]
    assert standard_items(items) == [items[0], items[3]]
    with pytest.raises(ValueError, match="--standard needs Nr3D's mentions_target_class and correct_guess"):
        standard_items([GroundingItem("s", 1, "the mug")])


def test_table_shows_each_ablation_against_all_parts():
    table = {FULL: {"Nr3D": 60.0, "ScanRefer": 55.5}, "without trees": {"Nr3D": 58.25, "ScanRefer": 55.5}}
    lines = format_table(table).splitlines()
    assert lines[0] == "| grounding | Nr3D | ScanRefer |"
    assert lines[2] == "| all parts | 60.00 | 55.50 |"
    assert lines[3] == "| without trees | 58.25 (-1.75) | 55.50 (+0.00) |"


@needs_data
def test_ablations_run_every_config_on_the_same_parse(tmp_path, capsys, encoders):
    """scene0000_00: one Nr3D-style row, grounded with all parts and with two switched off."""
    from ovsg.scenes import ScanNetScenes

    spec = ScanNetScenes(DATA).load("scene0000_00")
    stools = [n for n in spec.nodes if n.text == "stool"]
    assert len(stools) >= 2
    rows = [
        {
            "scan_id": "scene0000_00",
            "target_id": stools[0].id,
            "utterance": "the stool",
            "mentions_target_class": "True",
            "correct_guess": "True",
        }
    ]
    path = tmp_path / "nr3d_small.csv"
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    assert main(["eval", "ablations", "--nr3d", str(path), "--parts", "negation", "trees", "--json"]) == 0
    table = json.loads(capsys.readouterr().out)
    assert list(table) == [FULL, "without negation", "without trees"]
    assert set(table[FULL]) == {"Nr3D"}
    # a query with neither negation nor a tree grounds the same whatever is switched off
    assert table["without negation"] == table["without trees"] == table[FULL]


def test_no_set_named_is_an_error(capsys):
    assert main(["eval", "ablations"]) == 2
    assert "name at least one development set" in capsys.readouterr().err
