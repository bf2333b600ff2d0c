"""``ovsg eval emulated`` on two tiny buildings with the oracle parse: report keys, files, reproducibility."""

from __future__ import annotations

import argparse
import json

import pytest

from ovsg.evaluation import emulated
from ovsg.scenes import default_data_root

DATA = default_data_root()
needs_data = pytest.mark.skipif(
    not (DATA / "scannet" / "objects.jsonl.gz").is_file(), reason=f"ScanNet ground truth not found under {DATA}"
)


pytestmark = pytest.mark.usefixtures("log_levels_restored")  # an in-process run mutes the ovsg loggers


def _args(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    emulated.add_arguments(parser)
    return parser.parse_args(["--buildings", "2", "--queries", "3", "--parser", "oracle", *argv])


@needs_data
def test_tiny_run_writes_the_table(tmp_path, capsys, encoders):
    out = tmp_path / "emulated"
    assert emulated.run(_args("--out", str(out), "--json", "--methods", "semantic", "likelihood")) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["benchmark"] == "emulated" and report["parser"].startswith("oracle")
    assert set(report["variants"]) == {"standard"}
    body = report["variants"]["standard"]
    assert list(body["methods"]) == ["semantic", "likelihood"]
    assert body["methods"]["semantic"]["label"] == "OVIR-3D (semantic)"
    assert list(body["queries"]) == ["object-only", "whole", "chain", "negation", "size"]  # per kind, each method
    for kind in ("object-only", "whole"):
        assert body["queries"][kind]["n"] == 6
        assert body["queries"][kind]["parse_agrees_pct"] == 100.0  # the oracle is the generated graph
        s = body["methods"]["likelihood"][kind]
        assert s["n"] == 6 and s["failed"] == 0 and s["3d"] is None
        assert set(s["bb"]["success"]) == {"top-1", "top-3"}
        assert set(s["bb"]["success"]["top-1"]) == {"0.15", "0.25", "0.5", "0.75"}
        top1, top3 = s["bb"]["success"]["top-1"]["0.5"], s["bb"]["success"]["top-3"]["0.5"]
        assert 0.0 <= top1 <= top3 <= 100.0
    m = report["manifest"]
    assert m["generator"] == "ovsg.benchmarks.emulated" and m["buildings"] == 2 and m["seed"] == 0
    assert report["paper_top1_bb"]["whole"]["likelihood"] == 58.85
    for name in ("table.md", "table.json", "queries.jsonl"):
        assert (out / name).is_file()
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        pass
    else:
        assert (out / "table.png").stat().st_size > 10_000
    markdown = (out / "table.md").read_text()
    assert "OVIR-3D (semantic)" in markdown and "OVSG-L" in markdown and "58.85" in markdown
    assert "| top-1 @0.5, % | object-only (n=6) | whole (n=6) | chain" in markdown
    for kind in ("chain", "negation", "size"):
        assert 0 < body["queries"][kind]["n"] <= 6 and body["queries"][kind]["unique_pct"] == 100.0
        assert set(body["methods"]["likelihood"][kind]["bb"]["success"]) == {"top-1", "top-3"}
    records = [json.loads(line) for line in (out / "queries.jsonl").read_text().splitlines()]
    assert len(records) == sum(q["n"] for q in body["queries"].values())
    assert {"text", "graph", "target", "methods"} <= set(records[0])
    assert len(records[0]["methods"]["likelihood"]["top"]) <= 3

    # same seed, same table (timings aside)
    again = tmp_path / "again"
    assert emulated.run(_args("--out", str(again), "--json", "--methods", "semantic", "likelihood")) == 0
    capsys.readouterr()
    second = json.loads((again / "table.json").read_text())
    assert second["variants"] == report["variants"] and second["manifest"] == report["manifest"]


@needs_data
def test_vocabulary_study_reports_both_wordings(tmp_path, capsys, encoders):
    out = tmp_path / "study"
    assert emulated.run(_args("--out", str(out), "--vocabulary-study", "--methods", "likelihood")) == 0
    text = capsys.readouterr().out
    assert "Vocabulary study" in text and "Change with the vocabulary study" in text
    report = json.loads((out / "table.json").read_text())
    assert set(report["variants"]) == {"standard", "study"}
    assert report["variants"]["study"]["queries"]["whole"]["n"] == 6


@needs_data
def test_kinds_and_ablate_flags(tmp_path, capsys, encoders):
    out = tmp_path / "negation"
    argv = ("--out", str(out), "--json", "--kinds", "negation", "--methods", "likelihood", "--ablate", "negation")
    assert emulated.run(_args(*argv)) == 0
    report = json.loads(capsys.readouterr().out)
    assert list(report["variants"]["standard"]["queries"]) == ["negation"] and report["ablate"] == ["negation"]
    assert report["command"].endswith("--ablate negation --kinds negation --methods likelihood")
    assert "ablated: negation" in (out / "table.md").read_text()


def test_methods_are_checked_and_ordered():
    assert emulated.resolve_methods(None)[:4] == ["semantic", "jaccard", "simpson", "likelihood"]
    with pytest.raises(ValueError, match="choose one of"):
        emulated.resolve_methods(["nonsense"])


DEMO_QUERIES = (
    "target @ cup; zoro {agent} -- likes [abstract] -- cup",
    "target @ cup; cup -- right of -- espresso machine",
    "target @ cup; cup -- closest to [superlative] -- sofa",
    "target @ cup; cup -- between -- espresso machine & coffee kettle",
    "target @ cup; cup -- in -- living room {region}; luffy {agent} -- owns [abstract] -- cup",
)


def test_one_match_table_ranks_as_the_engine_does(demo_graph):
    """Scoring one table per query by every method gives each method's own ``Grounder.ground`` answer."""
    from ovsg.grounding.config import GroundingConfig
    from ovsg.grounding.engine import Grounder
    from ovsg.query.dsl import parse_dsl
    from ovsg.scorers import SCORERS
    from ovsg.spatial.scorer import SPATIAL_SCORERS

    spatial = SPATIAL_SCORERS.get("rules")()
    grounders = {
        m: Grounder(demo_graph, GroundingConfig(method=m, spatial_scorer="rules"), spatial) for m in SCORERS.names()
    }
    for text in DEMO_QUERIES:
        query = parse_dsl(text)
        table = grounders["likelihood"].match_table(query.star())
        for m, grounder in grounders.items():
            expected = [r.node.key for r in grounder.ground(query, top_k=3)]
            assert [n.key for n in emulated.ranked(grounder, table, 3)] == expected, (m, text)
    target = demo_graph.nodes[0]
    assert emulated.answers(grounders, None, target, "whole")["semantic"] == {
        "top": [],
        "iou_bb": [],
        "error": "not parsed",
    }
