"""The parse benchmarks and ``ovsg eval parse``: well-formed data, element comparison, the report."""

from __future__ import annotations

import argparse
import csv
import json
import random
from collections import Counter
from pathlib import Path

import pytest

from ovsg.evaluation import parse_eval
from ovsg.evaluation.parse_eval import (
    CONSTRUCTIONS,
    REAL_BENCHMARK,
    compare,
    evaluate,
    load_benchmark,
    load_real_benchmark,
    print_report,
    same_phrase,
)
from ovsg.parsing.base import QueryParser
from ovsg.query.dsl import parse_dsl
from ovsg.query.graph import QueryGraph
from ovsg.scenes import default_data_root

DATA_ROOT = default_data_root()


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


# ----------------------------------------------------------------------------- the real-sentence benchmark
def test_real_benchmark_is_well_formed() -> None:
    cases = load_real_benchmark()  # every "expected" parses with parse_dsl, or this raises naming the line
    for path, split in zip(REAL_BENCHMARK, ("dev", "heldout")):
        assert {c.split for c in load_real_benchmark([path])} == {split}, path
    splits = Counter(c.split for c in cases)
    assert len(cases) >= 320 and splits["dev"] >= 200 and splits["heldout"] >= 120
    for split in ("dev", "heldout"):
        assert Counter(c.source for c in cases if c.split == split) == {
            "nr3d": splits[split] // 2,
            "scanrefer": splits[split] // 2,
        }
    assert len({c.id for c in cases}) == len({c.query for c in cases}) == len(cases)
    tags = Counter(t for c in cases for t in c.constructions)
    for tag in ("negation", "viewpoint", "ordinal", "comparative-own-kind", "chain", "between", "multi-sentence"):
        assert tags[tag] >= 10, tag
    assert tags["attribute-colour"] >= 100 and tags["attribute-size"] >= 30
    edges = [e for c in cases for e in c.expected.edges]
    assert sum(e.negated for e in edges) >= 10 and sum(e.rank > 1 for e in edges) >= 10
    assert sum(c.expected.viewpoint is not None for c in cases) >= 20


def test_real_benchmark_tags_agree_with_the_graphs() -> None:
    for case in load_real_benchmark():
        g, tags = case.expected, set(case.constructions)
        assert ("negation" in tags) == any(e.negated for e in g.edges), case.id
        assert ("viewpoint" in tags) == (g.viewpoint is not None), case.id
        assert ("chain" in tags) == any(b.depth > 1 for b in g.tree()), case.id
        assert ("target-only" in tags) == (not g.edges), case.id
        assert any(t.startswith("attribute-") for t in tags) == any(n.attributes for n in g.nodes()), case.id
        assert len(g.tree()) == len(g.edges), f"{case.id}: every edge belongs to the target's tree"


def _draw_real_sentences(root: Path) -> list[tuple[str, str, int, str, str]]:
    """The documented selection: seed 0; 160 Nr3D rows of the standard filter, then 160 ScanRefer rows."""
    with (root / "referit3d" / "nr3d_train_sample1000.csv").open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    nr3d = [(i, r) for i, r in enumerate(rows) if r["mentions_target_class"] == r["correct_guess"] == "True"]
    scanrefer = list(enumerate(json.loads((root / "scanrefer" / "scanrefer_train_sample1000.json").read_text())))
    rng = random.Random(0)
    drawn = []
    for k, (i, r) in enumerate(rng.sample(nr3d, 160)):
        drawn.append(
            (f"nr3d-{i:04d}", r["scan_id"], int(r["target_id"]), r["utterance"], "dev" if k < 100 else "heldout")
        )
    for k, (i, d) in enumerate(rng.sample(scanrefer, 160)):
        drawn.append(
            (
                f"scanrefer-{i:04d}",
                d["scene_id"],
                int(d["object_id"]),
                d["description"],
                "dev" if k < 100 else "heldout",
            )
        )
    return drawn


def test_real_benchmark_is_the_documented_draw() -> None:
    if not (DATA_ROOT / "referit3d" / "nr3d_train_sample1000.csv").is_file():
        pytest.skip(f"the development sets are not in {DATA_ROOT}")
    got = sorted((c.id, c.scan_id, c.target_id, c.query, c.split) for c in load_real_benchmark())
    assert got == sorted(_draw_real_sentences(DATA_ROOT))


