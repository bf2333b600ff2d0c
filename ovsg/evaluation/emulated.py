"""The paper's ScanNet protocol, emulated: multi-room buildings, agents, rule-decided queries.

``ovsg eval emulated`` generates the benchmark of ``ovsg.benchmarks.emulated`` (seeded),
grounds every query with each method and prints the paper's table: grounding success
(IoU_BB >= t) top-1 and top-3 at t = 0.15 / 0.25 / 0.5 / 0.75 and the mean IoU_BB, per query
kind (the paper's object-only and whole, and the added chain, negation and size; ``--kinds``
picks some), with top-1 @0.5 of every method on every kind first; the context-free "OVIR-3D (semantic)" baseline against
OVSG-J / -S / -L and every other registered graph scorer. ``table.md``, ``table.json``,
``table.png`` and ``queries.jsonl`` (every query with each method's top 3) go to ``--out``.

The query text goes through the parser (``--parser offline``, the default); ``--parser
oracle`` grounds the generated query graph instead, an analysis of grounding alone.
``--vocabulary-study`` grounds each query twice, in the standard wording and with object
synonyms and the SRP's held-out relation wording, and reports both and the change. Each
query's match table is built once and scored by every method. Buildings are independent:
``--workers N`` grounds them in N processes (each loads the encoders once) and gives the
numbers of one (``ovsg.evaluation.shards``: every building starts from the same encoder caches).
The tables and files are written by ``ovsg.evaluation.emulated_output``.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ovsg.benchmarks.emulated import (
    QUERY_KINDS,
    EmulatedBuilding,
    EmulatedConfig,
    EmulatedQuery,
    concept,
    generate,
    manifest,
)
from ovsg.benchmarks.metrics import THRESHOLDS, TOP_K, QueryOutcome, failed, outcome, summarize
from ovsg.evaluation.emulated_output import PAPER_METHODS, PAPER_TOP1_BB, format_markdown, method_label, write_outputs
from ovsg.evaluation.shards import EncoderCheckpoint, check_workers, map_shards, one_thread
from ovsg.grounding.config import GroundingConfig, add_ablate_argument, add_spatial_scorer_argument
from ovsg.parsing import PARSERS
from ovsg.query.dsl import format_dsl
from ovsg.query.graph import QueryGraph
from ovsg.spatial.frames import FRAMES

if TYPE_CHECKING:
    from ovsg.graph.scene_graph import Node
    from ovsg.grounding.engine import Grounder
    from ovsg.parsing.vocabulary import SceneVocabulary
    from ovsg.scorers import MatchTable

log = logging.getLogger(__name__)

DEFAULT_OUT = Path("results") / "emulated"
VARIANTS = ("standard", "study")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    defaults = EmulatedConfig()
    parser.add_argument(
        "--scenes", default=None, help="data root with scannet/ (default: $OVSG_DATA_ROOT or ../shared/data)"
    )
    parser.add_argument("--split", default=defaults.split, choices=("val", "train"), help="ScanNet split of the scans")
    parser.add_argument("--buildings", type=int, default=defaults.buildings, help="number of buildings")
    parser.add_argument("--rooms", type=int, default=defaults.rooms_per_building, help="scans per building")
    parser.add_argument("--agents", type=int, default=defaults.agents_per_building, help="agents per building")
    parser.add_argument(
        "--queries",
        type=int,
        default=defaults.queries_per_building,
        help="targets per building (one query of each kind)",
    )
    parser.add_argument("--seed", type=int, default=defaults.seed)
    parser.add_argument(
        "--kinds",
        nargs="+",
        default=list(defaults.kinds),
        choices=QUERY_KINDS,
        help="query kinds to generate and ground (default: all; a kind left out leaves the others unchanged)",
    )
    parser.add_argument(
        "--methods", nargs="+", default=None, help="graph scorers (default: every registered one, the paper's first)"
    )
    parser.add_argument(
        "--parser",
        default="offline",
        choices=[*PARSERS.names(), "oracle"],
        help="query parser, or 'oracle': the generated graph (analysis only)",
    )
    add_spatial_scorer_argument(parser)
    add_ablate_argument(parser)
    parser.add_argument("--frame", default="world", choices=FRAMES, help="frame of left/right/front")
    parser.add_argument(
        "--vocabulary-study",
        action="store_true",
        help="also ground each query with object synonyms and held-out relation wording, and compare",
    )
    parser.add_argument(
        "--out", default=None, help=f"output folder (default: {DEFAULT_OUT}, or {DEFAULT_OUT}/vocabulary_study)"
    )
    parser.add_argument(
        "--workers", type=int, default=1, help="processes grounding buildings in parallel (each loads encoders, ~8 s)"
    )
    parser.add_argument("--json", action="store_true", help="print table.json instead of the markdown table")


def run(args: argparse.Namespace) -> int:
    config = EmulatedConfig(
        seed=args.seed,
        split=args.split,
        buildings=args.buildings,
        rooms_per_building=args.rooms,
        agents_per_building=args.agents,
        queries_per_building=args.queries,
        kinds=tuple(args.kinds),
    )
    settings = Settings(
        methods=tuple(resolve_methods(args.methods)),
        parser=args.parser,
        spatial_scorer=args.spatial_scorer,
        frame=args.frame,
        ablate=tuple(args.ablate),
        variants=VARIANTS if args.vocabulary_study else ("standard",),
        verbose=bool(getattr(args, "verbose", False)),
    )
    check_workers(args.workers)
    report, records = evaluate(config, settings, args.scenes, workers=args.workers)
    out = Path(args.out) if args.out else DEFAULT_OUT / ("vocabulary_study" if args.vocabulary_study else "")
    report["command"] = command_line(args)
    write_outputs(report, records, out)
    print(json.dumps(report, indent=2) if args.json else format_markdown(report))
    return 0


def resolve_methods(names: Sequence[str] | None) -> list[str]:
    """The scorers to compare: the paper's four first, then any other registered one (or ``names``)."""
    from ovsg.registry import normalise_name
    from ovsg.scorers import SCORERS

    if names:
        for name in names:
            SCORERS.get(name)  # raises with the valid choices
        return [normalise_name(n) for n in names]
    return [m for m in PAPER_METHODS if m in SCORERS] + [m for m in SCORERS.names() if m not in PAPER_METHODS]


