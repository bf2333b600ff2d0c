"""Ablations on the human-written development sets: every part of grounding switched off in turn.

``ovsg eval ablations --nr3d CSV --scanrefer JSON`` grounds each set once with all parts on and
once per part of ``ABLATABLE_PARTS`` switched off (``GroundingConfig.ablate``), parsing every
utterance once and encoding every scan once, and prints one table: the gain of each part is
what the full system loses without it. Use development data only (ScanNet train scenes).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from ovsg.evaluation.grounding_eval import GroundingItem, parser_graph_builder, predict_configs
from ovsg.grounding.config import (
    ABLATABLE_PARTS,
    GroundingConfig,
    add_method_argument,
    add_spatial_scorer_argument,
)
from ovsg.parsing import PARSERS

FULL = "all parts"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--nr3d", metavar="CSV", help="Nr3D-format CSV (its standard filter is applied)")
    parser.add_argument("--scanrefer", metavar="JSON", help="ScanRefer-format JSON")
    parser.add_argument("--scenes", default=None, help="data root with scannet/objects.jsonl.gz (or the file itself)")
    parser.add_argument(
        "--parts", nargs="+", default=list(ABLATABLE_PARTS), choices=ABLATABLE_PARTS, help="parts to switch off"
    )
    add_method_argument(parser)
    parser.add_argument("--parser", default="offline", choices=PARSERS.names(), help="query parser")
    add_spatial_scorer_argument(parser)
    parser.add_argument("--json", action="store_true")


def run(args: argparse.Namespace) -> int:
    from ovsg.evaluation.referit3d import read_utterances, standard_items
    from ovsg.evaluation.scanrefer import read_descriptions
    from ovsg.scenes.scannet import ScanNetScenes

    sets: list[tuple[str, list[GroundingItem], GroundingConfig]] = []
    base = GroundingConfig(method=args.method, spatial_scorer=args.spatial_scorer)
    if args.nr3d:
        nr3d = standard_items(read_utterances([Path(args.nr3d)]))
        sets.append(("Nr3D", nr3d, replace(base, frame="anchor")))  # ovsg eval referit3d's default frame
    if args.scanrefer:
        sets.append(("ScanRefer", read_descriptions(Path(args.scanrefer), ScanNetScenes(args.scenes)), base))
    if not sets:
        raise ValueError("name at least one development set: --nr3d CSV and/or --scanrefer JSON")
    table = ablation_table(sets, args.parts, args.parser, args.scenes)
    print(json.dumps(table, indent=2) if args.json else format_table(table))
    return 0


def ablation_table(
    sets: list[tuple[str, list[GroundingItem], GroundingConfig]],
    parts: list[str],
    parser: str,
    data_root: str | None,
) -> dict[str, dict[str, float]]:
    """Top-1 accuracy (percent) of each set, with all parts and with each part switched off."""
    table: dict[str, dict[str, float]] = {}
    for name, items, config in sets:
        configs = {FULL: config, **{f"without {part}": replace(config, ablate=(part,)) for part in parts}}
        predictions = predict_configs(items, parser_graph_builder(parser), data_root, configs)
        for row, preds in predictions.items():
            table.setdefault(row, {})[name] = round(100.0 * sum(p.correct for p in preds) / len(preds), 2)
    return table


def format_table(table: dict[str, dict[str, Any]]) -> str:
    """A Markdown table: one row per configuration, one column per set, the change from all parts."""
    sets = list(next(iter(table.values())))
    full = table[FULL]
    lines = ["| grounding | " + " | ".join(sets) + " |", "|---|" + "---:|" * len(sets)]
    for row, values in table.items():
        cells = [f"{values[s]:.2f}" if row == FULL else f"{values[s]:.2f} ({values[s] - full[s]:+.2f})" for s in sets]
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
