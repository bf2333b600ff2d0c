"""Synthetic pose pairs for the SRP, labelled by the geometric rules in an explicit frame.

A pose pair is two axis-aligned world boxes (subject, anchor) and a look direction
that defines the pair's reference frame (``ovsg.spatial.frames``):

- ``world``: world axes (look +y);
- ``anchor``: the anchor's own facing frame (a speaker facing its front), with a
  random facing, or ScanNet's where it is known;
- ``viewer``: a viewer standing at a random spot looking at the anchor.

Labels are never written by hand: ``PosePairs.relations()`` expresses both boxes in
the frame with ``frames.to_frame`` (exactly what the grounding engine does) and
evaluates every base relation with ``ovsg.spatial.rules``. A phrase is true of a pair
iff all the base relations it asserts hold.

Pairs come from three sources:

- ``constructed`` (most): for each combination of base relations in the phrase table
  (left, left+front, on, under+near, ...) a placement where it holds, with box shapes
  drawn from real objects (a cup and its table come from real "on" pairs), and on
  purpose a share of hard negatives where one relation of the combination just fails:
  left front vs left back, on vs under (roles swapped), in vs on (resting on top
  instead), on vs hovering, near vs a gap just beyond the threshold, a centre just
  inside the anchor's extent;
  and the furniture-true readings of the rules: a share of "under" pairs is a thing on the floor
  under a table's top (hard negatives: beside the table, reaching its top, an anchor too tall to be
  a table), a share of "on" pairs a thing on an inner shelf of a bookcase box (on the box's floor,
  sticking out of its top, off its footprint), and "against" pairs touch a box or a thin wall
  face to face (a gap just too wide, corners only, heights apart);
- ``real``: ScanNet objects with their nearest neighbours, as the engine pairs them;
- ``random``: real box shapes at random offsets.

A small share of boxes is degenerate (zero extent along some axes).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import logging
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from data_synth import DATA_SYNTH_VERSION
from data_synth.box_stats import BoxStats, load_box_stats
from ovsg.graph.box import centers
from ovsg.spatial import rules
from ovsg.spatial.frames import WORLD_LOOK, look_for_anchor, look_for_viewer, to_frame
from ovsg.spatial.phrases import TRAIN_TABLE, load_phrase_table
from ovsg.spatial.rules import (
    AGAINST_FACE_SHARE,
    AGAINST_GAP,
    BASE_RELATIONS,
    FLOOR_TOLERANCE,
    NEAR_DISTANCE,
    SHELF_UPPER_SHARE,
    SUPPORT_TOLERANCE,
    TABLE_MAX_HEIGHT,
    UNDER_CLEARANCE,
)

log = logging.getLogger(__name__)

GENERATOR = "data_synth.pose_pairs"
FRAMES = ("world", "anchor", "viewer")
SOURCES = ("constructed", "real", "random")
VERTICAL = ("on", "in", "above", "under")
#: Constructed pairs by how they are placed: beside, on/in/above/under, furniture-true under and on, against.
FURNITURE_KINDS = ("under_top", "on_shelf")
KINDS = ("horizontal", *VERTICAL, *FURNITURE_KINDS, "against")
DIRECTIONS = {"left": (0, -1), "right": (0, 1), "front": (1, -1), "behind": (1, 1)}  # axis, sign


@dataclass(frozen=True)
class PosePairConfig:
    #: Number of pose pairs.
    n_pairs: int = 200_000
    #: ScanNet split whose boxes shape the pairs: train for training, val for the held-out set.
    split: str = "train"
    #: "scannet" (real statistics) or "builtin" (a small hand table, for tests without the data).
    box_stats: str = "scannet"
    #: Folder holding scannet/; None means $OVSG_DATA_ROOT or ../shared/data.
    data_root: str | None = None
    #: Phrase table whose combinations of base relations the constructed pairs target.
    phrase_table: str = TRAIN_TABLE
    #: Shares of the three sources (renormalised; "real" falls back to "random" without real pairs).
    constructed: float = 0.6
    real: float = 0.25
    random: float = 0.15
    #: Shares of the three frames.
    frame_world: float = 0.4
    frame_anchor: float = 0.3
    frame_viewer: float = 0.3
    #: Weight of combinations with a vertical relation (on, in, above, under) against 1 for the others,
    #: so that vertical relations are not rare (they were under 1% in the reference code).
    vertical_weight: float = 2.0
    #: Weight factor of combinations that assert "near", so that "near" stays true of a minority of pairs.
    near_weight: float = 0.35
    #: Share of constructed pairs where one relation of the target combination just fails.
    hard_negative_rate: float = 0.35
    #: Share of constructed "under" and "on" pairs built as furniture: under a table's top, on a shelf.
    furniture_rate: float = 0.4
    #: Share of constructed "against" pairs whose anchor is a wall (thin and tall).
    wall_rate: float = 0.5
    #: Share of pairs with a zero-extent box (along one to three axes).
    degenerate_rate: float = 0.03
    #: Metres: the largest distance of a directional placement and of a random offset.
    far: float = 3.0
    #: Metres: range of a viewer's distance from the anchor.
    viewer_min: float = 0.8
    viewer_max: float = 6.0

    def __post_init__(self) -> None:
        if self.n_pairs < 1:
            raise ValueError(f"n_pairs must be >= 1, got {self.n_pairs}")
        shares = (self.constructed, self.real, self.random, self.frame_world, self.frame_anchor, self.frame_viewer)
        if min(shares) < 0 or self.constructed + self.real + self.random <= 0:
            raise ValueError("source and frame shares must be >= 0 with a positive sum")
        if self.frame_world + self.frame_anchor + self.frame_viewer <= 0:
            raise ValueError("frame shares must have a positive sum")
        rates = (self.hard_negative_rate, self.degenerate_rate, self.furniture_rate, self.wall_rate)
        if not all(0 <= r <= 1 for r in rates):
            raise ValueError("hard_negative_rate, degenerate_rate, furniture_rate and wall_rate must be in [0, 1]")
        if self.vertical_weight <= 0 or self.near_weight <= 0:
            raise ValueError("vertical_weight and near_weight must be positive")
        if not (0 < self.viewer_min <= self.viewer_max) or self.far <= 0:
            raise ValueError("need 0 < viewer_min <= viewer_max and far > 0")


@dataclass(frozen=True)
class PosePairs:
    """Pose pairs in world coordinates with their frames. Shapes in the field comments."""

    subject: np.ndarray  # (N, 6) world boxes
    anchor: np.ndarray  # (N, 6) world boxes
    look: np.ndarray  # (N, 2) unit look direction of the pair's frame
    frame: np.ndarray  # (N,) int8 index into FRAMES
    source: np.ndarray  # (N,) int8 index into SOURCES
    hard: np.ndarray  # (N,) bool: a constructed hard negative

    def __len__(self) -> int:
        return len(self.subject)

    def framed(self) -> tuple[np.ndarray, np.ndarray]:
        """Both boxes in the pair's frame, rotating about the anchor's centre (as the engine does).

        Shapes: returns (N, 6), (N, 6)
        """
        subject, anchor = self.subject.astype(np.float64), self.anchor.astype(np.float64)
        origin = centers(anchor)[:, :2]
        return to_frame(subject, self.look, origin), to_frame(anchor, self.look, origin)

    def margins(self) -> np.ndarray:
        """Signed margins (m) of every base relation, by the rules, in each pair's frame. Shapes: (N, R)"""
        subject, anchor = self.framed()
        return np.stack([rules.margin(rel, subject, anchor) for rel in BASE_RELATIONS], axis=1)

    def relations(self) -> np.ndarray:
        """Which base relations hold, by the rules, in each pair's frame. Shapes: (N, len(BASE_RELATIONS)) bool"""
        return self.margins() > 0

    def take(self, index: np.ndarray) -> PosePairs:
        return PosePairs(*(getattr(self, f)[index] for f in ("subject", "anchor", "look", "frame", "source", "hard")))

    def counts(self) -> dict[str, object]:
        rel = self.relations()
        degenerate = (np.diff(self.subject.reshape(-1, 2, 3), axis=1) <= 0).any(axis=(1, 2)) | (
            np.diff(self.anchor.reshape(-1, 2, 3), axis=1) <= 0
        ).any(axis=(1, 2))
        return {
            "pairs": len(self),
            "frames": {name: int((self.frame == i).sum()) for i, name in enumerate(FRAMES)},
            "sources": {name: int((self.source == i).sum()) for i, name in enumerate(SOURCES)},
            "hard_negatives": int(self.hard.sum()),
            "degenerate": int(degenerate.sum()),
            "relation_positives": {r: int(rel[:, i].sum()) for i, r in enumerate(BASE_RELATIONS)},
        }


