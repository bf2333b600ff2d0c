"""Parse benchmarks: exact-graph and per-element accuracy of a query parser on written queries and real sentences.

Two benchmarks. ``bundled`` (the default, ``ovsg/data/parse_benchmark_v1.jsonl``): written
queries, each ``{"query", "expected" (DSL), "style", "split"}``. ``real``
(``ovsg/data/parse_benchmark_real_v1_{dev,heldout}.jsonl``): human sentences of the Nr3D and
ScanRefer development samples, each ``{"id", "source", "scan_id", "target_id", "utterance",
"expected" (DSL), "constructions", "split"}``, with a hand-written query graph and the
constructions it uses (``CONSTRUCTIONS``; docs/query_language.md has the annotation rules).
``split`` is ``dev`` (looked at while the parser is written) or ``heldout`` (not looked at);
held-out sentences of the real benchmark are never listed among the failures.

Elements are compared as the grounding engine reads them:
- nodes by name (case-insensitively) and type; a node's attributes are compared apart, as a
  set of (node, attribute) pairs, so a missed colour costs the attribute score, not every
  edge of its node;
- a spatial phrase by its base relations when the geometric-rule scorer reads both ("to the
  right of" = "right of"), else by its words; a superlative by what it measures, and by its
  ordinal rank; an abstract relation by its base verb ("likes" = "like"); the two anchors of
  "between" in either order; a negated edge only matches a negated edge;
- the viewpoint by its position and facing nodes (either may be absent; both must agree).
A graph is exact when its target, nodes, edges, attributes and viewpoint all match. A parser
that raises on a query has parsed nothing: the query counts, with every element missed.
"""

from __future__ import annotations

import argparse
import json
import logging
import re
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

from ovsg.parsing.base import PARSERS, QueryParser, create_parser
from ovsg.parsing.lexicon import ABSTRACT_FORMS
from ovsg.query.dsl import format_dsl, parse_dsl
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode
from ovsg.spatial.keywords import UnknownPhraseError, base_relations_of
from ovsg.spatial.superlatives import read_superlative

log = logging.getLogger(__name__)

DATA = Path(__file__).resolve().parent.parent / "data"
BENCHMARK = DATA / "parse_benchmark_v1.jsonl"
SPLITS = ("dev", "heldout")
REAL_BENCHMARK = tuple(DATA / f"parse_benchmark_real_v1_{split}.jsonl" for split in SPLITS)
SOURCES = ("nr3d", "scanrefer")
FIELDS = ("subject", "phrase", "object", "type")
#: The constructions a real sentence is tagged with; the table of ``ovsg eval parse --benchmark real``.
CONSTRUCTIONS: dict[str, str] = {
    "relation": "a spatial or abstract relation to another entity",
    "between": "a relation with two anchors",
    "superlative": "a superlative measured to an anchor ('closest to the door')",
    "comparative-own-kind": "the target compared with its own kind ('the larger of the two', 'the left one')",
    "ordinal": "a rank or the middle ('second from the left', 'the middle one')",
    "attribute-colour": "a colour word kept as an attribute",
    "attribute-size": "a size or shape word kept as an attribute",
    "attribute-material": "a material word kept as an attribute",
    "attribute-other": "a state or pattern word kept as an attribute ('open', 'plaid')",
    "negation": "a negated relation ('not', 'no', 'without', 'by itself')",
    "viewpoint": "where the speaker stands or what they face",
    "collective": "a collective noun standing for its members ('the row of chairs')",
    "reference": "'other', 'another', 'the one', or a pronoun naming an entity",
    "possession": "'X with / that has / containing Y': Y is the relation's subject",
    "chain": "an anchor with a relation of its own (a tree deeper than the star)",
    "region": "a room or place node",
    "agent": "a person node",
    "multi-sentence": "several sentences merged into one graph",
    "part": "a part of an entity (legs, doors, a screen) left out of the graph",
    "typo": "a misspelling, a doubled or missing word, all capitals",
    "unexpressed": "something the graph cannot state (counts, 'only', orientations), left out",
    "target-only": "the graph is the target alone (with its attributes)",
}


@dataclass(frozen=True)
class ParseCase:
    query: str
    expected: QueryGraph
    style: str
    split: str

    @property
    def tags(self) -> tuple[str, ...]:
        return (self.style,)


