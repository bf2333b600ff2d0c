"""``ovsg eval srp``: SRP accuracy and AUROC on held-out pose pairs with held-out phrasings.

The evaluation pairs ship with ovsg (``ovsg/data/srp_eval_v1/``, written by
``data_synth.pose_pairs`` from ScanNet VAL-scene statistics with a seed of its own);
their labels are computed here, from the same geometric rules in the same frames,
never read from a file and never produced by the SRP itself. Every pair is scored
against every phrase of a table: the held-out table (new wordings, never trained on)
gives the headline figures, the training table the figure beside it.

``add_arguments`` / ``run`` are the CLI hooks; ``evaluate`` is what training calls;
``time_srp_batch`` is the ``ovsg bench`` timing.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.graph.box import centers
from ovsg.spatial.frames import to_frame
from ovsg.spatial.phrases import HELDOUT_TABLE, PhraseTable, load_phrase_table
from ovsg.spatial.rules import BASE_RELATIONS, margin

DEFAULT_PAIRS = Path(__file__).resolve().parent.parent / "data" / "srp_eval_v1"
FRAMES = ("world", "anchor", "viewer")
#: Decision threshold on the likelihood for accuracy.
THRESHOLD = 0.5


@dataclass(frozen=True)
class EvalPairs:
    """Evaluation pose pairs: world boxes and the look direction of each pair's frame."""

    subject: np.ndarray  # (N, 6)
    anchor: np.ndarray  # (N, 6)
    look: np.ndarray  # (N, 2)
    frame: np.ndarray  # (N,) index into FRAMES
    manifest: dict[str, Any]

    def framed(self) -> tuple[np.ndarray, np.ndarray]:
        """Both boxes in the pair's frame about the anchor's centre, as the grounding engine expresses them."""
        origin = centers(self.anchor)[:, :2]
        return to_frame(self.subject, self.look, origin), to_frame(self.anchor, self.look, origin)

    def __len__(self) -> int:
        return len(self.subject)


def load_eval_pairs(path: str | Path = DEFAULT_PAIRS, limit: int | None = None) -> EvalPairs:
    """A folder with ``pairs.safetensors`` and ``manifest.json`` (or the safetensors file itself)."""
    from safetensors.numpy import load_file

    path = Path(path)
    folder, file = (path.parent, path) if path.suffix == ".safetensors" else (path, path / "pairs.safetensors")
    if not file.is_file():
        raise FileNotFoundError(
            f"no evaluation pairs at {str(file)!r}; write them with `python -m data_synth.pose_pairs --out <folder>` "
            "or pass --pairs <folder>"
        )
    manifest_file = folder / "manifest.json"
    manifest = json.loads(manifest_file.read_text()) if manifest_file.is_file() else {}
    t = load_file(str(file))
    n = len(t["subject"]) if limit is None else min(limit, len(t["subject"]))
    return EvalPairs(
        subject=t["subject"][:n].astype(np.float64),
        anchor=t["anchor"][:n].astype(np.float64),
        look=t["look"][:n].astype(np.float64),
        frame=t["frame"][:n].astype(np.int64),
        manifest=manifest,
    )