def generate(cfg: PosePairConfig, rng: np.random.Generator, stats: BoxStats | None = None) -> PosePairs:
    """``cfg.n_pairs`` pose pairs, shuffled; deterministic for the state of ``rng``."""
    stats = stats or load_box_stats(cfg.data_root, cfg.split, cfg.box_stats)  # type: ignore[arg-type]
    shares = np.array([cfg.constructed, cfg.real if len(stats.pair_subject) else 0.0, cfg.random])
    if shares.sum() <= 0:
        shares = np.array([0.0, 0.0, 1.0])
    counts = rng.multinomial(cfg.n_pairs, shares / shares.sum())
    frame_p = np.array([cfg.frame_world, cfg.frame_anchor, cfg.frame_viewer])
    frame_p = frame_p / frame_p.sum()
    parts = [
        _constructed(cfg, rng, stats, int(counts[0]), frame_p),
        _real(cfg, rng, stats, int(counts[1]), frame_p),
        _random(cfg, rng, stats, int(counts[2]), frame_p),
    ]
    fields = [
        np.concatenate([getattr(p, f) for p in parts]) for f in ("subject", "anchor", "look", "frame", "source", "hard")
    ]
    pairs = PosePairs(*fields)
    return pairs.take(rng.permutation(len(pairs)))


