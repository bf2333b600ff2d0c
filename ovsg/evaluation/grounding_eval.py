"""The loop shared by the referring-expression benchmarks: parse, ground, compare with the answer.

Items are grouped by scene so that each ScanNet scan is loaded and encoded once; the
prediction sees only the scene and the utterance text.
"""

from __future__ import annotations

import argparse
import logging
import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ovsg.encoders.encoder_set import EncoderSet
from ovsg.grounding.config import GroundingConfig, add_spatial_scorer_argument
from ovsg.grounding.engine import Grounder
from ovsg.query.graph import QueryGraph
from ovsg.scenes.scannet import ScanNetScenes

log = logging.getLogger(__name__)

METHODS = ("likelihood", "jaccard", "simpson", "semantic", "gnn")


def add_common_arguments(parser: argparse.ArgumentParser, default_frame: str) -> None:
    """Options every referring-expression benchmark takes."""
    parser.add_argument("--scenes", default=None, help="data root with scannet/objects.jsonl.gz (or the file itself)")
    parser.add_argument("--method", default="likelihood", choices=METHODS)
    parser.add_argument("--parser", default="offline", help="query parser (offline, llm)")
    add_spatial_scorer_argument(parser)
    parser.add_argument("--frame", default=default_frame, choices=("world", "anchor"), help="frame of left/right/front")
    parser.add_argument("--limit", type=int, default=None, help="evaluate only the first N utterances")
    parser.add_argument("--json", action="store_true")


def parser_graph_builder(name: str) -> GraphBuilder:
    """Parse each utterance with the named parser, consulting the scene's vocabulary."""
    from ovsg.parsing.base import create_parser
    from ovsg.parsing.vocabulary import SceneVocabulary

    parser = create_parser(name)
    vocabularies: dict[str, SceneVocabulary] = {}

    def build(item: GroundingItem, graph: Any) -> QueryGraph:
        if graph.name not in vocabularies:
            vocabularies[graph.name] = SceneVocabulary.from_graph(graph)
        return parser.parse(item.utterance, vocabularies[graph.name])

    return build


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


#: Builds the query graph of an item (a parser, or an analysis-only oracle); raises ValueError when it cannot.
GraphBuilder = Callable[[GroundingItem, Any], QueryGraph]


def evaluate(
    items: Sequence[GroundingItem],
    build_graph: GraphBuilder,
    data_root: str | Path | None,
    config: GroundingConfig,
    show_progress_bar: bool | None = None,
) -> dict[str, Any]:
    """Top-1 accuracy (percent) overall and per tag value, with parse failures counted as misses."""
    if not items:
        raise ValueError("no utterances to evaluate")
    from tqdm import tqdm

    scans = ScanNetScenes(data_root)
    encoders = EncoderSet.from_config()
    by_scene: dict[str, list[GroundingItem]] = defaultdict(list)
    for item in items:
        by_scene[item.scene_id].append(item)
    missing = sorted(s for s in by_scene if s not in set(scans.scene_ids()))
    if missing:
        raise ValueError(f"{len(missing)} scene(s) of the utterances are not in {scans.objects_file}: {missing[:5]}")

    hits: dict[str, dict[str, list[int]]] = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    correct = failures = 0
    start = time.perf_counter()
    bar = tqdm(total=len(items), unit="utt", disable=show_progress_bar is False, mininterval=1.0)
    for scene_id, scene_items in by_scene.items():
        graph = scans.load(scene_id).build(encoders)
        grounder = Grounder(graph, config)
        for item in scene_items:
            try:
                query = build_graph(item, graph)
                ok = grounder.ground(query, top_k=1)[0].node.id == item.target_id
            except ValueError as err:
                failures += 1
                log.debug("%s %r: %s", scene_id, item.utterance, err)
                ok = False
            correct += ok
            for tag, value in item.tags.items():
                hits[tag][value][0] += ok
                hits[tag][value][1] += 1
            bar.update()
    bar.close()
    return {
        "accuracy": round(100.0 * correct / len(items), 2),
        "n": len(items),
        "failed_to_parse": failures,
        "breakdown": {
            tag: {v: {"accuracy": round(100.0 * h / n, 2), "n": n} for v, (h, n) in sorted(values.items())}
            for tag, values in hits.items()
        },
        "method": config.method,
        "seconds": round(time.perf_counter() - start, 1),
    }


def format_report(title: str, report: dict[str, Any]) -> str:
    """A readable table of ``evaluate``'s report."""
    lines = [f"{title}: accuracy {report['accuracy']:.2f}% of {report['n']} ({report['failed_to_parse']} not parsed)"]
    for tag, values in report["breakdown"].items():
        lines.append(f"  by {tag}:")
        lines += [f"    {v:<16}{r['accuracy']:>7.2f}%  (n={r['n']})" for v, r in values.items()]
    return "\n".join(lines)