def phrase_labels(table: PhraseTable, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """Ground truth by the rules: phrase p is true of pair m iff all its base relations hold.

    Shapes: subject (M, 6), anchor (M, 6) in the pairs' frames -> (M, P) bool
    """
    holds = {rel: margin(rel, subject, anchor) > 0 for rel in BASE_RELATIONS}
    out = np.ones((len(subject), len(table)), dtype=bool)
    for j, rels in enumerate(table.phrases.values()):
        for rel in rels:
            out[:, j] &= holds[rel]
    return out


def binary_auroc(scores: np.ndarray, labels: np.ndarray) -> float:
    """Area under the ROC curve (Mann-Whitney, ties count half); NaN when one class is absent."""
    from scipy.stats import rankdata

    scores, labels = np.ravel(scores), np.ravel(labels).astype(bool)
    n_pos, n_neg = int(labels.sum()), int((~labels).sum())
    if n_pos == 0 or n_neg == 0:
        return float("nan")
    ranks = rankdata(scores)
    return float((ranks[labels].sum() - n_pos * (n_pos + 1) / 2) / (n_pos * n_neg))


def binary_metrics(scores: np.ndarray, labels: np.ndarray) -> dict[str, float]:
    """Accuracy and balanced accuracy (percent) at ``THRESHOLD``, AUROC, counts."""
    scores, labels = np.ravel(scores), np.ravel(labels).astype(bool)
    pred = scores >= THRESHOLD
    tpr = float(pred[labels].mean()) if labels.any() else float("nan")
    tnr = float((~pred[~labels]).mean()) if (~labels).any() else float("nan")
    return {
        "accuracy": round(100.0 * float((pred == labels).mean()), 3),
        "balanced_accuracy": round(100.0 * float(np.nanmean([tpr, tnr])), 3),
        "auroc": round(binary_auroc(scores, labels), 5),
        "n": int(labels.size),
        "positives": int(labels.sum()),
    }


def evaluate(scorer: Any, pairs: EvalPairs, table: PhraseTable) -> dict[str, Any]:
    """Score every pair against every phrase of ``table``; overall, per base relation, per frame.

    ``per_relation[r]`` covers the phrases that assert ``r`` (alone or with others).
    """
    subject, anchor = pairs.framed()
    labels = phrase_labels(table, subject, anchor)  # (N, P)
    scores = scorer.score_grid(table.texts(), subject, anchor)  # (N, P)
    out: dict[str, Any] = binary_metrics(scores, labels)
    out["table"] = {"name": table.name, "hash": table.hash, "phrases": len(table)}
    out["pairs"] = len(pairs)
    rels = list(table.phrases.values())
    out["per_relation"] = {}
    for rel in BASE_RELATIONS:
        cols = [j for j, r in enumerate(rels) if rel in r]
        if cols:
            out["per_relation"][rel] = binary_metrics(scores[:, cols], labels[:, cols])
    out["per_frame"] = {}
    for i, name in enumerate(FRAMES):
        rows = pairs.frame == i
        if rows.any():
            out["per_frame"][name] = binary_metrics(scores[rows], labels[rows])
    out["per_combination"] = {}
    for combo in table.combinations():
        cols = [j for j, r in enumerate(rels) if r == combo]
        out["per_combination"]["+".join(combo)] = binary_metrics(scores[:, cols], labels[:, cols])
    out["per_phrase"] = {
        p: round(100.0 * float(((scores[:, j] >= THRESHOLD) == labels[:, j]).mean()), 3)
        for j, p in enumerate(table.texts())
    }
    return out


def evaluate_checkpoint(
    checkpoint: str | Path | None = None,
    pairs: str | Path | None = None,
    phrases: str | Path = HELDOUT_TABLE,
    limit: int | None = None,
) -> dict[str, Any]:
    """The ``--json`` document: held-out phrasings (headline) and the training table beside them."""
    from ovsg.spatial.srp_scorer import DEFAULT_CHECKPOINT, SRPScorer

    scorer = SRPScorer(checkpoint or DEFAULT_CHECKPOINT)
    return evaluate_scorer(scorer, load_eval_pairs(pairs or DEFAULT_PAIRS, limit), load_phrase_table(phrases))


def evaluate_scorer(scorer: Any, eval_pairs: EvalPairs, heldout: PhraseTable) -> dict[str, Any]:
    held = evaluate(scorer, eval_pairs, heldout)
    train_table = load_phrase_table((scorer.card.get("phrase_table") or {}).get("name", "srp_phrases_v1"))
    trained = evaluate(scorer, eval_pairs, train_table)
    doc = {k: held[k] for k in ("accuracy", "balanced_accuracy", "auroc", "n", "positives")}
    doc.update(
        per_relation=held["per_relation"],
        per_frame=held["per_frame"],
        per_combination=held["per_combination"],
        per_phrase=held["per_phrase"],
        phrases=held["table"],
        train_phrases={
            k: trained[k]
            for k in ("accuracy", "balanced_accuracy", "auroc", "n", "positives", "per_relation", "per_frame")
        },
        pairs={"count": len(eval_pairs), "manifest": _manifest_summary(eval_pairs.manifest)},
        checkpoint=str(scorer.checkpoint) if scorer.checkpoint else None,
    )
    return doc


def _manifest_summary(manifest: dict[str, Any]) -> dict[str, Any]:
    keys = ("generator", "version", "seed", "sha256")
    out = {k: manifest.get(k) for k in keys}
    out["split"] = (manifest.get("config") or {}).get("split")
    return out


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
        "--pairs", default=None, help="evaluation pose pairs folder (default: the packaged ovsg/data/srp_eval_v1)"
    )
    parser.add_argument(
        "--phrases", default=HELDOUT_TABLE, help=f"phrase table name or JSON path (default: {HELDOUT_TABLE})"
    )
    parser.add_argument("--limit", type=int, default=None, help="evaluate the first N pairs only")
    parser.add_argument("--json", action="store_true", help="print JSON")


def run(args: argparse.Namespace) -> int:
    """Evaluate and print a table (or JSON with ``--json``); 0 on success."""
    doc = evaluate_checkpoint(args.checkpoint, args.pairs, args.phrases, args.limit)
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    print(format_report(doc))
    return 0


def format_report(doc: dict[str, Any]) -> str:
    rows = [
        f"SRP on {doc['pairs']['count']} held-out pose pairs x {doc['phrases']['phrases']} phrasings "
        f"({doc['phrases']['name']}), checkpoint {doc['checkpoint']}",
        "",
        f"{'':24s} {'accuracy %':>10s} {'balanced %':>10s} {'AUROC':>7s} {'examples':>9s}",
    ]

    def line(name: str, m: dict[str, Any]) -> str:
        return f"{name:24s} {m['accuracy']:10.2f} {m['balanced_accuracy']:10.2f} {m['auroc']:7.4f} {m['n']:9d}"

    rows.append(line("held-out phrasings", doc))
    rows.append(line("training phrasings", doc["train_phrases"]))
    rows.append("")
    rows.append("held-out phrasings, per base relation:")
    rows += [line(f"  {rel}", m) for rel, m in doc["per_relation"].items()]
    rows.append("held-out phrasings, per frame:")
    rows += [line(f"  {frame}", m) for frame, m in doc["per_frame"].items()]
    worst = sorted(doc["per_phrase"].items(), key=lambda kv: kv[1])[:5]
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
