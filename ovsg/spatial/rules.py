"""Geometric rules for the base spatial relations, as signed margins in metres.

``margin(relation, A, B) > 0`` means "A <relation> B" holds, in whatever frame the
boxes are expressed (see ``frames.py``: x right, y away from the speaker, z up).
The sign is the ground truth for synthetic SRP labels and benchmark queries; the
magnitude gives the geometric-rule scorer a soft, rankable score.

The rules are *furniture-true*: they read boxes the way ScanNet annotates furniture, where a
table's or desk's box reaches the floor, a bookcase's box encloses its shelves and what stands
on them, and a wall is a thin tall box. So "in front of the desk" holds for the chair pulled in
under its front edge, "under the desk" for a bin on the floor inside the desk's footprint, "on
the shelf" for a book inside the upper part of the bookcase's box, and "against" for things
touching an anchor face to face. ``CLASSIC_MARGINS`` keeps the readings that ignored this, for the
``furniture_relations`` ablation; the constants below were read off ScanNet train scenes.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ovsg.graph.box import box_gap, centers

#: Vertical slack (m) within which a box's bottom "rests on" another's top.
SUPPORT_TOLERANCE = 0.08
#: Boxes closer than this (m, closest points) are "near"; small, so "near" is not true of every pair.
NEAR_DISTANCE = 0.3

#: Anchors no taller than this (m) can have things standing under their top: tables, desks, benches
#: (ScanNet train heights, p50 / p90: desk 0.83 / 1.31, table 0.76 / 0.94; bookshelf p50 1.83).
TABLE_MAX_HEIGHT = 1.2
#: A thing under a table's top ends at least this far (m) below it: the top's thickness and a gap
#: (bins inside ScanNet desks' footprints end 0.3-0.7 m below the desk top; a pushed-in chair reaches it).
UNDER_CLEARANCE = 0.15
#: A thing whose bottom is within this (m) of its anchor's bottom stands on the floor the anchor stands
#: on (bins under ScanNet desks: bottoms up to 0.13 m off the desk's); higher, inside the anchor's box,
#: it rests on an inner surface: a shelf, a bed's mattress below its headboard (ScanNet books in
#: bookshelves: bottoms anywhere from 0 to 0.9 of the height).
FLOOR_TOLERANCE = 0.15
#: "On" a shelf is on one in the upper part of the anchor's box: a thing inside it whose bottom is
#: below this share of its height is in it, not on it (a pillow on a couch's seat, books on a
#: bookcase's lowest shelves), which keeps the top-surface reading where the two meet: Sr3D calls
#: the pillow on a couch's back "supported by" it and the one on its seat not.
SHELF_UPPER_SHARE = 0.5
#: "against": the facing sides at most this far apart (m); ScanNet wall boxes are 0.08-0.37 m thick
#: and beds, desks, cabinets pushed to a wall overlap its box by 0.1-0.3 m, which also counts.
AGAINST_GAP = 0.1
#: "against": the boxes face each other over at least this share of the narrower one's side.
AGAINST_FACE_SHARE = 0.5

BASE_RELATIONS = ("left", "right", "front", "behind", "in", "on", "above", "under", "near", "against")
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


def _left_of_face(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return b[:, 0] - centers(a)[:, 0]


def _right_of_face(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return centers(a)[:, 0] - b[:, 3]


def _front_of_face(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return b[:, 1] - centers(a)[:, 1]


def _behind_face(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return centers(a)[:, 1] - b[:, 4]


def _tucked(a: np.ndarray, b: np.ndarray, axis: int, sign: int) -> np.ndarray:
    """A is pushed in under B's edge on one side: it sticks out past B's face there (by more than
    ``SUPPORT_TOLERANCE``), its centre is on that half of B, and it stands lower than B's top (not
    resting on it). Chairs at ScanNet desks
    with a known front: of the nearest chair within 1.5 m, 26% have their centre beyond the desk's
    front face and 54% are pulled in this way; of the things resting on a desk's top, none count."""
    ca, cb = centers(a)[:, axis], centers(b)[:, axis]
    if sign < 0:
        out, half = b[:, axis] - a[:, axis], cb - ca
    else:
        out, half = a[:, 3 + axis] - b[:, 3 + axis], ca - cb
    return np.minimum.reduce([out - SUPPORT_TOLERANCE, half, b[:, 5] - SUPPORT_TOLERANCE - a[:, 2]])


