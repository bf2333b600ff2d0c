"""``ovsg eval srp``: prints SRP accuracy and AUROC on held-out pose pairs with held-out phrasings.

The numbers are computed by ``ovsg.evaluation.srp_report`` (an ``SRPReport``); this module is
the command: ``add_arguments`` / ``run`` are the CLI hooks, ``format_report`` the table,
``time_srp_batch`` the ``ovsg bench`` timing.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.evaluation.srp_report import SRPReport, evaluate_checkpoint
from ovsg.spatial.phrases import HELDOUT_TABLE


# --------------------------------------------------------------------------- CLI hooks
def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``ovsg eval srp``."""
    parser.add_argument(
        "--checkpoint",
        default=None,
        help="SRP checkpoint: <name>.safetensors, its <name>.json card beside it "
        "(default: checkpoints/srp/srp_base.safetensors)",
    )
    parser.add_argument(
        "--pairs", default=None, help="evaluation pose pairs folder (default: the packaged ovsg/data/srp_eval_v2)"
    )
    parser.add_argument(
        "--phrases", default=HELDOUT_TABLE, help=f"phrase table name or JSON path (default: {HELDOUT_TABLE})"
    )
    parser.add_argument("--limit", type=int, default=None, help="evaluate the first N pairs only")
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args: argparse.Namespace) -> int:
    """Evaluate and print a table (or JSON with ``--json``); 0 on success."""
    report = evaluate_checkpoint(args.checkpoint, args.pairs, args.phrases, args.limit)
    print(json.dumps(report.to_dict(), indent=2) if args.json else format_report(report))
    return 0


def format_report(report: SRPReport) -> str:
    """The table: headline rows, then the held-out phrasings per base relation and per frame, and the weakest."""
    rows = [
        f"SRP on {report.pairs['count']} held-out pose pairs x {report.phrases['phrases']} phrasings "
        f"({report.phrases['name']}), checkpoint {report.checkpoint}",
        "",
        f"{'':24s} {'accuracy %':>10s} {'balanced %':>10s} {'AUROC':>7s} {'examples':>9s}",
    ]

    def line(name: str, m: dict[str, Any]) -> str:
        return f"{name:24s} {m['accuracy']:10.2f} {m['balanced_accuracy']:10.2f} {m['auroc']:7.4f} {m['n']:9d}"

    rows.append(line("held-out phrasings", report.to_dict()))
    rows.append(line("training phrasings", report.train_phrases))
    rows.append("")
    rows.append("held-out phrasings, per base relation:")
    rows += [line(f"  {rel}", m) for rel, m in report.per_relation.items()]
    rows.append("held-out phrasings, per frame:")
    rows += [line(f"  {frame}", m) for frame, m in report.per_frame.items()]
    worst = sorted(report.per_phrase.items(), key=lambda kv: kv[1])[:5]
    rows.append("weakest held-out phrasings: " + ", ".join(f"{p!r} {a:.1f}%" for p, a in worst))
    return "\n".join(rows)


# --------------------------------------------------------------------------- bench
def time_srp_batch(
    n_pairs: int = 130 * 16, repeats: int = 50, checkpoint: str | Path | None = None, seed: int = 0
) -> dict[str, Any]:
    """Latency of scoring ``n_pairs`` pose pairs against one phrase in one batch (phrase already cached).

    130 * 16 is every candidate of a 130-object scene with its 16 nearest neighbours.
    """
    import torch

    from ovsg.spatial.srp_scorer import DEFAULT_CHECKPOINT, SRPScorer

    scorer = SRPScorer(checkpoint or DEFAULT_CHECKPOINT)
    rng = np.random.default_rng(seed)
    lo = rng.uniform(-3, 3, (2, n_pairs, 3))
    size = np.exp(rng.uniform(np.log(0.05), np.log(2.0), (2, n_pairs, 3)))
    subject, anchor = (np.concatenate([lo[i], lo[i] + size[i]], axis=1) for i in range(2))
    phrase = "at the left front corner of"
    scorer.score(phrase, subject, anchor)  # warm-up: encodes the phrase, allocates
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        scorer.score(phrase, subject, anchor)
        times.append((time.perf_counter() - t0) * 1e3)
    return {
        "pairs": n_pairs,
        "p50_ms": round(float(np.percentile(times, 50)), 3),
        "p95_ms": round(float(np.percentile(times, 95)), 3),
        "threads": scorer.threads or torch.get_num_threads(),
        "checkpoint": str(scorer.checkpoint),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="ovsg eval srp", description=__doc__.splitlines()[0])
    add_arguments(parser)
    args = parser.parse_args(argv)
    try:
        return run(args)
    except (ValueError, FileNotFoundError) as err:
        print(f"ovsg eval srp: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
