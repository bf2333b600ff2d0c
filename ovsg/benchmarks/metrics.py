"""Grounding metrics of the paper: IoU_BB, IoU_3D and grounding success, top-1 and top-3.

A query's outcome is the IoU of each ranked prediction (best first) with the ground-truth
entity. Success at threshold t and depth k means that one of the k best predictions has
IoU >= t ("top-3 success" = any of the 3 best). Every figure is a mean over queries
(success as a percentage of queries), reported per query kind; the reference code summed
per-query values instead, which makes kinds of different sizes incomparable.

A query that could not be answered (unparsable text, unreadable phrase) counts as a
query with no prediction: IoU 0 and no success at any depth.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ovsg.graph.box import box_iou

#: IoU thresholds of the success rates (the paper's headline figure uses 0.5).
THRESHOLDS = (0.15, 0.25, 0.5, 0.75)
#: Ranking depths of the success rates.
TOP_K = (1, 3)


def iou_bb(predicted: np.ndarray, truth: np.ndarray) -> float:
    """3D IoU of two axis-aligned boxes (6,) ``[min xyz, max xyz]``."""
    return float(box_iou(np.asarray(predicted, dtype=np.float64), np.asarray(truth, dtype=np.float64)))


def iou_3d(predicted: np.ndarray | None, truth: np.ndarray | None) -> float | None:
    """IoU of two point-index sets, or None when either side has no points.

    Shapes:
        predicted: (P,) int, truth: (G,) int (repeats are ignored).
    """
    if predicted is None or truth is None:
        return None
    p, g = np.unique(np.asarray(predicted)), np.unique(np.asarray(truth))
    union = len(np.union1d(p, g))
    if union == 0:
        return None
    return float(len(np.intersect1d(p, g, assume_unique=True)) / union)


@dataclass(frozen=True)
class QueryOutcome:
    """One query answered by one method.

    ``iou_bb`` holds the IoU_BB of each ranked prediction, best first (empty when the query
    failed); ``iou_3d`` the IoU_3D of the same predictions, or None when the scene has no
    point sets for them.
    """

    kind: str
    iou_bb: tuple[float, ...]
    iou_3d: tuple[float, ...] | None = None
    failed: bool = False


def outcome(
    kind: str,
    predicted_boxes: Sequence[np.ndarray],
    truth_box: np.ndarray,
    predicted_points: Sequence[np.ndarray | None] | None = None,
    truth_points: np.ndarray | None = None,
) -> QueryOutcome:
    """The outcome of one ranked prediction list (boxes best first, point sets aligned with them)."""
    bb = tuple(iou_bb(b, truth_box) for b in predicted_boxes)
    three_d = None
    if predicted_points is not None and truth_points is not None and len(predicted_points) == len(bb):
        values = [iou_3d(p, truth_points) for p in predicted_points]
        if all(v is not None for v in values):
            three_d = tuple(float(v) for v in values if v is not None)
    return QueryOutcome(kind=kind, iou_bb=bb, iou_3d=three_d)


def failed(kind: str) -> QueryOutcome:
    """A query the method could not answer."""
    return QueryOutcome(kind=kind, iou_bb=(), iou_3d=None, failed=True)


def success(ious: Sequence[float], threshold: float, k: int) -> bool:
    """Whether any of the ``k`` best predictions has IoU >= ``threshold``."""
    if k < 1:
        raise ValueError(f"k must be >= 1, got {k}")
    return any(v >= threshold for v in ious[:k])


def _rates(values: list[tuple[float, ...]], thresholds: Sequence[float], top_k: Sequence[int]) -> dict[str, Any]:
    """Mean top-1 IoU and success rates (percent of queries) of per-query IoU lists."""
    n = len(values)
    top1 = [v[0] if v else 0.0 for v in values]
    return {
        "n": n,
        "mean_iou": round(float(np.mean(top1)), 4) if n else None,
        "success": {
            f"top-{k}": {
                f"{t:g}": round(100.0 * sum(success(v, t, k) for v in values) / n, 2) if n else None for t in thresholds
            }
            for k in top_k
        },
    }


def summarize(
    outcomes: Iterable[QueryOutcome],
    thresholds: Sequence[float] = THRESHOLDS,
    top_k: Sequence[int] = TOP_K,
) -> dict[str, dict[str, Any]]:
    """Per query kind: ``n``, ``failed``, ``bb`` and ``3d`` figures (means over queries).

    ``bb``/``3d`` hold ``mean_iou`` (top-1 IoU, failed queries count 0) and ``success``
    ``{"top-1": {"0.5": percent, ...}, "top-3": {...}}``. ``3d`` covers only the queries
    whose predictions and answer all have point sets (``3d["n"]``), and is None when none do.
    """
    by_kind: dict[str, list[QueryOutcome]] = {}
    for o in outcomes:
        by_kind.setdefault(o.kind, []).append(o)
    report = {}
    for kind, items in by_kind.items():
        with_points = [o.iou_3d if o.iou_3d is not None else () for o in items if o.iou_3d is not None or o.failed]
        has_3d = any(o.iou_3d is not None for o in items)
        report[kind] = {
            "n": len(items),
            "failed": sum(o.failed for o in items),
            "bb": _rates([o.iou_bb for o in items], thresholds, top_k),
            "3d": _rates(with_points, thresholds, top_k) if has_3d else None,
        }
    return report