def command_line(args: argparse.Namespace) -> str:
    """The ``ovsg eval emulated`` command that reproduces this run."""
    parts = ["ovsg eval emulated"]
    defaults = EmulatedConfig()
    for flag, value, default in (
        ("--split", args.split, defaults.split),
        ("--buildings", args.buildings, defaults.buildings),
        ("--rooms", args.rooms, defaults.rooms_per_building),
        ("--agents", args.agents, defaults.agents_per_building),
        ("--queries", args.queries, defaults.queries_per_building),
        ("--seed", args.seed, defaults.seed),
        ("--parser", args.parser, "offline"),
        ("--spatial-scorer", args.spatial_scorer, GroundingConfig().spatial_scorer),
        ("--frame", args.frame, "world"),
    ):
        if value != default:
            parts.append(f"{flag} {value}")
    for part in sorted(set(args.ablate)):
        parts.append(f"--ablate {part}")
    if tuple(args.kinds) != defaults.kinds:
        parts.append("--kinds " + " ".join(args.kinds))
    if args.methods:
        parts.append("--methods " + " ".join(args.methods))
    if args.vocabulary_study:
        parts.append("--vocabulary-study")
    return " ".join(parts)


# ----------------------------------------------------------------------------- evaluation
@dataclass(frozen=True)
class Settings:
    """How queries are read and grounded (not what is generated: that is ``EmulatedConfig``)."""

    methods: tuple[str, ...]
    parser: str = "offline"
    spatial_scorer: str = GroundingConfig().spatial_scorer
    frame: str = "world"
    #: Parts of the engine switched off (``GroundingConfig.ablate``).
    ablate: tuple[str, ...] = ()
    variants: tuple[str, ...] = ("standard",)
    verbose: bool = False