# --------------------------------------------------------------------------- frames and boxes
def _unit(angle: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def _random_facing(rng: np.random.Generator, n: int) -> np.ndarray:
    """Facing directions: half axis-aligned (as much furniture is), half at any angle. Shapes: (n, 2)"""
    angle = rng.uniform(0, 2 * np.pi, n)
    snapped = rng.random(n) < 0.5
    angle[snapped] = rng.integers(0, 4, snapped.sum()) * (np.pi / 2)
    return _unit(angle)


def _frame_looks(
    rng: np.random.Generator, frame: np.ndarray, facing: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Look directions per frame, and the distance of each viewer (used for viewer frames only).

    Shapes: frame (n,), facing (n, 2) or None (NaN = unknown) -> look (n, 2), distance (n,)
    """
    n = len(frame)
    look = np.broadcast_to(WORLD_LOOK, (n, 2)).copy()
    anchor = frame == FRAMES.index("anchor")
    face = _random_facing(rng, n)
    if facing is not None:
        known = np.all(np.isfinite(facing), axis=1)
        face[known] = facing[known]
    look[anchor] = look_for_anchor(face[anchor])
    viewer = frame == FRAMES.index("viewer")
    look[viewer] = _unit(rng.uniform(0, 2 * np.pi, int(viewer.sum())))
    return look, rng.uniform(0, 1, n)


def _place_viewers(
    cfg: PosePairConfig, frame: np.ndarray, look: np.ndarray, anchor: np.ndarray, u: np.ndarray
) -> np.ndarray:
    """Put each viewer-frame pair's viewer on its line of sight and derive the look with ``look_for_viewer``."""
    viewer = frame == FRAMES.index("viewer")
    if not viewer.any():
        return look
    target = centers(anchor[viewer])[:, :2]
    distance = cfg.viewer_min + u[viewer] * (cfg.viewer_max - cfg.viewer_min)
    position = target - distance[:, None] * look[viewer]
    out = look.copy()
    out[viewer] = look_for_viewer(position, target)
    return out


def _framed_half_extents(size: np.ndarray, look: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Half extents along the frame's x (right) and y (look) axes of a box with world extents ``size``.

    The same footprint growth as ``frames.to_frame``. Shapes: (n, 3), (n, 2) -> (n,), (n,)
    """
    right = np.stack([look[:, 1], -look[:, 0]], axis=1)
    ex = np.abs(right[:, 0]) * size[:, 0] + np.abs(right[:, 1]) * size[:, 1]
    ey = np.abs(look[:, 0]) * size[:, 0] + np.abs(look[:, 1]) * size[:, 1]
    return ex / 2, ey / 2


def _world_boxes(
    origin: np.ndarray, look: np.ndarray, offset: np.ndarray, z_bottom: np.ndarray, size: np.ndarray
) -> np.ndarray:
    """World boxes whose centres sit at frame ``offset`` (x right, y along look) from ``origin``.

    Shapes: origin (n, 2), look (n, 2), offset (n, 2), z_bottom (n,), size (n, 3) -> (n, 6)
    """
    right = np.stack([look[:, 1], -look[:, 0]], axis=1)
    xy = origin + offset[:, :1] * right + offset[:, 1:] * look
    lo = np.concatenate([xy - size[:, :2] / 2, z_bottom[:, None]], axis=1)
    return np.concatenate([lo, lo + size], axis=1)


def _degenerate(rng: np.random.Generator, size: np.ndarray, rate: float) -> np.ndarray:
    """Zero some extents of a ``rate`` share of boxes (a point, a flat picture, a line). Shapes: (n, 3)"""
    out = size.copy()
    pick = rng.random(len(out)) < rate
    axes = rng.random((int(pick.sum()), 3)) < 0.4
    axes[np.arange(len(axes)), rng.integers(0, 3, len(axes))] = True  # at least one axis
    sub = out[pick]
    sub[axes] = 0.0
    out[pick] = sub
    return out


# --------------------------------------------------------------------------- constructed pairs
def _constructed(
    cfg: PosePairConfig, rng: np.random.Generator, stats: BoxStats, n: int, frame_p: np.ndarray
) -> PosePairs:
    combos = load_phrase_table(cfg.phrase_table).combinations()
    weight = np.array(
        [
            (cfg.vertical_weight if set(c) & set(VERTICAL) else 1.0) * (cfg.near_weight if "near" in c else 1.0)
            for c in combos
        ]
    )
    combo = rng.choice(len(combos), size=n, p=weight / weight.sum())
    hard = rng.random(n) < cfg.hard_negative_rate
    violated = np.full(n, "", dtype=object)
    for i in np.flatnonzero(hard):
        violated[i] = combos[combo[i]][rng.integers(len(combos[combo[i]]))]
    frame = rng.choice(3, size=n, p=frame_p).astype(np.int8)
    look, viewer_u = _frame_looks(rng, frame)

    subject_size = np.zeros((n, 3))
    anchor_size = np.zeros((n, 3))
    offset = np.zeros((n, 2))  # subject centre in the frame, relative to the anchor's centre
    z_sub = np.zeros(n)  # subject bottom
    z_anc = np.where(rng.random(n) < 0.7, 0.0, rng.uniform(0.3, 1.5, n))  # anchor bottom
    swap = np.zeros(n, dtype=bool)  # build the mirrored configuration, then exchange the boxes

    kind = np.array([next((v for v in (*VERTICAL, "against") if v in combos[k]), "horizontal") for k in combo])
    furniture = np.isin(kind, ("under", "on")) & (rng.random(n) < cfg.furniture_rate)
    kind[furniture] = np.where(kind[furniture] == "under", "under_top", "on_shelf")
    for name in KINDS:
        idx = np.flatnonzero(kind == name)
        if len(idx) == 0:
            continue
        if name in FURNITURE_KINDS:
            s, a = _furniture_sizes(rng, name, violated[idx] != "", stats.sample_sizes(rng, len(idx)))
        elif name == "against":
            s, a = stats.sample_sizes(rng, len(idx)), stats.sample_sizes(rng, len(idx))
            wall = rng.random(len(idx)) < cfg.wall_rate
            a[wall] = _wall_sizes(rng, int(wall.sum()))
        elif name == "horizontal":
            s, a = stats.sample_sizes(rng, len(idx)), stats.sample_sizes(rng, len(idx))
        else:  # "under" is built as "the subject above the anchor" and swapped, so it borrows "above" shapes
            s, a = stats.sample_pair_sizes(rng, len(idx), "above" if name == "under" else name)
        subject_size[idx] = _degenerate(rng, s, cfg.degenerate_rate)
        anchor_size[idx] = _degenerate(rng, a, cfg.degenerate_rate)
    # framed half extents (after the box grows under rotation) decide where the subject must go
    sx, sy = _framed_half_extents(subject_size, look)
    ax, ay = _framed_half_extents(anchor_size, look)
    hs, ha = subject_size[:, 2], anchor_size[:, 2]

    for name in KINDS:
        idx = np.flatnonzero(kind == name)
        if len(idx) == 0:
            continue
        sub = (sx[idx], sy[idx], ax[idx], ay[idx], hs[idx], ha[idx], z_anc[idx])
        targets = [combos[k] for k in combo[idx]]
        if name in FURNITURE_KINDS:
            off, zs, sw = _furniture(rng, name, violated[idx] != "", *sub)
        elif name == "against":
            off, zs, sw = _against(rng, violated[idx] == "against", *sub)
        elif name == "horizontal":
            off, zs, sw = _horizontal(cfg, rng, targets, violated[idx], *sub)
        elif name in ("on", "in"):
            off, zs, sw = _support(rng, name, violated[idx], *sub)
        else:
            off, zs, sw = _vertical(rng, name, targets, violated[idx], *sub)
        offset[idx], z_sub[idx], swap[idx] = off, zs, sw

    origin = rng.uniform(-4.0, 4.0, (n, 2))
    anchor = _world_boxes(origin, look, np.zeros((n, 2)), z_anc, anchor_size)
    subject = _world_boxes(origin, look, offset, z_sub, subject_size)
    subject[swap], anchor[swap] = anchor[swap].copy(), subject[swap].copy()
    look = _place_viewers(cfg, frame, look, anchor, viewer_u)
    return PosePairs(subject, anchor, look, frame, np.zeros(n, np.int8), hard)


def _near_gap(rng: np.random.Generator, state: np.ndarray) -> np.ndarray:
    """Gap (m) between the boxes: near (< NEAR_DISTANCE, denser toward the threshold and at contact),
    just beyond it (a hard negative), or free (anything from touching to far).

    Shapes: state (n,) in {1 near, -1 just not near, 0 free} -> (n,)
    """
    n = len(state)
    near = NEAR_DISTANCE * np.sqrt(rng.random(n)) * 0.999
    near[rng.random(n) < 0.2] = 0.0
    beyond = NEAR_DISTANCE + rng.uniform(0.002, 0.25, n)
    far = np.exp(rng.uniform(np.log(NEAR_DISTANCE), np.log(3.0), n))  # near gaps come from the uniform share
    free = np.where(rng.random(n) < 0.2, rng.uniform(0, 2 * NEAR_DISTANCE, n), far)
    return np.select([state == 1, state == -1], [near, beyond], free)


def _horizontal(cfg, rng, targets, violated, sx, sy, ax, ay, hs, ha, za):
    """Directional and "near" combinations: the subject beside the anchor, at an overlapping height."""
    n = len(targets)
    state = np.zeros((n, 2), dtype=np.int64)  # per axis (x, y): -1 left/front, +1 right/behind, 0 neither
    inside = np.zeros((n, 2), dtype=bool)  # hard negative: centre just inside the anchor's extent
    near_state = np.zeros(n, dtype=np.int64)
    for i, (target, v) in enumerate(zip(targets, violated)):
        for rel in target:
            if rel in DIRECTIONS:
                axis, sign = DIRECTIONS[rel]
                state[i, axis] = sign
                if v == rel:
                    if rng.random() < 0.4:
                        state[i, axis] = -sign  # left front vs right front, left front vs left back
                    else:
                        inside[i, axis] = True
        if "near" in target:
            near_state[i] = -1 if v == "near" else 1
    # axes the combination leaves free get a random state; "near" alone needs one direction
    free = (state == 0) & ~inside
    state[free] = rng.choice([-1, 1, 0], size=int(free.sum()), p=[0.3, 0.3, 0.4])
    active = (state != 0) & ~inside
    lonely = ~active.any(axis=1) & ~inside.any(axis=1) & (near_state != 0)
    axis = rng.integers(0, 2, n)
    state[lonely, axis[lonely]] = rng.choice([-1, 1], size=int(lonely.sum()))
    active = (state != 0) & ~inside

    gap = _near_gap(rng, near_state)
    angle = rng.uniform(0, np.pi / 2, n)
    both = active.all(axis=1)
    gx = np.where(both, gap * np.cos(angle), np.where(active[:, 0], gap, 0.0))
    gy = np.where(both, gap * np.sin(angle), np.where(active[:, 1], gap, 0.0))

    offset = np.zeros((n, 2))
    for k, (s, a, g) in enumerate(((sx, ax, gx), (sy, ay, gy))):
        # margin of the directional rule = subject half extent + gap; at zero gap the boxes straddle
        margin = np.where(g > 0, s + g, rng.uniform(0, 1, n) * np.maximum(s, 1e-3))
        placed = state[:, k] * (a + margin)
        within = rng.uniform(-1, 1, n) * a
        just_inside = state[:, k] * (a - rng.uniform(0, 1, n) * np.minimum(0.15, a))
        offset[:, k] = np.select([inside[:, k], active[:, k]], [just_inside, placed], within)
    # heights overlap (so the gap is the horizontal one), except some free pairs at any height
    same_floor = za + rng.uniform(-0.05, 0.05, n)
    overlapping = rng.uniform(za - hs, za + ha + 1e-9)
    zs = np.where(rng.random(n) < 0.6, same_floor, overlapping)
    anywhere = (near_state == 0) & (rng.random(n) < 0.25)
    zs[anywhere] = za[anywhere] + rng.uniform(-1.0, 1.5, int(anywhere.sum()))
    return offset, zs, np.zeros(n, dtype=bool)


def _support(rng, name, violated, sx, sy, ax, ay, hs, ha, za):
    """ "on" (resting on the anchor's top over its footprint) and "in" (centre inside, smaller), with hard negatives."""
    n = len(violated)
    offset = np.stack([rng.uniform(-0.95, 0.95, n) * ax, rng.uniform(-0.95, 0.95, n) * ay], axis=1)
    top = za + ha
    if name == "on":
        zs = top + rng.uniform(-0.9, 0.9, n) * SUPPORT_TOLERANCE
    else:
        zs = za + rng.uniform(0.05, 0.95, n) * ha - hs / 2
    swap = np.zeros(n, dtype=bool)
    hard = np.flatnonzero(violated == name)
    mode = rng.random(len(hard))
    for j, i in enumerate(hard):
        side = rng.integers(0, 2)
        sign = rng.choice([-1, 1])
        half = (ax[i], ay[i])[side]
        if name == "on":
            if mode[j] < 0.3:  # hovering above the top: above, not on
                zs[i] = top[i] + SUPPORT_TOLERANCE + rng.uniform(0.01, 0.35)
            elif mode[j] < 0.45:  # sunk below the top (e.g. inside a shelf)
                zs[i] = top[i] - SUPPORT_TOLERANCE - rng.uniform(0.01, 0.35)
            elif mode[j] < 0.75:  # at the right height, centre just off the footprint
                offset[i, side] = sign * (half + rng.uniform(0.0, 0.15))
            else:  # on vs under: the same pair, roles swapped
                swap[i] = True
        else:
            if mode[j] < 0.35:  # in vs on: resting on top of the container
                zs[i] = top[i] + rng.uniform(-0.9, 0.9) * SUPPORT_TOLERANCE
            elif mode[j] < 0.7:  # centre just outside one face
                offset[i, side] = sign * (half + rng.uniform(0.0, 0.15))
            else:  # the container is not in what it contains
                swap[i] = True
    return offset, zs, swap


def _vertical(rng, name, targets, violated, sx, sy, ax, ay, hs, ha, za):
    """ "above" / "under" (optionally near): footprints overlap, one box higher. "under" is built as
    "the anchor above the subject" and swapped, so the upper box is always drawn from real upper boxes."""
    n = len(targets)
    # footprints overlap: the centre offset is within the sum of half extents on both axes
    offset = np.stack([rng.uniform(-0.95, 0.95, n) * (ax + sx), rng.uniform(-0.95, 0.95, n) * (ay + sy)], axis=1)
    near_state = np.array([(-1 if v == "near" else 1) if "near" in t else 0 for t, v in zip(targets, violated)])
    # vertical gap between the upper box's bottom and the lower one's top
    close = rng.uniform(-0.9 * SUPPORT_TOLERANCE, NEAR_DISTANCE * 0.999, n)
    beyond = NEAR_DISTANCE + rng.uniform(0.002, 0.25, n)
    free = np.where(rng.random(n) < 0.25, rng.uniform(SUPPORT_TOLERANCE, 0.5, n), rng.uniform(0.3, 2.0, n))
    gap = np.select([near_state == 1, near_state == -1], [close, beyond], free)
    zs = za + ha + gap  # the subject is the upper box; swapped below for "under"
    swap = np.full(n, name == "under")
    hard = np.flatnonzero(violated == name)
    mode = rng.random(len(hard))
    for j, i in enumerate(hard):
        if mode[j] < 0.4:  # above vs under
            swap[i] = not swap[i]
        elif mode[j] < 0.8:  # footprints just apart
            side = rng.integers(0, 2)
            offset[i, side] = rng.choice([-1, 1]) * (
                (ax[i], ay[i])[side] + (sx[i], sy[i])[side] + rng.uniform(0.001, 0.15)
            )
        else:  # too low: side by side at overlapping heights
            zs[i] = za[i] + ha[i] - SUPPORT_TOLERANCE - rng.uniform(0.01, 0.3)
    return offset, zs, swap


def _furniture_sizes(rng: np.random.Generator, name: str, hard: np.ndarray, real: np.ndarray):
    """(subject, anchor) extents for "under a table's top" and "on a shelf", with ScanNet's proportions.

    "under_top": a table or desk (0.4 m to ``TABLE_MAX_HEIGHT`` high; a share of hard negatives
    taller, as a cabinet) and a real object's footprint below its top (some reaching it);
    "on_shelf": a bookcase or shelf box (0.3-0.7 m deep, 0.6-2.4 m high) and a small object that
    fits in its upper part.
    Shapes: hard (n,) bool, real (n, 3) real extents -> (n, 3), (n, 3)
    """
    n = len(hard)
    mode = rng.random(n)
    if name == "under_top":
        anchor = np.stack(
            [rng.uniform(0.6, 2.4, n), rng.uniform(0.45, 1.3, n), rng.uniform(0.4, TABLE_MAX_HEIGHT, n)], 1
        )
        too_tall = hard & (mode < 0.25)
        anchor[too_tall, 2] = rng.uniform(TABLE_MAX_HEIGHT + 0.01, 2.2, int(too_tall.sum()))
        room = anchor[:, 2] - UNDER_CLEARANCE
        height = np.minimum(real[:, 2], room * rng.uniform(0.3, 0.98, n))
        reaching = hard & (mode >= 0.25) & (mode < 0.5)  # a pushed-in chair reaches the table's top
        height[reaching] = room[reaching] + rng.uniform(0.01, 0.3, int(reaching.sum()))
    else:
        anchor = np.stack([rng.uniform(0.5, 2.5, n), rng.uniform(0.25, 0.7, n), rng.uniform(0.6, 2.4, n)], 1)
        height = np.minimum(real[:, 2], rng.uniform(0.05, 0.45, n))
        height = np.minimum(height, anchor[:, 2] * (1 - SHELF_UPPER_SHARE) - 0.02)
    footprint = np.minimum(real[:, :2], 0.9 * anchor[:, :2])
    subject = np.concatenate([footprint, np.maximum(height, 0.02)[:, None]], axis=1)
    return subject, anchor


def _furniture(rng, name, hard, sx, sy, ax, ay, hs, ha, za):
    """ "under_top": the subject on the anchor's floor inside its footprint; "on_shelf": on an upper
    shelf of the anchor's box. Hard negatives: the centre just off the footprint (beside the table or
    bookcase), or (on_shelf) on a shelf in the lower part of the box or sticking out of its top."""
    n = len(hard)
    offset = np.stack([rng.uniform(-0.9, 0.9, n) * ax, rng.uniform(-0.9, 0.9, n) * ay], axis=1)
    if name == "under_top":
        zs = za + rng.uniform(-0.9, 0.9, n) * FLOOR_TOLERANCE
    else:
        floor = np.maximum(FLOOR_TOLERANCE, SHELF_UPPER_SHARE * ha)
        zs = za + floor + rng.uniform(0.01, 1.0, n) * np.maximum(ha - floor - hs, 0.0)
    mode = rng.random(n)
    beside = hard & (mode < 0.5)
    side = rng.integers(0, 2, n)
    sign = rng.choice([-1.0, 1.0], n)
    half = np.where(side == 0, ax, ay)
    rows = np.flatnonzero(beside)
    offset[rows, side[rows]] = sign[rows] * (half[rows] + rng.uniform(0.0, 0.4, len(rows)))
    if name == "on_shelf":
        low = hard & (mode >= 0.5) & (mode < 0.75)
        zs[low] = za[low] + rng.uniform(0.0, 0.98, int(low.sum())) * SHELF_UPPER_SHARE * ha[low]
        out = hard & (mode >= 0.75)
        zs[out] = za[out] + ha[out] - hs[out] + SUPPORT_TOLERANCE + rng.uniform(0.01, 0.25, int(out.sum()))
    return offset, zs, np.zeros(n, dtype=bool)


def _wall_sizes(rng: np.random.Generator, n: int) -> np.ndarray:
    """Extents of wall boxes as ScanNet has them: 0.5-5 m long, 0.05-0.35 m thick, 0.9-2.8 m high. Shapes: (n, 3)"""
    long, thin = rng.uniform(0.5, 5.0, n), rng.uniform(0.05, 0.35, n)
    along_x = rng.random(n) < 0.5
    return np.stack([np.where(along_x, long, thin), np.where(along_x, thin, long), rng.uniform(0.9, 2.8, n)], 1)


def _against(rng, hard, sx, sy, ax, ay, hs, ha, za):
    """The subject touching the anchor along one axis (a small gap, or overlapping a thick wall box
    with its centre still outside), sharing the narrower side along the other, at overlapping heights.
    Hard negatives: a gap just beyond ``AGAINST_GAP``, corners only, or heights apart."""
    n = len(hard)
    axis = rng.integers(0, 2, n)
    sign = rng.choice([-1.0, 1.0], n)
    s_along, a_along = np.where(axis == 0, sx, sy), np.where(axis == 0, ax, ay)
    s_across, a_across = np.where(axis == 0, sy, sx), np.where(axis == 0, ay, ax)
    gap = np.where(rng.random(n) < 0.3, 0.0, rng.uniform(-0.25, AGAINST_GAP * 0.95, n))
    gap = np.maximum(gap, -0.8 * s_along)  # the centre stays outside the anchor
    across = rng.uniform(-1.0, 1.0, n) * np.abs(a_across - s_across)
    zs = np.where(rng.random(n) < 0.6, za + rng.uniform(-0.05, 0.05, n), rng.uniform(za - hs * 0.8, za + ha * 0.8))
    mode = rng.random(n)
    apart = hard & (mode < 0.4)
    gap[apart] = AGAINST_GAP + rng.uniform(0.005, 0.3, int(apart.sum()))
    corner = hard & (mode >= 0.4) & (mode < 0.7)
    narrower = 2 * np.minimum(s_across, a_across)
    shared = rng.uniform(0.0, 0.95 * AGAINST_FACE_SHARE, n) * narrower
    across[corner] = (rng.choice([-1.0, 1.0], n) * (a_across + s_across - shared))[corner]
    high = hard & (mode >= 0.7)
    zs[high] = za[high] + ha[high] + rng.uniform(0.02, 0.5, int(high.sum()))
    along = sign * (a_along + s_along + gap)
    offset = np.where((axis == 0)[:, None], np.stack([along, across], 1), np.stack([across, along], 1))
    return offset, zs, np.zeros(n, dtype=bool)


# --------------------------------------------------------------------------- real and random pairs
def _real(cfg: PosePairConfig, rng: np.random.Generator, stats: BoxStats, n: int, frame_p: np.ndarray) -> PosePairs:
    pick = rng.integers(len(stats.pair_subject), size=n) if n else np.zeros(0, dtype=np.int64)
    subject, anchor = stats.pair_subject[pick].copy(), stats.pair_anchor[pick].copy()
    for boxes in (subject, anchor):  # collapse some boxes to zero extent about their centre
        c = centers(boxes)
        size = _degenerate(rng, boxes[:, 3:] - boxes[:, :3], cfg.degenerate_rate)
        boxes[:, :3], boxes[:, 3:] = c - size / 2, c + size / 2
    frame = rng.choice(3, size=n, p=frame_p).astype(np.int8)
    look, viewer_u = _frame_looks(rng, frame, stats.pair_facing[pick])
    look = _place_viewers(cfg, frame, look, anchor, viewer_u)
    return PosePairs(subject, anchor, look, frame, np.ones(n, np.int8), np.zeros(n, dtype=bool))


def _random(cfg: PosePairConfig, rng: np.random.Generator, stats: BoxStats, n: int, frame_p: np.ndarray) -> PosePairs:
    frame = rng.choice(3, size=n, p=frame_p).astype(np.int8)
    look, viewer_u = _frame_looks(rng, frame)
    s = _degenerate(rng, stats.sample_sizes(rng, n), cfg.degenerate_rate)
    a = _degenerate(rng, stats.sample_sizes(rng, n), cfg.degenerate_rate)
    origin = rng.uniform(-4.0, 4.0, (n, 2))
    za = np.where(rng.random(n) < 0.7, 0.0, rng.uniform(0.3, 1.5, n))
    zs = np.where(rng.random(n) < 0.5, za + rng.uniform(-0.05, 0.05, n), za + rng.uniform(-0.5, 2.0, n))
    offset = rng.uniform(-cfg.far, cfg.far, (n, 2))
    anchor = _world_boxes(origin, look, np.zeros((n, 2)), za, a)
    subject = _world_boxes(origin, look, offset, zs, s)
    look = _place_viewers(cfg, frame, look, anchor, viewer_u)
    return PosePairs(subject, anchor, look, frame, np.full(n, 2, np.int8), np.zeros(n, dtype=bool))


# --------------------------------------------------------------------------- files
def manifest(pairs: PosePairs, cfg: PosePairConfig, seed: int) -> dict[str, object]:
    return {
        "generator": GENERATOR,
        "version": DATA_SYNTH_VERSION,
        "seed": seed,
        "config": asdict(cfg),
        "rules": {
            "SUPPORT_TOLERANCE": SUPPORT_TOLERANCE,
            "NEAR_DISTANCE": NEAR_DISTANCE,
            "TABLE_MAX_HEIGHT": TABLE_MAX_HEIGHT,
            "UNDER_CLEARANCE": UNDER_CLEARANCE,
            "FLOOR_TOLERANCE": FLOOR_TOLERANCE,
            "SHELF_UPPER_SHARE": SHELF_UPPER_SHARE,
            "AGAINST_GAP": AGAINST_GAP,
            "AGAINST_FACE_SHARE": AGAINST_FACE_SHARE,
        },
        "frames": list(FRAMES),
        "sources": list(SOURCES),
        "counts": pairs.counts(),
    }


def write(pairs: PosePairs, out_dir: str | Path, cfg: PosePairConfig, seed: int) -> Path:
    """Write ``pairs.safetensors`` (float32 boxes, look; int8 frame, source, hard) and ``manifest.json``."""
    from safetensors.numpy import save_file

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    tensors = {
        "subject": pairs.subject.astype(np.float32),
        "anchor": pairs.anchor.astype(np.float32),
        "look": pairs.look.astype(np.float32),
        "frame": pairs.frame.astype(np.int8),
        "source": pairs.source.astype(np.int8),
        "hard": pairs.hard.astype(np.int8),
    }
    weights = folder / "pairs.safetensors"
    save_file(
        tensors, str(weights), metadata={"generator": GENERATOR, "version": DATA_SYNTH_VERSION, "seed": str(seed)}
    )
    stored = read_back(weights)  # the manifest describes what was stored (float32), not the float64 original
    doc = manifest(stored, cfg, seed)
    doc["sha256"] = hashlib.sha256(weights.read_bytes()).hexdigest()
    (folder / "manifest.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    return folder


def read_back(path: str | Path) -> PosePairs:
    from safetensors.numpy import load_file

    t = load_file(str(path))
    return PosePairs(
        t["subject"].astype(np.float64),
        t["anchor"].astype(np.float64),
        t["look"].astype(np.float64),
        t["frame"],
        t["source"],
        t["hard"].astype(bool),
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Write a set of SRP pose pairs with its manifest.")
    parser.add_argument("--out", required=True, help="output folder (pairs.safetensors + manifest.json)")
    parser.add_argument("--split", default="val", choices=("train", "val"), help="ScanNet split of the box shapes")
    parser.add_argument("--n", type=int, default=16_000, help="number of pairs")
    parser.add_argument("--seed", type=int, default=20_240)
    parser.add_argument("--data-root", default=None)
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    cfg = PosePairConfig(n_pairs=args.n, split=args.split, data_root=args.data_root)
    pairs = generate(cfg, np.random.default_rng(args.seed))
    folder = write(pairs, args.out, cfg, args.seed)
    log.info("wrote %d pairs to %s: %s", len(pairs), folder, pairs.counts())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
