"""The loop shared by the referring-expression benchmarks: parse, ground, compare with the answer.

Items are grouped by scene so that each ScanNet scan is loaded and encoded once; the
prediction sees only the scene and the utterance text. ``predict`` gives one ``Prediction``
per item (the query graph read, the object picked, what went wrong), ``summarize`` turns
them into the report, and ``format_report`` / ``write_predictions`` print and save them.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from collections import defaultdict
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any

from ovsg.encoders.encoder_set import EncoderSet
from ovsg.evaluation.shards import EncoderCheckpoint, check_workers, map_shards, one_thread
from ovsg.grounding.config import (
    GroundingConfig,
    add_ablate_argument,
    add_method_argument,
    add_spatial_scorer_argument,
)
from ovsg.grounding.engine import Grounder
from ovsg.parsing import PARSERS
from ovsg.parsing.base import ParsedQuery
from ovsg.query.dsl import format_dsl
from ovsg.query.graph import QueryGraph
from ovsg.scenes.scannet import ScanNetScenes
from ovsg.spatial.frames import FRAMES

log = logging.getLogger(__name__)


def add_common_arguments(parser: argparse.ArgumentParser, default_frame: str) -> None:
    """Options every referring-expression benchmark takes."""
    parser.add_argument("--scenes", default=None, help="data root with scannet/objects.jsonl.gz (or the file itself)")
    add_method_argument(parser)  # choices: the names in ovsg.scorers.SCORERS
    parser.add_argument("--parser", default="offline", choices=PARSERS.names(), help="query parser")
    add_spatial_scorer_argument(parser)
    parser.add_argument("--frame", default=default_frame, choices=FRAMES, help="frame of left/right/front")
    add_ablate_argument(parser)
    take = parser.add_mutually_exclusive_group()
    take.add_argument(
        "--limit", type=int, default=None, help="only the first N utterances in file order (not a sample: see --sample)"
    )
    take.add_argument(
        "--sample",
        type=int,
        default=None,
        metavar="N",
        help="a stratified random sample of N utterances (strata: the breakdown's tags, e.g. reference type)",
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of --sample")
    parser.add_argument(
        "--predictions",
        default=None,
        metavar="FILE.jsonl",
        help="write one JSON line per utterance: query graph, predicted and true id, parsed or not, what was unread",
    )
    parser.add_argument(
        "--workers", type=int, default=1, help="processes sharing the scenes (each loads the encoders); same numbers"
    )
    parser.add_argument("--json", action="store_true")


def parser_graph_builder(name: str) -> GraphBuilder:
    """Parse each utterance with the named parser, consulting the scene's vocabulary."""
    return ParserGraphBuilder(name)


class ParserGraphBuilder:
    """A ``GraphBuilder`` that parses with a named parser; a class so that worker processes can receive it."""

    def __init__(self, name: str) -> None:
        from ovsg.parsing.base import create_parser

        self.name = name
        self._parser: Any = create_parser(name)  # here, so that a parser that cannot load fails before the run
        self._vocabularies: dict[str, Any] = {}

    def __getstate__(self) -> dict[str, Any]:
        return {"name": self.name, "_parser": None, "_vocabularies": {}}  # each process loads its own parser

    def __call__(self, item: GroundingItem, graph: Any) -> ParsedQuery:
        from ovsg.parsing.base import create_parser
        from ovsg.parsing.vocabulary import SceneVocabulary

        if self._parser is None:
            self._parser = create_parser(self.name)
        if graph.name not in self._vocabularies:
            self._vocabularies[graph.name] = SceneVocabulary.from_graph(graph)
        return self._parser.parse_with_report(item.utterance, self._vocabularies[graph.name])


@dataclass(frozen=True)
class GroundingItem:
    """One referring expression with its answer and the tags it is broken down by.

    ``analysis`` keeps dataset columns that are never an input to a prediction (for
    analysis-only builders such as an oracle parse).
    """

    scene_id: str
    target_id: int
    utterance: str
    tags: dict[str, str] = field(default_factory=dict)
    analysis: dict[str, str] = field(default_factory=dict)