class _Worker:
    """Encoders, parser and spatial scorer of one process, loaded once; called on one building at a time."""

    def __init__(self, settings: Settings) -> None:
        from ovsg.encoders.encoder_set import EncoderSet
        from ovsg.spatial.scorer import SPATIAL_SCORERS

        if not settings.verbose:  # a warning per unread word or unmatched name would drown the table
            for name in ("ovsg.parsing", "ovsg.encoders", "ovsg.grounding", "ovsg.query"):
                logging.getLogger(name).setLevel(logging.ERROR)
        self.settings = settings
        self.encoders = EncoderSet.from_config()
        one_thread()
        self.spatial = SPATIAL_SCORERS.get(settings.spatial_scorer).create()
        self.parser = None
        if settings.parser != "oracle":
            from ovsg.parsing.base import create_parser

            try:
                import ovsg.parsing.offline  # noqa: F401  (registers the offline parser)
            except ImportError:  # create_parser names the parsers there are
                pass

            self.parser = create_parser(settings.parser)
        self.start = EncoderCheckpoint(self.encoders, clear=True)

    def __call__(self, task: tuple[EmulatedBuilding, Sequence[EmulatedQuery]]) -> list[dict[str, Any]]:
        """Ground every query of one building with every method; one record per query and variant."""
        from ovsg.grounding.engine import Grounder
        from ovsg.parsing.vocabulary import SceneVocabulary

        building, queries = task
        self.start.restore()  # every building from the same caches, whichever process grounds it
        s = self.settings
        graph = building.spec.build(self.encoders)
        vocabulary = SceneVocabulary.from_graph(graph)
        grounders = {
            m: Grounder(
                graph,
                GroundingConfig(
                    method=m, spatial_scorer=s.spatial_scorer, frame=s.frame, top_k=max(TOP_K), ablate=s.ablate
                ),
                spatial_scorer=self.spatial,
            )
            for m in s.methods
        }
        truth = {n.key: n for n in graph.nodes}
        return [
            self._record(q, variant, vocabulary, grounders, truth[q.target]) for q in queries for variant in s.variants
        ]

    def _record(
        self,
        q: EmulatedQuery,
        variant: str,
        vocabulary: SceneVocabulary,
        grounders: dict[str, Grounder],
        target: Node,
    ) -> dict[str, Any]:
        """One query in one wording: what the parser made of it and each method's answers."""
        text, gold = (q.study_text, q.study_graph) if variant == "study" else (q.text, q.graph)
        record: dict[str, Any] = {
            "building": q.building,
            "index": q.index,
            "kind": q.kind,
            "variant": variant,
            "target": q.target,
            "label": q.label,
            "unique": q.unique,
            "text": text,
            "graph": format_dsl(gold),
        }
        query: QueryGraph | None = gold
        if self.parser is not None:
            try:
                query = self.parser.parse(text, vocabulary)
            except ValueError as err:
                query, record["parse_error"] = None, str(err)
        record["parsed"] = format_dsl(query) if query is not None else None
        record["agrees"] = query is not None and graph_signature(query) == graph_signature(gold)
        record["methods"] = answers(grounders, query, target, q.kind)
        return record


def answers(
    grounders: dict[str, Grounder], query: QueryGraph | None, target: Node, kind: str
) -> dict[str, dict[str, Any]]:
    """Every method's answer to one query: the match table is built once and scored by each method.

    The table does not depend on the method (only on the settings every grounder shares), so
    grounding with each method in turn would build the same table once per method.
    """
    if query is None:
        return {m: {"top": [], "iou_bb": [], "error": "not parsed"} for m in grounders}
    try:
        table = next(iter(grounders.values())).match_table(query)
    except ValueError as err:
        return {m: {"top": [], "iou_bb": [], "error": str(err)} for m in grounders}
    return {m: _answer(grounder, table, target, kind) for m, grounder in grounders.items()}


def _answer(grounder: Grounder, table: MatchTable, target: Node, kind: str) -> dict[str, Any]:
    """One method's top answers to a match table, with their IoU against the target."""
    try:
        nodes = ranked(grounder, table, max(TOP_K))
    except ValueError as err:
        return {"top": [], "iou_bb": [], "error": str(err)}
    o = outcome(kind, [n.box for n in nodes], target.box, [n.points for n in nodes], target.points)
    entry: dict[str, Any] = {"top": [n.key for n in nodes], "iou_bb": [round(v, 4) for v in o.iou_bb]}
    if o.iou_3d is not None:
        entry["iou_3d"] = [round(v, 4) for v in o.iou_3d]
    return entry


def ranked(grounder: Grounder, table: MatchTable, k: int) -> list[Node]:
    """The ``k`` best candidates of a match table in ``Grounder.ground``'s order (score, name match, index)."""
    _, order = grounder.rank(table)
    return [grounder.graph.nodes[table.candidates[i]] for i in order[:k]]


