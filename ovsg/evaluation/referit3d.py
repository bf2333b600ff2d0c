"""ReferIt3D (Sr3D / Nr3D) referring expressions on ScanNet ground-truth boxes.

Reads any ReferIt3D-format CSV (``scan_id``, ``target_id``, ``utterance``). The prediction
sees only the utterance and the scene; ``reference_type`` and ``stimulus_id`` are read
for the breakdown only (and by ``--oracle-parse``, an analysis of grounding alone).
"""

from __future__ import annotations

import argparse
import ast
import csv
import re
from pathlib import Path
from typing import Any

from ovsg.evaluation.grounding_eval import GroundingItem, add_common_arguments, parser_graph_builder, run_benchmark
from ovsg.parsing.base import ParsedQuery
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode

#: Words that make a ReferIt3D utterance view-dependent (the ReferIt3D paper's list).
VIEW_DEPENDENT_WORDS = {
    "facing",
    "looking",
    "front",
    "behind",
    "back",
    "right",
    "left",
    "leftmost",
    "rightmost",
    "across",
}
REQUIRED_COLUMNS = ("scan_id", "target_id", "utterance")
#: Columns kept for analysis only (``--oracle-parse``, ``--standard``), never shown to a parser.
ANALYSIS_COLUMNS = ("reference_type", "instance_type", "anchors_types", "mentions_target_class", "correct_guess")
#: Nr3D's standard evaluation keeps the utterances that name the target's class and that the
#: dataset's listener resolved correctly (ReferIt3D, Achlioptas et al. 2020).
STANDARD_COLUMNS = ("mentions_target_class", "correct_guess")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--utterances", nargs="+", required=True, metavar="CSV", help="ReferIt3D-format CSV file(s)")
    add_common_arguments(parser, default_frame="anchor")  # Sr3D's allocentric relations are in the anchor's frame
    parser.add_argument(
        "--oracle-parse",
        action="store_true",
        help="analysis only (Sr3D): build query graphs from the CSV's reference_type and anchor columns",
    )
    parser.add_argument(
        "--standard",
        action="store_true",
        help="Nr3D's standard filter: only utterances with mentions_target_class and correct_guess both True",
    )


def run(args: argparse.Namespace) -> int:
    items = read_utterances([Path(p) for p in args.utterances], limit=args.limit)
    if args.standard:
        items = standard_items(items)
    if args.oracle_parse:
        return run_benchmark("ReferIt3D", items, oracle_graph, "oracle (analysis only)", args)
    return run_benchmark("ReferIt3D", items, parser_graph_builder(args.parser), args.parser, args)


def read_utterances(paths: list[Path], limit: int | None = None) -> list[GroundingItem]:
    """Utterances of ReferIt3D CSVs, tagged by reference type, difficulty and view dependence."""
    items: list[GroundingItem] = []
    for path in paths:
        if not path.is_file():
            raise FileNotFoundError(f"utterance file {str(path)!r} does not exist")
        with path.open(newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            missing = [c for c in REQUIRED_COLUMNS if c not in (reader.fieldnames or [])]
            if missing:
                raise ValueError(f"{path}: not a ReferIt3D CSV, missing column(s) {', '.join(missing)}")
            for line, row in enumerate(reader, start=2):
                try:
                    target = int(row["target_id"])
                except ValueError:
                    raise ValueError(f"{path}:{line}: target_id {row['target_id']!r} is not an integer") from None
                analysis = {k: row[k] for k in ANALYSIS_COLUMNS if row.get(k)}
                items.append(GroundingItem(row["scan_id"], target, row["utterance"], _tags(row), analysis))
    return items[:limit] if limit is not None else items


def standard_items(items: list[GroundingItem]) -> list[GroundingItem]:
    """Nr3D's standard evaluation set (``STANDARD_COLUMNS`` both True); an error on a CSV without them."""
    if any(not set(STANDARD_COLUMNS) <= set(item.analysis) for item in items):
        raise ValueError(f"--standard needs Nr3D's {' and '.join(STANDARD_COLUMNS)} columns in every row")
    return [item for item in items if all(item.analysis[c].strip().lower() == "true" for c in STANDARD_COLUMNS)]


def _tags(row: dict[str, str]) -> dict[str, str]:
    tags = {}
    if row.get("reference_type"):
        tags["reference_type"] = row["reference_type"]
    parts = (row.get("stimulus_id") or "").split("-")
    if len(parts) >= 5 and parts[2].isdigit():  # scene-class-N-target-distractors: N objects of the class
        tags["difficulty"] = "easy" if int(parts[2]) <= 2 else "hard"
    words = set(re.findall(r"[a-z]+", row["utterance"].lower()))
    tags["view"] = "view-dependent" if words & VIEW_DEPENDENT_WORDS else "view-independent"
    return tags


_ORACLE_PHRASES = {
    "left": "left of",
    "right": "right of",
    "front": "in front of",
    "back": "behind",
    "above": "above",
    "below": "under",
}


def oracle_graph(item: GroundingItem, graph: Any) -> ParsedQuery:
    """Analysis only: the query graph Sr3D's generator meant, from its reference type and anchors."""
    info = item.analysis
    if not {"reference_type", "instance_type", "anchors_types"} <= set(info):
        raise ValueError("--oracle-parse needs Sr3D's reference_type, instance_type and anchors_types columns")
    target = QueryNode(info["instance_type"])
    anchors = [QueryNode(a) for a in ast.literal_eval(info["anchors_types"])]
    kind = info["reference_type"]
    if kind in ("closest", "farthest"):
        edge = QueryEdge(target, "closest to" if kind == "closest" else "farthest from", anchors[0], "superlative")
    elif kind == "between":
        edge = QueryEdge(target, "between", anchors[0], "spatial", anchors[1])
    elif kind == "supporting":
        edge = QueryEdge(anchors[0], "on", target)
    elif kind == "supported-by":
        edge = QueryEdge(target, "on", anchors[0])
    elif kind in _ORACLE_PHRASES:
        edge = QueryEdge(target, _ORACLE_PHRASES[kind], anchors[0])
    else:
        raise ValueError(f"unknown Sr3D reference type {kind!r}")
    return ParsedQuery(QueryGraph(target, (edge,)))