#: Builds the query graph of an item (a parser, or an analysis-only oracle) with what it could not read;
#: raises ValueError when it cannot build one.
GraphBuilder = Callable[[GroundingItem, Any], ParsedQuery]


@dataclass(frozen=True)
class Prediction:
    """What became of one item: the query graph read (None: not parsed), the object picked and why not."""

    item: GroundingItem
    graph: QueryGraph | None = None
    predicted: int | None = None
    #: Why there is no prediction (the parser's or the grounder's message).
    error: str | None = None
    #: What the parser could not read: its message when it read nothing, else what its ``ParsedQuery`` reports.
    unread: tuple[str, ...] = ()
    #: The warnings logged while this item was parsed and grounded (collected, not printed; ``-v`` prints them).
    warnings: tuple[str, ...] = ()

    @property
    def correct(self) -> bool:
        return self.predicted is not None and self.predicted == self.item.target_id

    def to_record(self) -> dict[str, Any]:
        """One line of ``--predictions``."""
        return {
            "scan_id": self.item.scene_id,
            "utterance": self.item.utterance,
            "graph": format_dsl(self.graph) if self.graph is not None else None,
            "parsed": self.graph is not None,
            "unread": list(self.unread),
            "predicted_id": self.predicted,
            "true_id": self.item.target_id,
            "correct": self.correct,
            "error": self.error,
            "warnings": list(self.warnings),
        }


def predict(
    items: Sequence[GroundingItem],
    build_graph: GraphBuilder,
    data_root: str | Path | None,
    config: GroundingConfig,
    show_progress_bar: bool | None = None,
    show_warnings: bool = False,
    workers: int = 1,
) -> list[Prediction]:
    """One prediction per item, scene by scene (each scan loaded and encoded once), in scene-group order.

    Warnings are collected into each prediction rather than printed into the progress bar;
    ``show_warnings`` also prints them, above the bar.
    """
    return predict_configs(items, build_graph, data_root, {"": config}, show_progress_bar, show_warnings, workers)[""]


def predict_configs(
    items: Sequence[GroundingItem],
    build_graph: GraphBuilder,
    data_root: str | Path | None,
    configs: dict[str, GroundingConfig],
    show_progress_bar: bool | None = None,
    show_warnings: bool = False,
    workers: int = 1,
) -> dict[str, list[Prediction]]:
    """Predictions of each named config for the same items: every scan is encoded and every item parsed once.

    Each prediction holds the warnings of its parse and of its own grounding. ``workers`` processes
    share the scenes (``ovsg.evaluation.shards``); the predictions, their order and their warnings
    are those of one process.
    """
    if not items:
        raise ValueError("no utterances to evaluate")
    from tqdm import tqdm

    scans = ScanNetScenes(data_root)
    by_scene: dict[str, list[GroundingItem]] = defaultdict(list)
    for item in items:
        by_scene[item.scene_id].append(item)
    missing = sorted(s for s in by_scene if s not in set(scans.scene_ids()))
    if missing:
        raise ValueError(f"{len(missing)} scene(s) of the utterances are not in {scans.objects_file}: {missing[:5]}")
    shards = list(by_scene.items())
    factory = partial(SceneWorker, build_graph, data_root, configs, show_warnings)
    predictions: dict[str, list[Prediction]] = {name: [] for name in configs}
    bar = tqdm(total=len(items), unit="utt", disable=show_progress_bar is False, mininterval=1.0)
    for (_, scene_items), part in zip(shards, map_shards(factory, shards, workers)):
        for name in configs:
            predictions[name] += part[name]
        bar.update(len(scene_items))
    bar.close()
    return predictions