# ----------------------------------------------------------------------------- comparing graphs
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
    assert compare(expected, swapped).exact
    wrong_type = parse_dsl("target @ book; book -- between -- lamp & mug; zoro -- like [abstract] -- book")
    result = compare(expected, wrong_type)
    assert not result.exact and result.target
    assert result.edges == (1, 2, 2)
    assert result.fields[1] == {"subject": False, "phrase": True, "object": True, "type": True}
    assert not compare(expected, None).target


def test_attributes_compare_as_a_set_apart_from_the_nodes() -> None:
    expected = parse_dsl("target @ box (brown, large); box -- on -- shelf (white)")
    assert compare(expected, parse_dsl("target @ box (large, brown); box -- on -- shelf (white)")).exact
    missed = compare(expected, parse_dsl("target @ box (brown); box -- on -- shelf"))
    assert not missed.exact and missed.target and missed.edges == (1, 1, 1)
    assert missed.attributes == (1, 3, 1) and missed.nodes == (2, 2, 2)
    assert not compare(expected, parse_dsl("target @ brown box; brown box -- on -- shelf")).target


def test_negation_and_rank_belong_to_the_phrase() -> None:
    expected = parse_dsl("target @ chair; bag -- !on -- chair; chair -- second leftmost [superlative]")
    assert compare(
        expected, parse_dsl("target @ chair; chair -- second leftmost [superlative]; bag -- !on -- chair")
    ).exact
    flipped = compare(expected, parse_dsl("target @ chair; bag -- on -- chair; chair -- leftmost [superlative]"))
    assert flipped.edges == (0, 2, 2) and flipped.fields[0]["subject"] and not flipped.fields[0]["phrase"]


@pytest.mark.parametrize(
    "got, agrees",
    [
        ("view @ door -> window", True),
        ("view @ Door {object} -> window", True),
        ("view @ -> window", False),
        ("view @ window -> door", False),
        ("", False),
    ],
)
def test_viewpoint_comparison(got: str, agrees: bool) -> None:
    expected = parse_dsl("target @ lamp; lamp -- leftmost [superlative]; view @ door -> window")
    result = compare(expected, parse_dsl(f"target @ lamp; lamp -- leftmost [superlative]; {got}"))
    assert result.viewpoint is agrees and result.exact is agrees
    assert compare(parse_dsl("target @ lamp"), parse_dsl("target @ lamp")).viewpoint is None
    assert compare(parse_dsl("target @ lamp"), parse_dsl("target @ lamp; view @ door")).viewpoint is False


# ----------------------------------------------------------------------------- the report, on a benchmark of our own
class _AnswerParser(QueryParser):
    """Answers from a table; a query it does not know makes it raise, as a broken parser would."""

    def __init__(self, answers: dict[str, str]) -> None:
        self.answers = answers

    def parse(self, text, vocabulary=None) -> QueryGraph:  # type: ignore[no-untyped-def]
        if text not in self.answers:
            raise KeyError(text)
        return parse_dsl(self.answers[text])


TINY = [
    (
        "the lamp on the little desk",
        "target @ lamp; lamp -- on -- desk (little)",
        ["relation", "attribute-size"],
        "dev",
    ),
    ("the mug that has no spoon in it", "target @ mug; spoon -- !in -- mug", ["negation", "possession"], "dev"),
    (
        "standing at the sofa, the second stool from the right",
        "target @ stool; stool -- second rightmost [superlative]; view @ sofa",
        ["viewpoint", "ordinal"],
        "heldout",
    ),
    (
        "a green plant. it is next to a crate.",
        "target @ plant (green); plant -- next to -- crate",
        ["attribute-colour", "relation", "multi-sentence"],
        "heldout",
    ),
]
ANSWERS = {
    "the lamp on the little desk": "target @ lamp; lamp -- on -- desk (little)",  # exact
    "the mug that has no spoon in it": "target @ mug; spoon -- in -- mug",  # negation lost
    "standing at the sofa, the second stool from the right": "target @ stool; stool -- rightmost [superlative]",
    # "a green plant ...": the parser raises
}


