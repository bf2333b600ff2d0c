"""ScanRefer descriptions on ScanNet ground-truth boxes: pick the described object among all boxes.

Reads ScanRefer's JSON (a list of ``{"scene_id", "object_id", "description", ...}``). The
prediction sees only the description and the scene; ``object_name`` is read to tag each
description "unique" or "multiple" (whether its class has other instances), for the breakdown.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

from ovsg.evaluation.grounding_eval import GroundingItem, add_common_arguments, parser_graph_builder, run_benchmark
from ovsg.grounding.config import GroundingConfig
from ovsg.scenes.scannet import ScanNetScenes


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--descriptions", required=True, metavar="JSON", help="ScanRefer-format JSON file")
    add_common_arguments(parser, default_frame=GroundingConfig.frame)


def run(args: argparse.Namespace) -> int:
    items = read_descriptions(Path(args.descriptions), ScanNetScenes(args.scenes), limit=args.limit)
    return run_benchmark("ScanRefer", items, parser_graph_builder(args.parser), args.parser, args)


def read_descriptions(path: Path, scans: ScanNetScenes, limit: int | None = None) -> list[GroundingItem]:
    if not path.is_file():
        raise FileNotFoundError(f"description file {str(path)!r} does not exist")
    try:
        entries = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not valid JSON ({err})") from None
    if not isinstance(entries, list):
        raise ValueError(f"{path}: expected a JSON list of ScanRefer descriptions")
    label_counts: dict[str, Counter[str]] = {}
    items = []
    for i, entry in enumerate(entries[:limit] if limit is not None else entries):
        if not isinstance(entry, dict) or not {"scene_id", "object_id", "description"} <= set(entry):
            raise ValueError(f"{path}: entry {i} needs scene_id, object_id and description")
        try:
            target = int(entry["object_id"])
        except (TypeError, ValueError):
            raise ValueError(f"{path}: entry {i}: object_id {entry['object_id']!r} is not an integer") from None
        tags = {}
        if entry.get("object_name"):
            scene = str(entry["scene_id"])
            if scene not in label_counts:
                label_counts[scene] = Counter(n.text for n in scans.load(scene).nodes if n.type == "object")
            tags["uniqueness"] = (
                "unique" if label_counts[scene][str(entry["object_name"]).replace("_", " ")] <= 1 else "multiple"
            )
        items.append(GroundingItem(str(entry["scene_id"]), target, str(entry["description"]), tags))
    return items
