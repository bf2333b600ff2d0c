"""Parse benchmark: exact-graph and per-element accuracy of a query parser on written English queries.

Each case of ``ovsg/data/parse_benchmark_v1.jsonl`` is ``{"query", "expected" (DSL),
"style", "split"}``; ``split`` is ``dev`` (looked at while the parser was written) or
``heldout`` (not looked at). Elements are compared as the grounding engine reads them:
nodes by name and type; a spatial phrase by its base relations when the geometric-rule
scorer reads both ("to the right of" = "right of"), else by its words; a superlative
by what it measures; an abstract relation by its base verb ("likes" = "like"); the two
anchors of "between" in either order. A graph is exact when its target, nodes and edges
all match.
"""

from __future__ import annotations

import argparse
import json
import logging
import re
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ovsg.parsing.base import PARSERS, QueryParser, create_parser
from ovsg.parsing.lexicon import ABSTRACT_FORMS
from ovsg.query.dsl import format_dsl, parse_dsl
from ovsg.query.graph import QueryEdge, QueryGraph
from ovsg.spatial.keywords import UnknownPhraseError, base_relations_of
from ovsg.spatial.superlatives import read_superlative

log = logging.getLogger(__name__)

BENCHMARK = Path(__file__).resolve().parent.parent / "data" / "parse_benchmark_v1.jsonl"
SPLITS = ("dev", "heldout")
FIELDS = ("subject", "phrase", "object", "type")


@dataclass(frozen=True)
class ParseCase:
    query: str
    expected: QueryGraph
    style: str
    split: str


def load_benchmark(path: str | Path | None = None) -> list[ParseCase]:
    """Read and validate a parse benchmark file (JSON lines); errors name the line."""
    path = Path(path) if path is not None else BENCHMARK
    if not path.is_file():
        raise FileNotFoundError(f"parse benchmark {str(path)!r} does not exist")
    cases = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            doc = json.loads(line)
            missing = {"query", "expected", "style", "split"} - set(doc)
            if missing:
                raise ValueError(f"missing field(s) {sorted(missing)}")
            if doc["split"] not in SPLITS:
                raise ValueError(f"split must be one of {SPLITS}, got {doc['split']!r}")
            cases.append(ParseCase(doc["query"], parse_dsl(doc["expected"]), doc["style"], doc["split"]))
        except ValueError as err:  # json.JSONDecodeError and DSLError are ValueErrors
            raise ValueError(f"{path}:{number}: {err}") from None
    return cases


# ----------------------------------------------------------------------------- comparing graphs
def _words(phrase: str) -> str:
    return " ".join(w for w in re.findall(r"[a-z]+", phrase.lower()) if w not in {"the", "a", "an", "is", "are"})


def same_phrase(kind: str, a: str, b: str) -> bool:
    """Whether two relation phrases of one type say the same to the grounding engine."""
    if kind == "spatial":
        try:
            return base_relations_of(a) == base_relations_of(b)
        except UnknownPhraseError:
            return _words(a) == _words(b)
    if kind == "superlative":
        try:
            return read_superlative(a) == read_superlative(b)
        except UnknownPhraseError:
            return _words(a) == _words(b)
    if kind == "abstract":
        return _verb(a) == _verb(b)
    return _words(a) == _words(b)


def _verb(phrase: str) -> str:
    words = [w for w in _words(phrase).split() if w not in {"to", "of", "about", "by", "towards"}]
    return " ".join(ABSTRACT_FORMS.get(w, w) for w in words)


def _objects(edge: QueryEdge) -> list[tuple[str, str]]:
    return sorted(n.key for n in edge.objects)


def field_matches(expected: QueryEdge, got: QueryEdge) -> dict[str, bool]:
    return {
        "subject": expected.subject.key == got.subject.key,
        "phrase": expected.type == got.type and same_phrase(expected.type, expected.phrase, got.phrase),
        "object": _objects(expected) == _objects(got),
        "type": expected.type == got.type,
    }


def _nodes(graph: QueryGraph) -> set[tuple[str, str]]:
    keys = {graph.target.key}
    for edge in graph.edges:
        keys.add(edge.subject.key)
        keys.update(n.key for n in edge.objects)
    return keys


def _matched_edges(expected: QueryGraph, got: QueryGraph) -> int:
    """How many edges pair up one to one with every field matching."""
    free = list(got.edges)
    matched = 0
    for edge in expected.edges:
        for k, candidate in enumerate(free):
            if all(field_matches(edge, candidate).values()):
                matched += 1
                del free[k]
                break
    return matched