def _write_tiny(tmp_path: Path) -> list[Path]:
    paths = []
    for split in ("dev", "heldout"):
        path = tmp_path / f"tiny_{split}.jsonl"
        with path.open("w") as f:
            for k, (text, dsl, tags, s) in enumerate(TINY):
                if s == split:
                    doc = {
                        "id": f"t{k}",
                        "source": "nr3d" if k % 2 else "scanrefer",
                        "scan_id": "scene9999_00",
                        "target_id": k,
                        "utterance": text,
                        "expected": dsl,
                        "constructions": tags,
                        "split": s,
                    }
                    f.write(json.dumps(doc) + "\n")
        paths.append(path)
    return paths


def test_real_report_counts_a_raise_as_a_failed_parse_and_withholds_heldout_failures(tmp_path: Path) -> None:
    cases = load_real_benchmark(_write_tiny(tmp_path))
    report = evaluate(
        _AnswerParser(ANSWERS), cases, benchmark="tiny", tag_kind="construction", list_heldout_failures=False
    )
    assert report.overall.queries == 4 and report.overall.errors == 1
    assert report.splits["dev"].exact == 0.5 and report.splits["heldout"].exact == 0.0
    assert report.overall.target == 0.75
    assert report.splits["heldout"].viewpoint == 0.0 and report.splits["dev"].viewpoint is None
    assert report.tags["dev"]["negation"].exact == 0.0 and report.tags["dev"]["relation"].exact == 1.0
    assert report.tags["heldout"]["ordinal"].edges.f1 == 0.0
    assert list(report.tags["all"]) == [t for t in CONSTRUCTIONS if t in report.tags["all"]]
    assert [f.id for f in report.failures] == ["t1"] and report.withheld_failures == 2
    doc = report.to_json()
    assert doc["constructions"]["heldout"]["viewpoint"] == {"queries": 1, "exact": 0.0, "target": 1.0, "edge_f1": 0.0}
    assert (
        doc["withheld_failures"] == 2
        and doc["failures"][0]["got"] == "target @ mug {object}; spoon {object} -- in [spatial] -- mug {object}"
    )


def test_real_report_prints_the_construction_table(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    report = evaluate(
        _AnswerParser(ANSWERS),
        load_real_benchmark(_write_tiny(tmp_path)),
        tag_kind="construction",
        list_heldout_failures=False,
    )
    print_report(report, failures=True)
    out = capsys.readouterr().out
    assert "by construction" in out and "attr F1" in out
    assert "the mug that has no spoon in it" in out and "a green plant" not in out
    assert "2 held-out failures not listed" in out


def test_eval_run_on_the_real_benchmark(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(parse_eval, "create_parser", lambda name: _AnswerParser(ANSWERS))
    parser = argparse.ArgumentParser()
    parse_eval.add_arguments(parser)
    files = [str(p) for p in _write_tiny(tmp_path)]
    assert (
        parse_eval.run(parser.parse_args(["--benchmark", "real", "--file", *files, "--json", "--split", "heldout"]))
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    assert doc["queries"] == 2 and doc["errors"] == 1 and doc["failures"] == [] and doc["withheld_failures"] == 2
    assert set(doc["splits"]) == {"heldout"} and doc["benchmark"] == "tiny_dev+tiny_heldout"


@pytest.mark.parametrize(
    "change, message",
    [
        ({"constructions": ["relation", "sarcasm"]}, r"tiny_dev.jsonl:1: unknown construction\(s\) \['sarcasm'\]"),
        ({"constructions": []}, "non-empty list"),
        ({"source": "sr3d"}, "source must be one of"),
        ({"target_id": "4"}, "target_id must be an integer"),
        ({"split": "test"}, "split must be one of"),
        ({"expected": "target @ lamp; view @"}, r"tiny_dev.jsonl:1: line 2: a viewpoint names"),
    ],
)
def test_bad_real_benchmark_line_names_the_line(tmp_path: Path, change: dict, message: str) -> None:
    dev, heldout = _write_tiny(tmp_path)
    first, *rest = dev.read_text().splitlines()
    dev.write_text("\n".join([json.dumps({**json.loads(first), **change}), *rest]) + "\n")
    with pytest.raises(ValueError, match=message):
        load_real_benchmark([dev, heldout])


def test_a_repeated_id_is_refused(tmp_path: Path) -> None:
    dev, _ = _write_tiny(tmp_path)
    with pytest.raises(ValueError, match=r"id 't0' is already used at .*tiny_dev.jsonl:1"):
        load_real_benchmark([dev, dev])


# ----------------------------------------------------------------------------- the bundled benchmark's command line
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
    assert "exact" in out and "edge fields:" in out and "by construction" not in out