@dataclass(frozen=True)
class RealCase:
    """A human sentence of a development set with its hand-written query graph."""

    id: str
    source: str
    scan_id: str
    target_id: int
    query: str
    expected: QueryGraph
    constructions: tuple[str, ...]
    split: str

    @property
    def tags(self) -> tuple[str, ...]:
        return self.constructions


Case = ParseCase | RealCase


def load_benchmark(path: str | Path | None = None) -> list[ParseCase]:
    """Read and validate a parse benchmark file (JSON lines); errors name the line."""
    path = Path(path) if path is not None else BENCHMARK
    cases = []
    for where, doc in _json_lines(path):
        try:
            _require(doc, ("query", "expected", "style", "split"))
            cases.append(ParseCase(doc["query"], parse_dsl(doc["expected"]), doc["style"], doc["split"]))
        except ValueError as err:  # json.JSONDecodeError and DSLError are ValueErrors
            raise ValueError(f"{where}: {err}") from None
    return cases


def load_real_benchmark(paths: Sequence[str | Path] | None = None) -> list[RealCase]:
    """Read and validate the real-sentence benchmark (its dev and held-out files); errors name the line."""
    cases: list[RealCase] = []
    seen: dict[str, str] = {}
    for path in [Path(p) for p in paths] if paths is not None else REAL_BENCHMARK:
        for where, doc in _json_lines(path):
            try:
                _require(doc, ("id", "source", "scan_id", "target_id", "utterance", "expected", "constructions"))
                if doc["id"] in seen:
                    raise ValueError(f"id {doc['id']!r} is already used at {seen[doc['id']]}")
                if doc["source"] not in SOURCES:
                    raise ValueError(f"source must be one of {SOURCES}, got {doc['source']!r}")
                if not isinstance(doc["target_id"], int) or isinstance(doc["target_id"], bool):
                    raise ValueError(f"target_id must be an integer object id, got {doc['target_id']!r}")
                tags = doc["constructions"]
                if not isinstance(tags, list) or not tags:
                    raise ValueError("constructions must be a non-empty list of tags")
                unknown = sorted(set(tags) - set(CONSTRUCTIONS))
                if unknown:
                    raise ValueError(f"unknown construction(s) {unknown}; known: {', '.join(CONSTRUCTIONS)}")
                expected = parse_dsl(doc["expected"])
            except ValueError as err:
                raise ValueError(f"{where}: {err}") from None
            seen[doc["id"]] = where
            cases.append(
                RealCase(
                    doc["id"],
                    doc["source"],
                    doc["scan_id"],
                    doc["target_id"],
                    doc["utterance"],
                    expected,
                    tuple(tags),
                    doc["split"],
                )
            )
    return cases


def _json_lines(path: Path) -> list[tuple[str, dict[str, Any]]]:
    if not path.is_file():
        raise FileNotFoundError(f"parse benchmark {str(path)!r} does not exist")
    out = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if line.strip():
            try:
                doc = json.loads(line)
            except ValueError as err:
                raise ValueError(f"{path}:{number}: {err}") from None
            if not isinstance(doc, dict):
                raise ValueError(f"{path}:{number}: a case is a JSON object, got {type(doc).__name__}")
            out.append((f"{path}:{number}", doc))
    return out


def _require(doc: dict[str, Any], fields: tuple[str, ...]) -> None:
    missing = set(fields + ("split",)) - set(doc)
    if missing:
        raise ValueError(f"missing field(s) {sorted(missing)}")
    if doc["split"] not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, got {doc['split']!r}")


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


NodeId = tuple[str, str]


def _id(node: QueryNode) -> NodeId:
    """What identifies a node in the comparison: its name and type (attributes are scored apart)."""
    return (node.name.lower(), node.type)


def _objects(edge: QueryEdge) -> list[NodeId]:
    return sorted(_id(n) for n in edge.objects)


def field_matches(expected: QueryEdge, got: QueryEdge) -> dict[str, bool]:
    """Which fields of two edges agree; the phrase includes its negation and rank."""
    return {
        "subject": _id(expected.subject) == _id(got.subject),
        "phrase": expected.type == got.type
        and expected.negated == got.negated
        and expected.rank == got.rank
        and same_phrase(expected.type, expected.phrase, got.phrase),
        "object": _objects(expected) == _objects(got),
        "type": expected.type == got.type,
    }