def compare(expected: QueryGraph, got: QueryGraph | None) -> dict[str, Any]:
    """Per-element agreement of a parsed graph with the expected one (None: the parser failed)."""
    exp_nodes = _nodes(expected)
    if got is None:
        return {
            "exact": False,
            "target": False,
            "nodes": (0, len(exp_nodes), 0),
            "edges": (0, len(expected.edges), 0),
            "fields": [dict.fromkeys(FIELDS, False) for _ in expected.edges],
        }
    got_nodes = _nodes(got)
    matched = _matched_edges(expected, got)
    fields = []
    for edge in expected.edges:
        options = [field_matches(edge, candidate) for candidate in got.edges]
        fields.append(max(options, key=lambda f: sum(f.values())) if options else dict.fromkeys(FIELDS, False))
    target = expected.target.key == got.target.key
    return {
        "exact": target and exp_nodes == got_nodes and matched == len(expected.edges) == len(got.edges),
        "target": target,
        "nodes": (len(exp_nodes & got_nodes), len(exp_nodes), len(got_nodes)),
        "edges": (matched, len(expected.edges), len(got.edges)),
        "fields": fields,
    }


def _prf(hits: int, expected: int, got: int) -> dict[str, float]:
    precision = hits / got if got else 1.0
    recall = hits / expected if expected else 1.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    return {"precision": round(precision, 4), "recall": round(recall, 4), "f1": round(f1, 4)}


def _summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(rows)
    if n == 0:
        return {"queries": 0}
    total = {key: [sum(r[key][k] for r in rows) for k in range(3)] for key in ("nodes", "edges")}
    fields = [f for r in rows for f in r["fields"]]
    return {
        "queries": n,
        "exact": round(sum(r["exact"] for r in rows) / n, 4),
        "target": round(sum(r["target"] for r in rows) / n, 4),
        "nodes": _prf(*total["nodes"]),
        "edges": _prf(*total["edges"]),
        "edge_fields": {f: round(sum(x[f] for x in fields) / len(fields), 4) if fields else 1.0 for f in FIELDS},
        "errors": sum(r["error"] is not None for r in rows),
    }


def evaluate(parser: QueryParser, cases: list[ParseCase]) -> dict[str, Any]:
    """Parse every case and report accuracy overall, per split and per style, with the failures."""
    rows = []
    for case in cases:
        got, error = None, None
        try:
            got = parser.parse(case.query)
        except ValueError as err:
            error = str(err)
        row = compare(case.expected, got)
        row.update(case=case, got=got, error=error)
        rows.append(row)
    by_split: dict[str, list[dict[str, Any]]] = defaultdict(list)
    by_style: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        by_split[row["case"].split].append(row)
        by_style[row["case"].style].append(row)
    return {
        **_summary(rows),
        "splits": {s: _summary(by_split[s]) for s in SPLITS if by_split[s]},
        "styles": {
            s: {"queries": len(r), "exact": round(sum(x["exact"] for x in r) / len(r), 4)}
            for s, r in sorted(by_style.items())
        },
        "failures": [
            {
                "query": r["case"].query,
                "split": r["case"].split,
                "expected": format_dsl(r["case"].expected).replace("\n", "; "),
                **({"error": r["error"]} if r["error"] else {"got": format_dsl(r["got"]).replace("\n", "; ")}),
            }
            for r in rows
            if not r["exact"]
        ],
    }


# ----------------------------------------------------------------------------- command line
def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--parser", default="offline", choices=PARSERS.names(), help="query parser (default: offline)")
    parser.add_argument("--split", default="all", choices=("all", *SPLITS), help="benchmark slice (default: all)")
    parser.add_argument("--file", default=None, help="benchmark JSONL (default: the packaged parse_benchmark_v1)")
    parser.add_argument("--limit", type=int, default=None, help="only the first N cases of the slice")
    parser.add_argument("--failures", action="store_true", help="list the queries that do not parse exactly")
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args: argparse.Namespace) -> int:
    cases = load_benchmark(args.file)
    if args.split != "all":
        cases = [c for c in cases if c.split == args.split]
    if args.limit is not None:
        if args.limit < 1:
            raise ValueError(f"--limit must be >= 1, got {args.limit}")
        cases = cases[: args.limit]
    report = {"benchmark": Path(args.file or BENCHMARK).stem, "parser": args.parser, "split": args.split}
    report.update(evaluate(create_parser(args.parser), cases))
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"parse benchmark {report['benchmark']} ({args.split}), parser {args.parser}: {report['queries']} queries")
    header = f"{'slice':<10}{'queries':>8}{'exact':>8}{'target':>8}{'node F1':>9}{'edge F1':>9}{'errors':>8}"
    print(header)
    for name, s in [("all", report), *report["splits"].items()]:
        print(
            f"{name:<10}{s['queries']:>8}{s['exact']:>8.1%}{s['target']:>8.1%}"
            f"{s['nodes']['f1']:>9.3f}{s['edges']['f1']:>9.3f}{s['errors']:>8}"
        )
    fields = report["edge_fields"]
    print("edge fields: " + ", ".join(f"{k} {v:.1%}" for k, v in fields.items()))
    print("exact by style: " + ", ".join(f"{k} {v['exact']:.0%} ({v['queries']})" for k, v in report["styles"].items()))
    if args.failures:
        for f in report["failures"]:
            print(f"\n[{f['split']}] {f['query']}\n  expected: {f['expected']}")
            print(f"  got:      {f.get('got') or 'error: ' + f['error']}")
    return 0