def _left(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum(_left_of_face(a, b), _tucked(a, b, 0, -1))


def _right(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum(_right_of_face(a, b), _tucked(a, b, 0, 1))


def _front(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum(_front_of_face(a, b), _tucked(a, b, 1, -1))


def _behind(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum(_behind_face(a, b), _tucked(a, b, 1, 1))


def _inside(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    c = centers(a)
    centre_inside = np.minimum(c - b[:, :3], b[:, 3:] - c).min(axis=1)
    vol_a = np.prod(a[:, 3:] - a[:, :3], axis=1)
    vol_b = np.prod(b[:, 3:] - b[:, :3], axis=1)
    smaller = np.cbrt(vol_b) - np.cbrt(vol_a)
    return np.minimum(centre_inside, smaller)


def _vertical_overlap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """> 0 when the height ranges of A and B overlap (by how much, m)."""
    return np.minimum(a[:, 5] - b[:, 2], b[:, 5] - a[:, 2])


def _on_top(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A rests on B's top: its bottom at B's top, its centre over B's footprint."""
    resting = SUPPORT_TOLERANCE - np.abs(a[:, 2] - b[:, 5])
    return np.minimum(resting, _center_in_footprint(a, b))


def _on_shelf(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A stands on a surface in the upper part of B's box: centre over its footprint, bottom in the
    upper ``SHELF_UPPER_SHARE`` of B's height (and off its floor), top within B's. A bookcase's box
    holds its shelves and a desk's its hutch, so a book on a shelf or a keyboard on a desk under a
    hutch is inside the box, not on its top; what stands on the floor under a desk is not "on" it."""
    floor = np.maximum(FLOOR_TOLERANCE, SHELF_UPPER_SHARE * (b[:, 5] - b[:, 2]))
    raised = a[:, 2] - (b[:, 2] + floor)
    below_top = b[:, 5] + SUPPORT_TOLERANCE - a[:, 5]
    # the shelf itself is not in the box, so this reading is never surer than resting on a seen top:
    # at most half of ``_on_top``'s largest margin, and a thing on the top outranks one inside
    surest = SUPPORT_TOLERANCE / 2
    return np.minimum.reduce([_center_in_footprint(a, b), raised, below_top, np.full(len(a), surest)])


def _on(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum(_on_top(a, b), _on_shelf(a, b))


def _above(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.minimum(a[:, 2] - b[:, 5] + SUPPORT_TOLERANCE, _footprint_overlap(a, b))


def _below(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A lies below B's bottom, footprints overlapping (a box under a hanging lamp, a bin under a shelf board)."""
    return np.minimum(b[:, 2] - a[:, 5] + SUPPORT_TOLERANCE, _footprint_overlap(a, b))


def _under_top(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A stands under B's top: on the floor B stands on, centre inside B's footprint, ending
    ``UNDER_CLEARANCE`` below B's top, and B is table-high. ScanNet table and desk boxes reach the
    floor, so what is under a desk is inside its box, never below its bottom."""
    same_floor = FLOOR_TOLERANCE - np.abs(a[:, 2] - b[:, 2])
    clear = b[:, 5] - UNDER_CLEARANCE - a[:, 5]
    table_high = TABLE_MAX_HEIGHT - (b[:, 5] - b[:, 2])
    return np.minimum.reduce([_center_in_footprint(a, b), same_floor, clear, table_high])


def _under(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.maximum(_below(a, b), _under_top(a, b))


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
    """Closer than ``NEAR_DISTANCE``, by distance alone. A furniture-true "next to" (side by side, so
    that a bin under a desk is not next to it) cost Sr3D 26 of its 7,238 "closest" utterances: Sr3D's
    "near" / "close to" the desk is the nearest thing, under it or not. The engine's pragmatic prior
    still prefers the nearer of two things that are both near."""
    return NEAR_DISTANCE - box_gap(a, b)


def _against(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A touches B face to face: along one horizontal axis the facing sides are at most
    ``AGAINST_GAP`` apart (or overlap, as furniture overlaps a thick wall box), along the other the
    boxes share ``AGAINST_FACE_SHARE`` of the narrower side (a bed's head along the wall, not its
    corner), the heights overlap, and A's centre is outside B's footprint (beside it, not in it).
    Boxes are axis-aligned in the pair's frame, so the faces that touch are parallel there."""
    best = np.full(len(a), -np.inf)
    for k, j in ((0, 1), (1, 0)):
        gap = np.maximum(a[:, k] - b[:, 3 + k], b[:, k] - a[:, 3 + k])
        shared = np.minimum(a[:, 3 + j], b[:, 3 + j]) - np.maximum(a[:, j], b[:, j])
        narrower = np.minimum(a[:, 3 + j] - a[:, j], b[:, 3 + j] - b[:, j])
        best = np.maximum(best, np.minimum(AGAINST_GAP - gap, shared - AGAINST_FACE_SHARE * narrower))
    return np.minimum.reduce([best, _vertical_overlap(a, b), -_center_in_footprint(a, b)])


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
    "against": _against,
}
#: The readings before furniture-true relations (the ``furniture_relations`` ablation): a direction
#: only past the anchor's face, "on" only on its top, "under" only below its bottom, "against" read
#: as "near".
CLASSIC_MARGINS: dict[str, Margin] = {
    **MARGINS,
    "left": _left_of_face,
    "right": _right_of_face,
    "front": _front_of_face,
    "behind": _behind_face,
    "on": _on_top,
    "under": _below,
    "against": _near,
}


def margin(relation: str, subject: np.ndarray, anchor: np.ndarray, furniture: bool = True) -> np.ndarray:
    """Signed margin (m) of "subject <relation> anchor"; > 0 where it holds.

    ``furniture=False`` reads the classic rules (``CLASSIC_MARGINS``), for the ablation.

    Shapes:
        subject: (M, 6), anchor: (M, 6) in one frame -> (M,)
    """
    if relation not in MARGINS:
        raise ValueError(f"unknown base relation {relation!r}; choose one of: {', '.join(BASE_RELATIONS)}")
    table = MARGINS if furniture else CLASSIC_MARGINS
    return table[relation](np.atleast_2d(subject), np.atleast_2d(anchor))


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