def _nodes(graph: QueryGraph) -> set[NodeId]:
    return {_id(n) for n in graph.nodes()}


def _attributes(graph: QueryGraph) -> set[tuple[NodeId, str]]:
    return {(_id(n), a) for n in graph.nodes() for a in n.attributes}


def _viewpoint(graph: QueryGraph) -> tuple[NodeId | None, NodeId | None] | None:
    view = graph.viewpoint
    if view is None:
        return None
    return (_id(view.position) if view.position else None, _id(view.facing) if view.facing else None)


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


Counts = tuple[int, int, int]  # (hits, expected, got)


@dataclass(frozen=True)
class Comparison:
    """Agreement of one parsed graph with the expected one."""

    exact: bool
    target: bool
    nodes: Counts
    edges: Counts
    attributes: Counts
    #: Whether the viewpoints agree; None when neither graph has one.
    viewpoint: bool | None
    #: Per expected edge, the fields of its best-matching parsed edge.
    fields: list[dict[str, bool]]


def compare(expected: QueryGraph, got: QueryGraph | None) -> Comparison:
    """Per-element agreement of a parsed graph with the expected one (None: the parser failed)."""
    exp_nodes, exp_attrs, exp_view = _nodes(expected), _attributes(expected), _viewpoint(expected)
    if got is None:
        return Comparison(
            exact=False,
            target=False,
            nodes=(0, len(exp_nodes), 0),
            edges=(0, len(expected.edges), 0),
            attributes=(0, len(exp_attrs), 0),
            viewpoint=None if exp_view is None else False,
            fields=[dict.fromkeys(FIELDS, False) for _ in expected.edges],
        )
    got_nodes, got_attrs, got_view = _nodes(got), _attributes(got), _viewpoint(got)
    matched = _matched_edges(expected, got)
    fields = []
    for edge in expected.edges:
        options = [field_matches(edge, candidate) for candidate in got.edges]
        fields.append(max(options, key=lambda f: sum(f.values())) if options else dict.fromkeys(FIELDS, False))
    target = _id(expected.target) == _id(got.target)
    viewpoint = None if exp_view is None and got_view is None else exp_view == got_view
    return Comparison(
        exact=target
        and exp_nodes == got_nodes
        and matched == len(expected.edges) == len(got.edges)
        and exp_attrs == got_attrs
        and viewpoint is not False,
        target=target,
        nodes=(len(exp_nodes & got_nodes), len(exp_nodes), len(got_nodes)),
        edges=(matched, len(expected.edges), len(got.edges)),
        attributes=(len(exp_attrs & got_attrs), len(exp_attrs), len(got_attrs)),
        viewpoint=viewpoint,
        fields=fields,
    )


# ----------------------------------------------------------------------------- the report
@dataclass(frozen=True)
class PRF:
    precision: float
    recall: float
    f1: float

    @classmethod
    def of(cls, hits: int, expected: int, got: int) -> PRF:
        precision = hits / got if got else 1.0
        recall = hits / expected if expected else 1.0
        f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
        return cls(round(precision, 4), round(recall, 4), round(f1, 4))


@dataclass(frozen=True)
class Summary:
    """Accuracy over a slice of the benchmark."""

    queries: int
    exact: float
    target: float
    nodes: PRF
    edges: PRF
    attributes: PRF
    #: Share of queries with a viewpoint (expected or parsed) whose viewpoint is right; None when none has one.
    viewpoint: float | None
    edge_fields: dict[str, float]
    errors: int

    @classmethod
    def of(cls, rows: list[tuple[Comparison, str | None]]) -> Summary:
        n = len(rows)
        total = {
            key: [sum(getattr(c, key)[k] for c, _ in rows) for k in range(3)]
            for key in ("nodes", "edges", "attributes")
        }
        fields = [f for c, _ in rows for f in c.fields]
        views = [c.viewpoint for c, _ in rows if c.viewpoint is not None]
        return cls(
            queries=n,
            exact=round(sum(c.exact for c, _ in rows) / n, 4) if n else 0.0,
            target=round(sum(c.target for c, _ in rows) / n, 4) if n else 0.0,
            nodes=PRF.of(*total["nodes"]),
            edges=PRF.of(*total["edges"]),
            attributes=PRF.of(*total["attributes"]),
            viewpoint=round(sum(views) / len(views), 4) if views else None,
            edge_fields={f: round(sum(x[f] for x in fields) / len(fields), 4) if fields else 1.0 for f in FIELDS},
            errors=sum(error is not None for _, error in rows),
        )