class SceneWorker:
    """Grounds the items of one scene with every config; built once per process (``map_shards``)."""

    def __init__(
        self,
        build_graph: GraphBuilder,
        data_root: str | Path | None,
        configs: dict[str, GroundingConfig],
        show_warnings: bool,
    ) -> None:
        one_thread()
        self.build_graph = build_graph
        self.scans = ScanNetScenes(data_root)
        self.encoders = EncoderSet.from_config()
        self.configs = configs
        self.show_warnings = show_warnings
        self.start = EncoderCheckpoint(self.encoders, clear=True)

    def __call__(self, shard: tuple[str, list[GroundingItem]]) -> dict[str, list[Prediction]]:
        scene_id, scene_items = shard
        self.start.restore()  # every scene from the same caches, whichever process grounds it
        predictions: dict[str, list[Prediction]] = {name: [] for name in self.configs}
        with collected_warnings(self.show_warnings) as collector:
            graph = self.scans.load(scene_id).build(self.encoders)
            grounders = {name: Grounder(graph, config) for name, config in self.configs.items()}
            for item in scene_items:
                collector.messages.clear()
                parsed = parse_item(item, graph, self.build_graph)
                parse_warnings = list(collector.messages)
                for name, grounder in grounders.items():
                    collector.messages[:] = parse_warnings
                    prediction = ground_parsed(item, parsed, grounder)
                    predictions[name].append(replace(prediction, warnings=tuple(collector.messages)))
        return predictions


class _WarningCollector(logging.Handler):
    """Keeps the messages of the warnings logged while it is attached."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.append(record.getMessage())


@contextmanager
def collected_warnings(show: bool) -> Iterator[_WarningCollector]:
    """Collect the ``ovsg`` loggers' warnings while the block runs; printed too (through tqdm) when ``show``."""
    from tqdm.contrib.logging import logging_redirect_tqdm

    logger = logging.getLogger("ovsg")
    collector, propagate = _WarningCollector(), logger.propagate
    logger.addHandler(collector)
    logger.propagate = show
    try:
        with logging_redirect_tqdm():
            yield collector
    finally:
        logger.removeHandler(collector)
        logger.propagate = propagate


def predict_item(item: GroundingItem, graph: Any, grounder: Grounder, build_graph: GraphBuilder) -> Prediction:
    """Parse and ground one item; a parse or grounding failure is a prediction with its message."""
    return ground_parsed(item, parse_item(item, graph, build_graph), grounder)


def parse_item(item: GroundingItem, graph: Any, build_graph: GraphBuilder) -> ParsedQuery | Prediction:
    """The item's query graph, or the failed prediction that says why there is none."""
    try:
        return build_graph(item, graph)
    except ValueError as err:
        log.debug("%s %r: %s", item.scene_id, item.utterance, err)
        return Prediction(item, error=str(err), unread=(str(err),))


def ground_parsed(item: GroundingItem, parsed: ParsedQuery | Prediction, grounder: Grounder) -> Prediction:
    """Ground a parsed item (a failed parse stays the failed prediction it is)."""
    if isinstance(parsed, Prediction):
        return parsed
    try:
        best = grounder.ground(parsed.graph, top_k=1)[0]
    except ValueError as err:
        log.debug("%s %r: %s", item.scene_id, item.utterance, err)
        return Prediction(item, parsed.graph, error=str(err), unread=parsed.unread)
    return Prediction(item, parsed.graph, best.node.id, unread=parsed.unread)


def summarize(predictions: Sequence[Prediction], method: str, seconds: float) -> dict[str, Any]:
    """Top-1 accuracy (percent) overall and per tag value; items without a prediction count as misses."""
    hits: dict[str, dict[str, list[int]]] = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    for p in predictions:
        for tag, value in p.item.tags.items():
            hits[tag][value][0] += p.correct
            hits[tag][value][1] += 1
    return {
        "accuracy": round(100.0 * sum(p.correct for p in predictions) / len(predictions), 2),
        "n": len(predictions),
        "failed_to_parse": sum(p.error is not None for p in predictions),
        "warnings": sum(len(p.warnings) for p in predictions),
        "items_with_warnings": sum(bool(p.warnings) for p in predictions),
        "breakdown": {
            tag: {v: {"accuracy": round(100.0 * h / n, 2), "n": n} for v, (h, n) in sorted(values.items())}
            for tag, values in hits.items()
        },
        "method": method,
        "seconds": round(seconds, 1),
    }


