"""SRP accuracy and AUROC on held-out pose pairs with held-out phrasings: the computation, no printing.

The evaluation pairs ship with ovsg (``ovsg/data/srp_eval_v2/``, written by
``data_synth.pose_pairs`` from ScanNet VAL-scene statistics with a seed of its own);
their labels are computed here, from the same geometric rules in the same frames,
never read from a file and never produced by the SRP itself. Every pair is scored
against every phrase of a table: the held-out table (new wordings, never trained on)
gives the headline figures, the training table the figure beside it.

``evaluate_scorer`` returns an ``SRPReport``; ``ovsg eval srp`` (``srp_eval``) prints it and training
records it in the checkpoint's card. ``binary_auroc`` / ``binary_metrics`` are the pure metrics both use.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.graph.box import centers
from ovsg.spatial.frames import to_frame
from ovsg.spatial.phrases import HELDOUT_TABLE, PhraseTable, load_phrase_table
from ovsg.spatial.rules import BASE_RELATIONS, margin

DEFAULT_PAIRS = Path(__file__).resolve().parent.parent / "data" / "srp_eval_v2"
FRAMES = ("world", "anchor", "viewer")
#: Decision threshold on the likelihood for accuracy.
THRESHOLD = 0.5
#: The headline metrics of a set of (pair, phrase) examples, as ``binary_metrics`` names them.
HEADLINE = ("accuracy", "balanced_accuracy", "auroc", "n", "positives")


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


@dataclass(frozen=True)
class SRPReport:
    """What ``ovsg eval srp`` reports: the held-out phrasings (headline, broken down) and the training table.

    The metric dicts are ``binary_metrics``'s; ``to_dict`` is the ``--json`` document.
    """

    accuracy: float
    balanced_accuracy: float
    auroc: float
    n: int
    positives: int
    per_relation: dict[str, dict[str, float]]
    per_frame: dict[str, dict[str, float]]
    per_combination: dict[str, dict[str, float]]
    #: held-out phrase -> accuracy %
    per_phrase: dict[str, float]
    #: the held-out table: name, hash, phrases
    phrases: dict[str, Any]
    #: the training table's headline metrics, per relation and per frame
    train_phrases: dict[str, Any]
    #: count and a summary of the pairs' manifest
    pairs: dict[str, Any]
    checkpoint: str | None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def evaluate_checkpoint(
    checkpoint: str | Path | None = None,
    pairs: str | Path | None = None,
    phrases: str | Path = HELDOUT_TABLE,
    limit: int | None = None,
) -> SRPReport:
    """The report of an exported SRP (default: the packaged ``srp_base``)."""
    from ovsg.spatial.srp_scorer import DEFAULT_CHECKPOINT, SRPScorer

    scorer = SRPScorer(checkpoint or DEFAULT_CHECKPOINT)
    return evaluate_scorer(scorer, load_eval_pairs(pairs or DEFAULT_PAIRS, limit), load_phrase_table(phrases))


def evaluate_scorer(scorer: Any, eval_pairs: EvalPairs, heldout: PhraseTable) -> SRPReport:
    """The report of a scorer (an ``SRPScorer``, in memory at the end of training or loaded from an export)."""
    held = evaluate(scorer, eval_pairs, heldout)
    train_table = load_phrase_table((scorer.card.get("phrase_table") or {}).get("name", "srp_phrases_v1"))
    trained = evaluate(scorer, eval_pairs, train_table)
    return SRPReport(
        **{k: held[k] for k in HEADLINE},
        per_relation=held["per_relation"],
        per_frame=held["per_frame"],
        per_combination=held["per_combination"],
        per_phrase=held["per_phrase"],
        phrases=held["table"],
        train_phrases={k: trained[k] for k in (*HEADLINE, "per_relation", "per_frame")},
        pairs={"count": len(eval_pairs), "manifest": _manifest_summary(eval_pairs.manifest)},
        checkpoint=str(scorer.checkpoint) if scorer.checkpoint else None,
    )


def _manifest_summary(manifest: dict[str, Any]) -> dict[str, Any]:
    keys = ("generator", "version", "seed", "sha256")
    out = {k: manifest.get(k) for k in keys}
    out["split"] = (manifest.get("config") or {}).get("split")
    return out