@dataclass(frozen=True)
class Failure:
    query: str
    split: str
    expected: str
    got: str | None
    error: str | None
    id: str | None = None


@dataclass(frozen=True)
class ParseReport:
    """What ``ovsg eval parse`` measured; ``to_json`` and ``print_report`` present it."""

    benchmark: str
    parser: str
    split: str
    #: "style" (the bundled benchmark) or "construction" (the real one): what ``tags`` counts.
    tag_kind: Literal["style", "construction"]
    overall: Summary
    splits: dict[str, Summary]
    #: Per slice ("all", then each split present), per tag, the summary of the queries with that tag.
    tags: dict[str, dict[str, Summary]]
    failures: list[Failure] = field(default_factory=list)
    #: Held-out failures of the real benchmark, counted but not listed.
    withheld_failures: int = 0

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"benchmark": self.benchmark, "parser": self.parser, "split": self.split}
        out.update(asdict(self.overall))
        out["splits"] = {s: asdict(v) for s, v in self.splits.items()}
        if self.tag_kind == "style":
            out["styles"] = {t: {"queries": v.queries, "exact": v.exact} for t, v in self.tags["all"].items()}
        else:
            out["constructions"] = {
                s: {
                    t: {"queries": v.queries, "exact": v.exact, "target": v.target, "edge_f1": v.edges.f1}
                    for t, v in r.items()
                }
                for s, r in self.tags.items()
            }
            out["withheld_failures"] = self.withheld_failures
        out["failures"] = [
            {k: v for k, v in asdict(f).items() if v is not None or k in {"query", "split", "expected"}}
            for f in self.failures
        ]
        return out


def _dsl_line(graph: QueryGraph) -> str:
    return format_dsl(graph).replace("\n", "; ")


def evaluate(
    parser: QueryParser,
    cases: Sequence[Case],
    *,
    benchmark: str = "bundled",
    parser_name: str = "offline",
    split: str = "all",
    tag_kind: Literal["style", "construction"] = "style",
    list_heldout_failures: bool = True,
) -> ParseReport:
    """Parse every case and measure it overall, per split and per tag, with the failures."""
    rows: list[tuple[Case, Comparison, QueryGraph | None, str | None]] = []
    for case in cases:
        got, error = None, None
        try:
            got = parser.parse(case.query)
        except Exception as err:  # a parser that raises has parsed nothing; the benchmark goes on
            error = f"{type(err).__name__}: {err}" if not isinstance(err, ValueError) else str(err)
        rows.append((case, compare(case.expected, got), got, error))
    by_split: dict[str, list[tuple[Comparison, str | None]]] = defaultdict(list)
    by_tag: dict[str, dict[str, list[tuple[Comparison, str | None]]]] = defaultdict(lambda: defaultdict(list))
    for case, comparison, _, error in rows:
        by_split[case.split].append((comparison, error))
        for tag in case.tags:
            by_tag["all"][tag].append((comparison, error))
            by_tag[case.split][tag].append((comparison, error))
    order = list(CONSTRUCTIONS) if tag_kind == "construction" else sorted(by_tag["all"])
    failures, withheld = [], 0
    for case, comparison, got, error in rows:
        if comparison.exact:
            continue
        if case.split == "heldout" and not list_heldout_failures:
            withheld += 1
            continue
        failures.append(
            Failure(
                case.query,
                case.split,
                _dsl_line(case.expected),
                _dsl_line(got) if got is not None else None,
                error,
                case.id if isinstance(case, RealCase) else None,
            )
        )
    return ParseReport(
        benchmark=benchmark,
        parser=parser_name,
        split=split,
        tag_kind=tag_kind,
        overall=Summary.of([(c, e) for _, c, _, e in rows]),
        splits={s: Summary.of(by_split[s]) for s in SPLITS if by_split[s]},
        tags={s: {t: Summary.of(by_tag[s][t]) for t in order if by_tag[s][t]} for s in ("all", *SPLITS) if s in by_tag},
        failures=failures,
        withheld_failures=withheld,
    )


