"""Grounding metrics on hand-built boxes: IoU values, success thresholds, top-3, per-query means."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.benchmarks.metrics import QueryOutcome, failed, iou_3d, iou_bb, outcome, success, summarize

UNIT = np.array([0.0, 0, 0, 1, 1, 1])
SHIFTED = np.array([0.5, 0, 0, 1.5, 1, 1])  # half of UNIT: intersection 0.5, union 1.5
FAR = np.array([5.0, 5, 5, 6, 6, 6])
TALL = np.array([0.0, 0, 0, 1, 1, 4])  # contains UNIT: IoU 1/4


def test_iou_bb_values():
    assert iou_bb(UNIT, UNIT) == pytest.approx(1.0)
    assert iou_bb(UNIT, SHIFTED) == pytest.approx(1 / 3)
    assert iou_bb(UNIT, FAR) == 0.0
    assert iou_bb(UNIT, TALL) == pytest.approx(0.25)
    assert iou_bb(UNIT, np.array([1.0, 0, 0, 2, 1, 1])) == 0.0  # touching faces: no volume in common


def test_iou_3d_on_point_sets_and_missing_points():
    assert iou_3d(np.array([1, 2, 3]), np.array([2, 3, 4])) == pytest.approx(0.5)
    assert iou_3d(np.array([1, 1, 2]), np.array([1, 2])) == pytest.approx(1.0)  # repeats ignored
    assert iou_3d(None, np.array([1])) is None
    assert iou_3d(np.array([1]), None) is None


def test_success_is_at_least_threshold_and_looks_at_k_best():
    assert success((0.25,), 0.25, 1)  # >= t
    assert success((0.25,), 0.15, 1)
    assert not success((0.25,), 0.5, 1)
    ranked = (0.0, 0.6, 0.0)
    assert not success(ranked, 0.5, 1)
    assert success(ranked, 0.5, 3)  # top-3: any of the three best
    assert not success((0.0, 0.0, 0.0, 0.9), 0.5, 3)  # the fourth does not count
    assert not success((), 0.15, 3)
    with pytest.raises(ValueError):
        success((1.0,), 0.5, 0)


def test_outcome_from_ranked_boxes_and_points():
    o = outcome("whole", [FAR, SHIFTED, UNIT], UNIT)
    assert o.iou_bb == pytest.approx((0.0, 1 / 3, 1.0))
    assert o.iou_3d is None  # no point sets
    pts = [np.array([9]), np.array([1, 2]), np.array([1, 2, 3])]
    o3 = outcome("whole", [FAR, SHIFTED, UNIT], UNIT, pts, np.array([1, 2, 3]))
    assert o3.iou_3d == pytest.approx((0.0, 2 / 3, 1.0))
    # one prediction without points: no IoU_3D for the query
    assert outcome("whole", [FAR, UNIT], UNIT, [None, np.array([1])], np.array([1])).iou_3d is None


def test_summary_averages_per_query_and_kind_not_sums():
    outcomes = [
        QueryOutcome("object-only", (1.0,)),
        QueryOutcome("object-only", (0.0, 0.8)),
        QueryOutcome("object-only", (0.3,)),
        failed("object-only"),
        QueryOutcome("whole", (0.6,)),
    ]
    s = summarize(outcomes)
    assert set(s) == {"object-only", "whole"}
    oo = s["object-only"]
    assert oo["n"] == 4 and oo["failed"] == 1
    assert oo["bb"]["success"]["top-1"]["0.5"] == pytest.approx(25.0)  # 1 of 4, not a sum of 1
    assert oo["bb"]["success"]["top-3"]["0.5"] == pytest.approx(50.0)
    assert oo["bb"]["success"]["top-1"]["0.25"] == pytest.approx(50.0)  # 1.0 and 0.3
    assert oo["bb"]["success"]["top-1"]["0.75"] == pytest.approx(25.0)
    assert oo["bb"]["mean_iou"] == pytest.approx((1.0 + 0.0 + 0.3 + 0.0) / 4)  # failed counts 0
    assert oo["3d"] is None
    assert s["whole"]["bb"]["success"]["top-1"]["0.5"] == pytest.approx(100.0)
    assert set(oo["bb"]["success"]) == {"top-1", "top-3"}
    assert set(oo["bb"]["success"]["top-1"]) == {"0.15", "0.25", "0.5", "0.75"}


def test_summary_reports_iou_3d_where_points_exist():
    s = summarize([QueryOutcome("whole", (0.4,), (0.7,)), QueryOutcome("whole", (0.9,), (0.2,))])
    assert s["whole"]["3d"]["n"] == 2
    assert s["whole"]["3d"]["success"]["top-1"]["0.5"] == pytest.approx(50.0)
    assert s["whole"]["3d"]["mean_iou"] == pytest.approx(0.45)