def evaluate(
    config: EmulatedConfig,
    settings: Settings,
    data_root: str | Path | None = None,
    workers: int = 1,
    show_progress_bar: bool | None = None,
) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Generate the benchmark, ground it, and summarise: (report, one record per query and variant)."""
    from tqdm import tqdm

    from ovsg.scenes.scannet import ScanNetScenes

    start = time.perf_counter()
    scans = ScanNetScenes(data_root)
    data = generate(config, np.random.default_rng(config.seed), scans)
    generated = time.perf_counter() - start
    tasks = [(b, qs) for b, qs in data if qs]
    bar = tqdm(total=len(tasks), unit="building", disable=show_progress_bar is False, mininterval=1.0)
    records: list[dict[str, Any]] = []
    for part in map_shards(partial(_Worker, settings), tasks, workers):  # in building order
        records += part
        bar.update()
    bar.close()
    report = summarize_records(records, settings)
    report["manifest"] = manifest(config, data)
    report["seconds"] = {"generate": round(generated, 1), "total": round(time.perf_counter() - start, 1)}
    report["workers"] = workers
    return report, records


def outcomes_of(records: Sequence[dict[str, Any]], method: str, variant: str) -> list[QueryOutcome]:
    """Metric outcomes of one method's answers to one variant's queries."""
    out = []
    for r in records:
        if r["variant"] != variant:
            continue
        entry = r["methods"][method]
        if "error" in entry:
            out.append(failed(r["kind"]))
        else:
            three_d = tuple(entry["iou_3d"]) if "iou_3d" in entry else None
            out.append(QueryOutcome(kind=r["kind"], iou_bb=tuple(entry["iou_bb"]), iou_3d=three_d))
    return out


def kinds_of(records: Sequence[dict[str, Any]]) -> list[str]:
    """The query kinds the records hold, in ``QUERY_KINDS`` order."""
    present = {r["kind"] for r in records}
    return [k for k in QUERY_KINDS if k in present]


def summarize_records(records: Sequence[dict[str, Any]], settings: Settings) -> dict[str, Any]:
    """The report: per variant, per method and query kind, the metrics of ``ovsg.benchmarks.metrics``."""
    variants: dict[str, Any] = {}
    for variant in settings.variants:
        rows = [r for r in records if r["variant"] == variant]
        queries = {}
        for kind in kinds_of(rows):
            of_kind = [r for r in rows if r["kind"] == kind]
            n = len(of_kind)
            queries[kind] = {
                "n": n,
                "unique_pct": round(100.0 * sum(r["unique"] for r in of_kind) / n, 1) if n else None,
                "not_parsed": sum(r["parsed"] is None for r in of_kind),
                "parse_agrees_pct": round(100.0 * sum(r["agrees"] for r in of_kind) / n, 1) if n else None,
            }
        methods = {}
        for m in settings.methods:
            summary = summarize(outcomes_of(rows, m, variant))
            methods[m] = {"label": method_label(m), **{k: summary.get(k) for k in queries}}
        variants[variant] = {"queries": queries, "methods": methods}
    return {
        "benchmark": "emulated",
        "parser": "oracle (analysis only)" if settings.parser == "oracle" else settings.parser,
        "spatial_scorer": settings.spatial_scorer,
        "frame": settings.frame,
        "ablate": list(settings.ablate),
        "thresholds": list(THRESHOLDS),
        "top_k": list(TOP_K),
        "variants": variants,
        "paper_top1_bb": PAPER_TOP1_BB,
    }


def graph_signature(graph: QueryGraph) -> tuple[Any, ...]:
    """What a query graph says, up to wording: names (singular, lower case), types, relation meanings.

    Spatial phrases are compared by the base relations they assert (``base_relations_of``), so
    "to the left of" and "left of" agree, superlatives by what they compare ("largest" and
    "biggest" agree); names up to number (``concept``: "kitchen cabinets" and "kitchen cabinet"
    agree) with their attributes; negation and rank count.
    """
    from ovsg.spatial.keywords import base_relations_of
    from ovsg.spatial.superlatives import read_superlative

    def name(node: Any) -> tuple[str, str, tuple[str, ...]]:
        return (concept(node.name), node.type, node.attributes)

    edges = []
    for e in graph.edges:
        meaning: tuple[Any, ...] = (e.phrase.lower(),)
        if e.type == "spatial":
            try:
                meaning = base_relations_of(e.phrase)
            except ValueError:
                pass
        elif e.type == "superlative":
            try:
                sup = read_superlative(e.phrase)
                meaning = (sup.measure, sup.maximise)
            except ValueError:
                pass
        edges.append((name(e.subject), e.type, meaning, e.negated, e.rank, tuple(name(n) for n in e.objects)))
    return (name(graph.target), tuple(sorted(edges)))