def print_report(report: ParseReport, failures: bool = False) -> None:
    """The report as tables on stdout."""
    real = report.tag_kind == "construction"
    print(
        f"parse benchmark {report.benchmark} ({report.split}), parser {report.parser}: {report.overall.queries} queries"
    )
    header = f"{'slice':<10}{'queries':>8}{'exact':>8}{'target':>8}{'node F1':>9}{'edge F1':>9}"
    print(header + (f"{'attr F1':>9}{'view':>8}" if real else "") + f"{'errors':>8}")
    for name, s in [("all", report.overall), *report.splits.items()]:
        line = f"{name:<10}{s.queries:>8}{s.exact:>8.1%}{s.target:>8.1%}{s.nodes.f1:>9.3f}{s.edges.f1:>9.3f}"
        if real:
            view = f"{s.viewpoint:>8.1%}" if s.viewpoint is not None else f"{'-':>8}"
            line += f"{s.attributes.f1:>9.3f}{view}"
        print(line + f"{s.errors:>8}")
    print("edge fields: " + ", ".join(f"{k} {v:.1%}" for k, v in report.overall.edge_fields.items()))
    if not real:
        styles = report.tags["all"].items()
        print("exact by style: " + ", ".join(f"{k} {v.exact:.0%} ({v.queries})" for k, v in styles))
    else:
        slices = [s for s in report.tags if s != "all"]
        print("\nby construction: queries, exact, target, edge F1 per split")
        print(f"{'construction':<22}" + "".join(f"{s:>27}" for s in slices))
        for tag in report.tags["all"]:
            cells = []
            for s in slices:
                v = report.tags[s].get(tag)
                cells.append(f"{v.queries:>6}{v.exact:>7.1%}{v.target:>7.1%}{v.edges.f1:>7.3f}" if v else f"{'-':>27}")
            print(f"{tag:<22}" + "".join(cells))
    if failures:
        for f in report.failures:
            print(f"\n[{f.split}{' ' + f.id if f.id else ''}] {f.query}\n  expected: {f.expected}")
            print(f"  got:      {f.got or 'error: ' + (f.error or '')}")
        if report.withheld_failures:
            print(f"\n{report.withheld_failures} held-out failures not listed (the held-out split is not read)")


# ----------------------------------------------------------------------------- command line
def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--benchmark",
        dest="parse_benchmark",
        default="bundled",
        choices=("bundled", "real"),
        help="bundled: the written queries of parse_benchmark_v1 (default); real: Nr3D/ScanRefer sentences",
    )
    parser.add_argument("--parser", default="offline", choices=PARSERS.names(), help="query parser (default: offline)")
    parser.add_argument("--split", default="all", choices=("all", *SPLITS), help="benchmark slice (default: all)")
    parser.add_argument(
        "--file", nargs="+", default=None, help="benchmark JSONL file(s) in the --benchmark format (default: packaged)"
    )
    parser.add_argument("--limit", type=int, default=None, help="only the first N cases of the slice")
    parser.add_argument(
        "--failures", action="store_true", help="list the queries that do not parse exactly (real: dev only)"
    )
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args: argparse.Namespace) -> int:
    real = args.parse_benchmark == "real"
    cases: list[Case]
    if real:
        cases = list(load_real_benchmark(args.file))
        name = "real_v1" if args.file is None else "+".join(Path(p).stem for p in args.file)
    else:
        cases = [c for p in args.file or [None] for c in load_benchmark(p)]
        name = BENCHMARK.stem if args.file is None else "+".join(Path(p).stem for p in args.file)
    if args.split != "all":
        cases = [c for c in cases if c.split == args.split]
    if args.limit is not None:
        if args.limit < 1:
            raise ValueError(f"--limit must be >= 1, got {args.limit}")
        cases = cases[: args.limit]
    report = evaluate(
        create_parser(args.parser),
        cases,
        benchmark=name,
        parser_name=args.parser,
        split=args.split,
        tag_kind="construction" if real else "style",
        list_heldout_failures=not real,
    )
    if args.json:
        print(json.dumps(report.to_json(), indent=2))
    else:
        print_report(report, failures=args.failures)
    return 0
