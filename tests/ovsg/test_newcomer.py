"""Issue 14, what a newcomer trips on: English through the Python API, listing objects, samples that say
what they took, warnings out of the progress bar, ties stated, plurals."""

from __future__ import annotations

import json
import logging
from argparse import Namespace

from ovsg.cli import main
from ovsg.evaluation.grounding_eval import GroundingItem, collected_warnings, select_items, stratified_sample
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder


def test_grounder_reads_english_as_the_cli_does(demo_graph):
    grounder = Grounder(demo_graph, GroundingConfig(spatial_scorer="rules"))
    assert grounder.ground("the cup Zoro likes")[0].node.id == 3
    assert grounder.ground("target @ cup; cup -- in -- living room {region}")[0].node.id == 8  # DSL still read


def test_identical_candidates_are_reported_as_tied(demo_graph):
    grounder = Grounder(demo_graph, GroundingConfig(spatial_scorer="rules"))
    assert [r.tied for r in grounder.ground("target @ cup", top_k=4)] == [3, 3, 3, 3]
    assert grounder.ground("the cup Zoro likes", top_k=1)[0].tied == 0


def test_ground_says_when_the_best_result_ties(capsys, encoders):
    assert main(["ground", "demo", "target @ cup", "--spatial-scorer", "rules", "--top-k", "1"]) == 0
    assert "note: the best result ties with 3 other candidates" in capsys.readouterr().out


def test_show_objects_lists_ids_labels_and_boxes(capsys):
    assert main(["show", "demo", "--objects", "--label", "Cup", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["objects"]
    assert [r["id"] for r in rows] == [3, 4, 6, 8]
    assert rows[0] == {
        "id": 3,
        "type": "object",
        "label": "cup",
        "box": {"min": [2.3, 2.05, 0.75], "max": [2.4, 2.15, 0.86]},
    }
    assert main(["show", "demo", "--objects"]) == 0
    assert "id zoro  agent 'Zoro'  box min" in capsys.readouterr().out


def test_a_scene_of_one_node_is_one_node(tmp_path, capsys):
    path = tmp_path / "one.json"
    path.write_text(json.dumps({"objects": [{"id": 1, "label": "cup", "box": {"min": [0, 0, 0], "max": [1, 1, 1]}}]}))
    assert main(["show", str(path)]) == 0
    assert ": 1 node\n" in capsys.readouterr().out


def _items() -> list[GroundingItem]:
    # file order: 60 of one reference type first, then 30 and 10 of two others (as Sr3D's files are)
    kinds = ["closest"] * 60 + ["left"] * 30 + ["between"] * 10
    return [GroundingItem("scene0000_00", i, f"u{i}", {"reference_type": k}) for i, k in enumerate(kinds)]


def test_a_stratified_sample_keeps_the_mix_and_its_seed():
    sample = stratified_sample(_items(), 20, seed=3)
    kinds = [item.tags["reference_type"] for item in sample]
    assert (kinds.count("closest"), kinds.count("left"), kinds.count("between")) == (12, 6, 2)
    assert sample == stratified_sample(_items(), 20, seed=3) != stratified_sample(_items(), 20, seed=4)
    assert [item.target_id for item in sample] == sorted(item.target_id for item in sample)  # file order


def test_the_report_says_what_was_taken():
    items = _items()
    _, said = select_items(items, Namespace(limit=None, sample=10, seed=0))
    assert said == "stratified sample of 10 of 100 (seed 0; strata: reference_type)"
    assert select_items(items[:5], Namespace(limit=5, sample=None, seed=0))[1] == (
        "the first 5 in file order (--limit; not a sample)"
    )


def test_benchmark_warnings_are_collected_not_printed(capsys):
    logger = logging.getLogger("ovsg.grounding.engine")
    with collected_warnings(show=False) as collector:
        logger.warning("no object resembles %r", "flibber")
    assert collector.messages == ["no object resembles 'flibber'"]
    assert capsys.readouterr().err == ""
    assert logging.getLogger("ovsg").propagate  # restored
