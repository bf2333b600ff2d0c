"""The parse benchmark file and ``ovsg eval parse``: well-formed data, element comparison, the report."""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

import pytest

from ovsg.evaluation import parse_eval
from ovsg.evaluation.parse_eval import compare, load_benchmark, same_phrase
from ovsg.query.dsl import parse_dsl


def test_benchmark_is_well_formed() -> None:
    cases = load_benchmark()  # every "expected" parses as DSL, or this raises naming the line
    assert len(cases) >= 150
    splits = Counter(c.split for c in cases)
    assert splits["heldout"] >= 25 and splits["dev"] >= 150
    assert len({c.query for c in cases}) == len(cases)
    styles = Counter(c.style for c in cases)
    for style in ("command", "question", "description", "synonym", "passive", "agent", "region", "superlative"):
        assert styles[style] >= 5, style
    assert styles["between"] >= 8 and styles["sr3d"] >= 20
    kinds = Counter(e.type for c in cases for e in c.expected.edges)
    assert kinds["superlative"] >= 20 and kinds["abstract"] >= 25
    assert sum(e.object2 is not None for c in cases for e in c.expected.edges) >= 10


def test_bad_benchmark_line_names_the_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.jsonl"
    good = {"query": "the cup", "expected": "target @ cup", "style": "attribute", "split": "dev"}
    bad = {**good, "expected": "cup -- on table"}
    path.write_text(json.dumps(good) + "\n" + json.dumps(bad) + "\n")
    with pytest.raises(ValueError, match=r"bad.jsonl:2: line 1: expected"):
        load_benchmark(path)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_benchmark(tmp_path / "missing.jsonl")


@pytest.mark.parametrize(
    "kind, a, b, same",
    [
        ("spatial", "to the right of", "right of", True),
        ("spatial", "beneath", "under", True),
        ("spatial", "left of", "right of", False),
        ("spatial", "between", "between", True),
        ("superlative", "closer to", "closest to", True),
        ("superlative", "nearest to", "farthest from", False),
        ("abstract", "likes", "like", True),
        ("abstract", "like", "dislike", False),
    ],
)
def test_phrase_comparison(kind: str, a: str, b: str, same: bool) -> None:
    assert same_phrase(kind, a, b) is same


def test_compare_graphs() -> None:
    expected = parse_dsl("target @ book; book -- between -- lamp & mug; zoro {agent} -- like [abstract] -- book")
    swapped = parse_dsl("target @ book; zoro {agent} -- likes [abstract] -- book; book -- between -- mug & lamp")
    assert compare(expected, swapped)["exact"]
    wrong_type = parse_dsl("target @ book; book -- between -- lamp & mug; zoro -- like [abstract] -- book")
    result = compare(expected, wrong_type)
    assert not result["exact"] and result["target"]
    assert result["edges"] == (1, 2, 2)
    assert result["fields"][1] == {"subject": False, "phrase": True, "object": True, "type": True}
    assert not compare(expected, None)["target"]


def test_eval_run_prints_the_report_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    parser = argparse.ArgumentParser()
    parse_eval.add_arguments(parser)
    args = parser.parse_args(["--json", "--limit", "6", "--split", "dev"])
    assert parse_eval.run(args) == 0
    report = json.loads(capsys.readouterr().out)
    for key in (
        "benchmark",
        "parser",
        "queries",
        "exact",
        "target",
        "nodes",
        "edges",
        "edge_fields",
        "splits",
        "styles",
        "failures",
        "errors",
    ):
        assert key in report, key
    assert report["queries"] == 6 and set(report["nodes"]) == {"precision", "recall", "f1"}
    assert set(report["edge_fields"]) == {"subject", "phrase", "object", "type"}


def test_eval_run_prints_a_table(capsys: pytest.CaptureFixture[str]) -> None:
    parser = argparse.ArgumentParser()
    parse_eval.add_arguments(parser)
    assert parse_eval.run(parser.parse_args(["--limit", "3", "--failures"])) == 0
    out = capsys.readouterr().out
    assert "exact" in out and "edge fields:" in out
