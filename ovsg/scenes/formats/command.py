"""Convert another tool's scene output into an ovsg scene file (format version 1).

``ovsg convert INPUT --format FORMAT -o scene.json``; the same input loads directly as
``FORMAT:INPUT`` wherever a command takes a SCENE.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ovsg.scenes.formats import SCENE_FORMATS, read_document
from ovsg.scenes.scene_file import parse_scene


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", metavar="INPUT", help="the tool's output: a file, or a ScanNet scan folder")
    p.add_argument("--format", required=True, choices=SCENE_FORMATS.names(), help="which tool wrote INPUT")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="the scene JSON file to write")
    p.add_argument(
        "--data-root",
        default=None,
        help="folder holding scannet/scannetv2-labels.combined.tsv (default: $OVSG_DATA_ROOT or ../shared/data)",
    )


def run(args: argparse.Namespace) -> int:
    doc = read_document(args.format, args.input, args.data_root)
    spec = parse_scene(doc, source=args.input)  # nothing is written unless it loads as a scene
    Path(args.output).write_text(dump_document(doc), encoding="utf-8")
    print(f"ovsg: wrote {args.output} ({len(spec.nodes)} objects from {args.format} {args.input})", file=sys.stderr)
    return 0


def dump_document(doc: dict[str, Any]) -> str:
    """The document as JSON with one object a line, so a scene of thousands of objects stays readable."""
    head = {k: v for k, v in doc.items() if k != "objects"}
    lines = ",\n".join("  " + json.dumps(obj) for obj in doc.get("objects", []))
    return json.dumps(head)[:-1] + ', "objects": [\n' + lines + "\n]}\n"
