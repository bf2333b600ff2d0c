"""Geometric rules for the base spatial relations, as signed margins in metres.

``margin(relation, A, B) > 0`` means "A <relation> B" holds, in whatever frame the
boxes are expressed (see ``frames.py``: x right, y away from the speaker, z up).
The sign is the ground truth for synthetic SRP labels and benchmark queries; the
magnitude gives the geometric-rule scorer a soft, rankable score.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ovsg.graph.box import box_gap, centers

#: Vertical slack (m) within which a box's bottom "rests on" another's top.
SUPPORT_TOLERANCE = 0.08
#: Boxes closer than this (m, closest points) are "near"; small, so "near" is not true of every pair.
NEAR_DISTANCE = 0.3

BASE_RELATIONS = ("left", "right", "front", "behind", "in", "on", "above", "under", "near")
#: Relations whose truth depends on the frame (the vertical ones and containment do not).
DIRECTIONAL = ("left", "right", "front", "behind")

Margin = Callable[[np.ndarray, np.ndarray], np.ndarray]

#: How fast (m per m of distance) the strip in which a lone direction is meant widens away from the anchor.
LATERAL_FLARE = 0.18


def _footprint_overlap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """> 0 when the xy footprints of A and B overlap (the overlap's smaller side, m)."""
    return np.minimum.reduce([a[:, 3] - b[:, 0], b[:, 3] - a[:, 0], a[:, 4] - b[:, 1], b[:, 4] - a[:, 1]])


def _center_in_footprint(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """> 0 when A's centre lies over B's footprint (distance to its nearest edge, m)."""
    c = centers(a)
    return np.minimum.reduce([c[:, 0] - b[:, 0], b[:, 3] - c[:, 0], c[:, 1] - b[:, 1], b[:, 4] - c[:, 1]])


def _left(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return b[:, 0] - centers(a)[:, 0]


def _right(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return centers(a)[:, 0] - b[:, 3]


def _front(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return b[:, 1] - centers(a)[:, 1]


def _behind(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return centers(a)[:, 1] - b[:, 4]


def _inside(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    c = centers(a)
    centre_inside = np.minimum(c - b[:, :3], b[:, 3:] - c).min(axis=1)
    vol_a = np.prod(a[:, 3:] - a[:, :3], axis=1)
    vol_b = np.prod(b[:, 3:] - b[:, :3], axis=1)
    smaller = np.cbrt(vol_b) - np.cbrt(vol_a)
    return np.minimum(centre_inside, smaller)


def _on(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    resting = SUPPORT_TOLERANCE - np.abs(a[:, 2] - b[:, 5])
    return np.minimum(resting, _center_in_footprint(a, b))


def _above(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.minimum(a[:, 2] - b[:, 5] + SUPPORT_TOLERANCE, _footprint_overlap(a, b))


def _under(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.minimum(b[:, 2] - a[:, 5] + SUPPORT_TOLERANCE, _footprint_overlap(a, b))


#: Weight of the centre distance in ``proximity``: it only tells apart boxes that touch.
CENTRE_TIEBREAK = 0.1


def proximity(subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """How far apart two boxes are, for "closest" and "near": their closest points' distance,
    plus a little of their centres' distance so that touching boxes still rank.

    Shapes:
        subject, anchor: (M, 6) -> (M,) metres
    """
    return box_gap(subject, anchor) + CENTRE_TIEBREAK * np.linalg.norm(centers(subject) - centers(anchor), axis=-1)


def _near(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return NEAR_DISTANCE - box_gap(a, b)


MARGINS: dict[str, Margin] = {
    "left": _left,
    "right": _right,
    "front": _front,
    "behind": _behind,
    "in": _inside,
    "on": _on,
    "above": _above,
    "under": _under,
    "near": _near,
}


def margin(relation: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """Signed margin (m) of "subject <relation> anchor"; > 0 where it holds.

    Shapes:
        subject: (M, 6), anchor: (M, 6) in one frame -> (M,)
    """
    if relation not in MARGINS:
        raise ValueError(f"unknown base relation {relation!r}; choose one of: {', '.join(BASE_RELATIONS)}")
    return MARGINS[relation](np.atleast_2d(subject), np.atleast_2d(anchor))


def lateral_margin(relation: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """How far (m) the subject's centre lies inside the anchor's strip in a direction.

    "The chair in front of the desk" means straight in front, not diagonally off to one side:
    the strip is the anchor's own extent across the direction, widening with distance.

    Shapes:
        subject: (M, 6), anchor: (M, 6) -> (M,); > 0 inside the strip
    """
    if relation not in DIRECTIONAL:
        raise ValueError(f"{relation!r} has no lateral strip; only {', '.join(DIRECTIONAL)} do")
    across = 0 if relation in ("front", "behind") else 1
    subject, anchor = np.atleast_2d(subject), np.atleast_2d(anchor)
    offset = np.abs(centers(subject)[:, across] - centers(anchor)[:, across])
    half_width = (anchor[:, 3 + across] - anchor[:, across]) / 2
    along = np.maximum(margin(relation, subject, anchor), 0.0)
    return half_width + LATERAL_FLARE * along - offset


def holds(relations: tuple[str, ...], subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """Whether every one of ``relations`` holds. Shapes: (M, 6), (M, 6) -> (M,) bool."""
    out = np.ones(len(np.atleast_2d(subject)), dtype=bool)
    for rel in relations:
        out &= margin(rel, subject, anchor) > 0
    return out


#: Points per side of the grid that samples a footprint for ``between_fraction``.
BETWEEN_GRID = 5


def between_fraction(subject: np.ndarray, anchor1: np.ndarray, anchor2: np.ndarray) -> np.ndarray:
    """Share of the subject's footprint inside the convex hull of the two anchors' footprints.

    "Between the lamp and the mug" is judged from above: the hull of two axis-aligned
    rectangles A and B is the union over t in [0, 1] of the interpolated rectangles
    (1 - t) A + t B, so a point is inside when the t-intervals its coordinates allow
    (one linear inequality per bound) overlap. The footprint is sampled on a grid.

    Shapes:
        subject, anchor1, anchor2: (M, 6) -> (M,) in [0, 1]
    """
    subject, a, b = (np.atleast_2d(x) for x in (subject, anchor1, anchor2))
    g = (np.arange(BETWEEN_GRID) + 0.5) / BETWEEN_GRID
    gx, gy = np.meshgrid(g, g, indexing="ij")
    fx, fy = gx.reshape(-1), gy.reshape(-1)  # (G,)
    px = subject[:, 0:1] + fx * (subject[:, 3:4] - subject[:, 0:1])  # (M, G)
    py = subject[:, 1:2] + fy * (subject[:, 4:5] - subject[:, 1:2])
    t_lo = np.zeros(px.shape)
    t_hi = np.ones(px.shape)
    for axis, p in ((0, px), (1, py)):
        # lower bound: (1-t) loA + t loB <= p  ->  t (loB - loA) <= p - loA
        # upper bound: p <= (1-t) hiA + t hiB  ->  t (hiA - hiB) <= hiA - p
        for coef, rhs in (
            (b[:, axis] - a[:, axis], p - a[:, axis : axis + 1]),
            (a[:, 3 + axis] - b[:, 3 + axis], a[:, 3 + axis : 4 + axis] - p),
        ):
            coef = np.broadcast_to(coef[:, None], p.shape)
            with np.errstate(divide="ignore", invalid="ignore"):
                bound = rhs / coef
            t_hi = np.where(coef > 0, np.minimum(t_hi, bound), t_hi)
            t_lo = np.where(coef < 0, np.maximum(t_lo, bound), t_lo)
            t_hi = np.where((coef == 0) & (rhs < 0), -1.0, t_hi)  # constant bound violated
    return (t_lo <= t_hi).mean(axis=1)