def run_benchmark(
    title: str, items: Sequence[GroundingItem], build_graph: GraphBuilder, parser_label: str, args: argparse.Namespace
) -> int:
    """``ovsg eval <benchmark>``: predict, summarise, print the report and write ``--predictions``."""
    out = Path(args.predictions) if args.predictions else None
    if out is not None and not out.parent.is_dir():
        raise FileNotFoundError(f"--predictions: folder {str(out.parent)!r} does not exist")
    config = GroundingConfig(
        method=args.method, frame=args.frame, spatial_scorer=args.spatial_scorer, ablate=tuple(args.ablate)
    )
    check_workers(args.workers)
    items, selection = select_items(items, args)
    start = time.perf_counter()
    predictions = predict(items, build_graph, args.scenes, config, show_warnings=args.verbose, workers=args.workers)
    report = summarize(predictions, config.method, time.perf_counter() - start)
    report["parser"] = parser_label
    report["selection"] = selection
    report["workers"] = args.workers
    if out is not None:
        write_predictions(out, predictions)
    print(json.dumps(report, indent=2) if args.json else format_report(title, report))
    return 0


def select_items(items: Sequence[GroundingItem], args: argparse.Namespace) -> tuple[list[GroundingItem], str]:
    """The items ``--limit`` (already applied by the reader) or ``--sample``/``--seed`` leave, and what was taken."""
    for flag in ("limit", "sample"):
        value = getattr(args, flag, None)
        if value is not None and value < 1:
            raise ValueError(f"--{flag} must be >= 1, got {value}")
    if getattr(args, "sample", None) is not None:
        sample = stratified_sample(items, args.sample, args.seed)
        strata = ", ".join(sorted({t for item in items for t in item.tags})) or "none"
        return sample, f"stratified sample of {len(sample)} of {len(items)} (seed {args.seed}; strata: {strata})"
    if getattr(args, "limit", None) is not None:
        return list(items), f"the first {len(items)} in file order (--limit; not a sample)"
    return list(items), f"all {len(items)}"


def stratified_sample(items: Sequence[GroundingItem], n: int, seed: int) -> list[GroundingItem]:
    """``n`` items drawn without replacement, each stratum (the items' tag values) in proportion, in file order.

    Strata get ``n * share`` items rounded by largest remainder, so a breakdown keeps its mix
    (Sr3D's first rows are all one reference type).
    """
    import numpy as np

    if n >= len(items):
        return list(items)
    strata: dict[tuple[tuple[str, str], ...], list[int]] = defaultdict(list)
    for i, item in enumerate(items):
        strata[tuple(sorted(item.tags.items()))].append(i)
    keys = sorted(strata)
    quota = np.array([n * len(strata[k]) / len(items) for k in keys])
    take = np.floor(quota).astype(int)
    for j in np.argsort(-(quota - take), kind="stable")[: n - int(take.sum())]:
        take[j] += 1
    rng = np.random.default_rng(seed)
    chosen = [int(i) for k, t in zip(keys, take) for i in rng.choice(strata[k], size=t, replace=False)]
    return [items[i] for i in sorted(chosen)]


def write_predictions(path: Path, predictions: Sequence[Prediction]) -> None:
    """One JSON line per prediction (``Prediction.to_record``)."""
    with path.open("w", encoding="utf-8") as f:
        for p in predictions:
            f.write(json.dumps(p.to_record()) + "\n")


def format_report(title: str, report: dict[str, Any]) -> str:
    """A readable table of ``summarize``'s report."""
    lines = [f"{title}: accuracy {report['accuracy']:.2f}% of {report['n']} ({report['failed_to_parse']} not parsed)"]
    if "selection" in report:
        lines.append(f"  utterances: {report['selection']}")
    if report.get("warnings"):
        lines.append(
            f"  {report['warnings']} warnings on {report['items_with_warnings']} utterances "
            "(--predictions keeps them per utterance; -v prints them)"
        )
    for tag, values in report["breakdown"].items():
        lines.append(f"  by {tag}:")
        lines += [f"    {v:<16}{r['accuracy']:>7.2f}%  (n={r['n']})" for v, r in values.items()]
    return "\n".join(lines)
