"""The paper's ScanNet protocol, emulated: multi-room buildings, agents, rule-decided queries.

``ovsg eval emulated`` generates the benchmark of ``ovsg.benchmarks.emulated`` (seeded),
grounds every query with each method and prints the paper's table: grounding success
(IoU_BB >= t) top-1 and top-3 at t = 0.15 / 0.25 / 0.5 / 0.75 and the mean IoU_BB, for
object-only and whole queries, the context-free "OVIR-3D (semantic)" baseline against
OVSG-J / -S / -L and every other registered graph scorer. ``table.md``, ``table.json``,
``table.png`` and ``queries.jsonl`` (every query with each method's top 3) go to ``--out``.

The query text goes through the parser (``--parser offline``, the default); ``--parser
oracle`` grounds the generated query graph instead, an analysis of grounding alone.
``--vocabulary-study`` grounds each query twice, in the standard wording and with object
synonyms and the SRP's held-out relation wording, and reports both and the change.
Buildings are independent: ``--workers N`` grounds them in N processes (each loads the
encoders once); the result does not depend on N.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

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
from ovsg.grounding.config import GroundingConfig, add_spatial_scorer_argument
from ovsg.query.dsl import format_dsl
from ovsg.query.graph import QueryGraph

log = logging.getLogger(__name__)

#: Table labels of the paper's methods; other registered scorers appear under their own name.
METHOD_LABELS = {
    "semantic": "OVIR-3D (semantic)",
    "jaccard": "OVSG-J",
    "simpson": "OVSG-S",
    "likelihood": "OVSG-L",
    "gnn": "OVSG-GNN (learned)",
}
PAPER_METHODS = ("semantic", "jaccard", "simpson", "likelihood")
#: The paper's ScanNet table: top-1 grounding success (IoU_BB >= 0.5), percent.
PAPER_TOP1_BB = {
    "object-only": {"semantic": 38.52, "jaccard": 15.29, "simpson": 40.99, "likelihood": 52.18},
    "whole": {"semantic": 38.56, "jaccard": 24.33, "simpson": 47.77, "likelihood": 58.85},
}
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
        "--methods", nargs="+", default=None, help="graph scorers (default: every registered one, the paper's first)"
    )
    parser.add_argument(
        "--parser",
        default="offline",
        help="query parser (offline, llm) or 'oracle': the generated graph (analysis only)",
    )
    add_spatial_scorer_argument(parser)
    parser.add_argument("--frame", default="world", choices=("world", "anchor"), help="frame of left/right/front")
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
    )
    settings = Settings(
        methods=tuple(resolve_methods(args.methods)),
        parser=args.parser,
        spatial_scorer=args.spatial_scorer,
        frame=args.frame,
        variants=VARIANTS if args.vocabulary_study else ("standard",),
        verbose=bool(getattr(args, "verbose", False)),
    )
    if args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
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


def method_label(name: str) -> str:
    return METHOD_LABELS.get(name, name)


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
    variants: tuple[str, ...] = ("standard",)
    verbose: bool = False


class _Worker:
    """Encoders, parser and spatial scorer of one process, loaded once."""

    def __init__(self, settings: Settings) -> None:
        from ovsg.encoders.encoder_set import EncoderSet
        from ovsg.spatial.scorer import SPATIAL_SCORERS

        if not settings.verbose:  # a warning per unread word or unmatched name would drown the table
            for name in ("ovsg.parsing", "ovsg.encoders", "ovsg.grounding", "ovsg.query"):
                logging.getLogger(name).setLevel(logging.ERROR)
        self.settings = settings
        self.encoders = EncoderSet.from_config()
        _one_thread()
        self.spatial = SPATIAL_SCORERS.get(settings.spatial_scorer)()
        self.parser = None
        if settings.parser != "oracle":
            from ovsg.parsing.base import create_parser

            try:
                import ovsg.parsing.offline  # noqa: F401  (registers the offline parser)
            except ImportError:  # create_parser names the parsers there are
                pass

            self.parser = create_parser(settings.parser)

    def building(self, building: EmulatedBuilding, queries: Sequence[EmulatedQuery]) -> list[dict[str, Any]]:
        """Ground every query of one building with every method; one record per query and variant."""
        from ovsg.grounding.engine import Grounder
        from ovsg.parsing.vocabulary import SceneVocabulary

        s = self.settings
        graph = building.spec.build(self.encoders)
        vocabulary = SceneVocabulary.from_graph(graph)
        grounders = {
            m: Grounder(
                graph,
                GroundingConfig(method=m, spatial_scorer=s.spatial_scorer, frame=s.frame, top_k=max(TOP_K)),  # type: ignore[arg-type]
                spatial_scorer=self.spatial,
            )
            for m in s.methods
        }
        truth = {n.key: n for n in graph.nodes}
        records = []
        for q in queries:
            for variant in s.variants:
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
                target = truth[q.target]
                record["methods"] = {}
                for m, grounder in grounders.items():
                    entry: dict[str, Any] = {"top": [], "iou_bb": []}
                    if query is not None:
                        try:
                            results = grounder.ground(query, top_k=max(TOP_K))
                        except ValueError as err:
                            entry["error"] = str(err)
                        else:
                            o = outcome(
                                q.kind,
                                [r.node.box for r in results],
                                target.box,
                                [r.node.points for r in results],
                                target.points,
                            )
                            entry = {"top": [r.node.key for r in results], "iou_bb": [round(v, 4) for v in o.iou_bb]}
                            if o.iou_3d is not None:
                                entry["iou_3d"] = [round(v, 4) for v in o.iou_3d]
                    else:
                        entry["error"] = "not parsed"
                    record["methods"][m] = entry
                records.append(record)
        return records


_WORKER: _Worker | None = None


def _one_thread() -> None:
    """One torch thread per process: N workers use N cores, and a query's few words encode faster
    single-threaded (on a loaded 2-core machine, 2 threads took 0.6 s per string against 27 ms)."""
    try:
        import torch
    except ImportError:
        return
    torch.set_num_threads(1)


def _init_worker(settings: Settings) -> None:
    global _WORKER
    _WORKER = _Worker(settings)


def _run_building(task: tuple[EmulatedBuilding, list[EmulatedQuery]]) -> list[dict[str, Any]]:
    assert _WORKER is not None, "worker not initialised"
    return _WORKER.building(*task)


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
    if workers == 1:
        worker = _Worker(settings)
        for task in tasks:
            records += worker.building(*task)
            bar.update()
    else:
        with ProcessPoolExecutor(max_workers=workers, initializer=_init_worker, initargs=(settings,)) as pool:
            for part in pool.map(_run_building, tasks):  # in building order, whatever finishes first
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


def summarize_records(records: Sequence[dict[str, Any]], settings: Settings) -> dict[str, Any]:
    """The report: per variant, per method and query kind, the metrics of ``ovsg.benchmarks.metrics``."""
    variants: dict[str, Any] = {}
    for variant in settings.variants:
        rows = [r for r in records if r["variant"] == variant]
        queries = {}
        for kind in QUERY_KINDS:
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
            methods[m] = {"label": method_label(m), **{k: summary.get(k) for k in QUERY_KINDS}}
        variants[variant] = {"queries": queries, "methods": methods}
    return {
        "benchmark": "emulated",
        "parser": "oracle (analysis only)" if settings.parser == "oracle" else settings.parser,
        "spatial_scorer": settings.spatial_scorer,
        "frame": settings.frame,
        "thresholds": list(THRESHOLDS),
        "top_k": list(TOP_K),
        "variants": variants,
        "paper_top1_bb": PAPER_TOP1_BB,
    }


def graph_signature(graph: QueryGraph) -> tuple[Any, ...]:
    """What a query graph says, up to wording: names (singular, lower case), types, relation meanings.

    Spatial phrases are compared by the base relations they assert (``base_relations_of``), so
    "to the left of" and "left of" agree; names up to number (``concept``: "kitchen cabinets"
    and "kitchen cabinet" agree).
    """
    from ovsg.spatial.keywords import base_relations_of

    def name(node: Any) -> tuple[str, str]:
        return (concept(node.name), node.type)

    edges = []
    for e in graph.edges:
        meaning: tuple[str, ...] = (e.phrase.lower(),)
        if e.type == "spatial":
            try:
                meaning = base_relations_of(e.phrase)
            except ValueError:
                pass
        edges.append((name(e.subject), e.type, meaning, tuple(name(n) for n in e.objects)))
    return (name(graph.target), tuple(sorted(edges)))


# ----------------------------------------------------------------------------- output
def _cell(value: float | None, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def format_markdown(report: dict[str, Any]) -> str:
    """The paper's table (per variant) with the paper's figures in the caption."""
    m = report["manifest"]
    lines = [
        "# Emulated ScanNet protocol: grounding success (IoU_BB)",
        "",
        f"`{report.get('command', 'ovsg eval emulated')}`: {m['buildings']} buildings of "
        f"{m['config']['rooms_per_building']} ScanNet {m['config']['split']} scans ({m['scans']} distinct scans, "
        f"{m['objects']} objects, {m['agents']} agents, "
        f"{m['abstract_relations']} abstract relations), seed {m['seed']}; parser {report['parser']}, spatial scorer "
        f"{report['spatial_scorer']}, {report['frame']} frame; generator {m['generator']} v{m['version']}.",
        "",
    ]
    for variant, body in report["variants"].items():
        title = "Standard wording" if variant == "standard" else "Vocabulary study (object synonyms, held-out wording)"
        lines += [f"## {title}", "", *_variant_table(report, body), ""]
        q = body["queries"]
        lines.append(
            "Queries: "
            + "; ".join(
                f"{kind} {q[kind]['n']} ({_cell(q[kind]['unique_pct'])}% uniquely identified by the rules, "
                f"parse agrees with the generated graph {_cell(q[kind]['parse_agrees_pct'])}%, "
                f"{q[kind]['not_parsed']} not parsed)"
                for kind in QUERY_KINDS
            )
            + "."
        )
        lines.append("")
    if "study" in report["variants"]:
        lines += ["## Change with the vocabulary study (top-1 success @0.5, points)", "", *_delta_table(report), ""]
    paper = PAPER_TOP1_BB
    lines += [
        "Top-k @t: share of queries (%) with one of the k best predictions at IoU_BB >= t; mIoU: mean top-1 "
        "IoU_BB; failed: queries a method could not answer (counted as misses). Paper (Chang et al. 2023, ScanNet, "
        "top-1 success @0.5): object-only "
        + " / ".join(f"{method_label(k)} {v:.2f}" for k, v in paper["object-only"].items())
        + "; whole "
        + " / ".join(f"{method_label(k)} {v:.2f}" for k, v in paper["whole"].items())
        + ". IoU_3D: ScanNet ground truth here has no point sets, so it is not reported.",
        "",
        f"Time: {report['seconds']['total']:.0f} s ({report['seconds']['generate']:.0f} s generating), "
        f"{report['workers']} worker(s).",
    ]
    return "\n".join(lines)


def _variant_table(report: dict[str, Any], body: dict[str, Any]) -> list[str]:
    """One table per query kind: rows methods, columns top-k success at each threshold, mIoU, failed."""
    ks, ts = report["top_k"], report["thresholds"]
    lines: list[str] = []
    for kind in QUERY_KINDS:
        n = body["queries"][kind]["n"]
        head = [f"{kind} (n={n})"] + [f"top-{k} @{t:g}" for k in ks for t in ts] + ["mIoU", "failed"]
        lines += ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
        for row in body["methods"].values():
            s = row.get(kind)
            if s is None:
                cells = ["–"] * (len(ks) * len(ts) + 2)
            else:
                cells = [_cell(s["bb"]["success"][f"top-{k}"][f"{t:g}"]) for k in ks for t in ts]
                cells += [_cell(s["bb"]["mean_iou"], 3), str(s["failed"])]
            lines.append("| " + " | ".join([row["label"], *cells]) + " |")
        lines.append("")
    return lines[:-1]


def _top1_at_half(summary: dict[str, Any] | None) -> float | None:
    return None if summary is None else summary["bb"]["success"]["top-1"]["0.5"]


def _delta_table(report: dict[str, Any]) -> list[str]:
    std, study = report["variants"]["standard"]["methods"], report["variants"]["study"]["methods"]
    lines = ["| method | object-only standard | object-only study | change | whole standard | whole study | change |"]
    lines.append("|---|---:|---:|---:|---:|---:|---:|")
    for m, row in std.items():
        cells = [row["label"]]
        for kind in QUERY_KINDS:
            a, b = _top1_at_half(row.get(kind)), _top1_at_half(study[m].get(kind))
            cells += [_cell(a), _cell(b), _cell(None if a is None or b is None else b - a)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def plot(report: dict[str, Any], path: Path, variant: str | None = None) -> bool:
    """Bar chart of success rates (rows top-1/top-3, columns query kinds); False when matplotlib is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log.warning("matplotlib is not installed (it comes with the [train] extra): no %s", path.name)
        return False
    variant = variant or list(report["variants"])[-1]
    methods = report["variants"][variant]["methods"]
    ks, ts = report["top_k"], report["thresholds"]
    fig, axes = plt.subplots(len(ks), len(QUERY_KINDS), figsize=(11, 3.6 * len(ks)), sharey=True, squeeze=False)
    width = 0.8 / max(1, len(methods))
    colours = plt.get_cmap("tab10")
    x = np.arange(len(ts))
    for row, k in enumerate(ks):
        for col, kind in enumerate(QUERY_KINDS):
            ax = axes[row][col]
            for i, (m, entry) in enumerate(methods.items()):
                s = entry.get(kind)
                values = [s["bb"]["success"][f"top-{k}"][f"{t:g}"] if s else 0.0 for t in ts]
                pos = x - 0.4 + width * (i + 0.5)
                ax.bar(pos, values, width, label=entry["label"], color=colours(i))
                paper = PAPER_TOP1_BB[kind].get(m)
                if k == 1 and paper is not None and 0.5 in ts:
                    j = ts.index(0.5)
                    ax.plot(pos[j], paper, marker="*", color="black", markersize=9, zorder=3)
            ax.set_xticks(x, [f"IoU ≥ {t:g}" for t in ts])
            ax.set_title(f"{kind}, top-{k}")
            ax.set_ylim(0, 100)
            ax.grid(axis="y", alpha=0.3)
            if col == 0:
                ax.set_ylabel("grounding success (%)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], marker="*", color="black", linestyle="none", markersize=9))
    labels.append("paper, top-1 @0.5")
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), frameon=False)
    name = "standard wording" if variant == "standard" else "vocabulary study"
    fig.suptitle(
        f"Emulated ScanNet protocol ({name}; parser {report['parser']}, spatial scorer {report['spatial_scorer']})"
    )
    fig.tight_layout(rect=(0, 0.06, 1, 0.97))
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


def write_outputs(report: dict[str, Any], records: Sequence[dict[str, Any]], out: Path) -> None:
    """``table.md``, ``table.json``, ``table.png`` and ``queries.jsonl`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.md").write_text(format_markdown(report) + "\n", encoding="utf-8")
    (out / "table.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    with (out / "queries.jsonl").open("w", encoding="utf-8") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")
    plot(report, out / "table.png")
