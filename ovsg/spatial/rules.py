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


def holds(relations: tuple[str, ...], subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
    """Whether every one of ``relations`` holds. Shapes: (M, 6), (M, 6) -> (M,) bool."""
    out = np.ones(len(np.atleast_2d(subject)), dtype=bool)
    for rel in relations:
        out &= margin(rel, subject, anchor) > 0
    return out


#: Smallest half-width (m) of the corridor between two anchors in which a target is "between" them.
BETWEEN_HALF_WIDTH = 0.5


def between_margin(subject: np.ndarray, anchor1: np.ndarray, anchor2: np.ndarray) -> np.ndarray:
    """Signed margin (m) of "subject between anchor1 and anchor2", judged in the floor plane.

    The subject's centre must project inside the segment joining the anchors' centres and lie
    within a corridor around it (half-width: half the segment, at least ``BETWEEN_HALF_WIDTH``).

    Shapes:
        subject, anchor1, anchor2: (M, 6) -> (M,)
    """
    c = centers(np.atleast_2d(subject))[:, :2]
    p1 = centers(np.atleast_2d(anchor1))[:, :2]
    p2 = centers(np.atleast_2d(anchor2))[:, :2]
    seg = p2 - p1
    length = np.linalg.norm(seg, axis=1)
    t = np.einsum("md,md->m", c - p1, seg) / np.maximum(length**2, 1e-9)
    perp = np.linalg.norm(c - (p1 + t[:, None] * seg), axis=1)
    half_width = np.maximum(BETWEEN_HALF_WIDTH, 0.5 * length)
    return np.minimum.reduce([t * length, (1.0 - t) * length, half_width - perp])
