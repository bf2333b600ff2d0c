"""Reference frames for spatial language: world axes, an anchor's own facing frame, a viewer's frame.

A frame is given by a *look* direction in the xy plane: the direction a speaker
looks. Boxes are re-expressed with x to the speaker's right, y away from the
speaker (so "in front of" means smaller y) and z up. The world frame looks along +y.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ovsg.graph.box import centers, sizes

FrameName = Literal["world", "anchor", "room"]
#: The frames a query without a viewpoint may be read in (``GroundingConfig.frame``).
FRAMES: tuple[FrameName, ...] = ("world", "anchor", "room")
WORLD_LOOK = np.array([0.0, 1.0])


def look_for_anchor(anchor_facing: np.ndarray) -> np.ndarray:
    """Look directions for the anchor's own frame: a speaker facing the anchor's front.

    The speaker looks against the anchor's facing direction; anchors with unknown
    facing (NaN) fall back to the world frame.

    Shapes:
        anchor_facing: (M, 2) unit or NaN -> (M, 2) unit.
    """
    look = -np.asarray(anchor_facing, dtype=np.float64)
    unknown = ~np.all(np.isfinite(look), axis=1)
    look[unknown] = WORLD_LOOK
    return look


def look_for_anchor_or_viewer(anchor_facing: np.ndarray, viewer_xy: np.ndarray, anchor_xy: np.ndarray) -> np.ndarray:
    """The anchor's own frame where its facing is known, else a viewer at ``viewer_xy`` looking at it.

    Shapes:
        anchor_facing: (M, 2) unit or NaN, viewer_xy: (2,), anchor_xy: (M, 2) -> (M, 2) unit.
    """
    known = np.all(np.isfinite(anchor_facing), axis=1)[:, None]
    return np.where(known, look_for_anchor(anchor_facing), look_for_viewer(viewer_xy, anchor_xy))


def look_for_viewer(viewer_xy: np.ndarray, target_xy: np.ndarray) -> np.ndarray:
    """Look directions of a viewer at ``viewer_xy`` looking at ``target_xy``.

    Shapes:
        viewer_xy: (2,) or (M, 2), target_xy: (M, 2) -> (M, 2) unit.
    """
    d = np.asarray(target_xy, dtype=np.float64) - np.asarray(viewer_xy, dtype=np.float64)
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    return np.where(norm > 1e-9, d / np.maximum(norm, 1e-9), WORLD_LOOK)


#: Below this |cos 2θ| an axis-aligned box cannot tell its own depth from its width (θ near 45°).
MIN_RECOVERY_CONDITION = 0.5


def own_footprint(boxes: np.ndarray, facing: np.ndarray) -> np.ndarray:
    """Depth (along the facing) and width of objects whose axis-aligned box hides a known rotation.

    An object of depth a and width b turned by θ has the axis-aligned footprint
    W = a|cos θ| + b|sin θ|, D = a|sin θ| + b|cos θ|; this solves for (a, b). Where the
    facing is unknown or θ is near 45° (ill-conditioned), NaN is returned.

    Shapes:
        boxes: (M, 6), facing: (M, 2) unit or NaN -> (M, 2) [depth, width]
    """
    s = sizes(boxes)
    c, n = np.abs(facing[:, 0]), np.abs(facing[:, 1])
    det = c**2 - n**2
    ok = np.isfinite(det) & (np.abs(det) >= MIN_RECOVERY_CONDITION)
    safe = np.where(ok, det, 1.0)
    depth = (c * s[:, 0] - n * s[:, 1]) / safe
    width = (c * s[:, 1] - n * s[:, 0]) / safe
    out = np.stack([depth, width], axis=1)
    out[~ok] = np.nan
    return np.maximum(out, 1e-3)


def to_frame(boxes: np.ndarray, look: np.ndarray, origin: np.ndarray, facing: np.ndarray | None = None) -> np.ndarray:
    """Express boxes in a frame: x to the speaker's right, y along ``look``, z up; about ``origin``.

    The result is the axis-aligned box, in the new frame, around each footprint. Where a box's
    own facing is known (and its footprint recoverable, see ``own_footprint``) its true
    footprint is turned into the frame; otherwise its world axis-aligned footprint is.

    Shapes:
        boxes: (M, 6), look: (M, 2) unit, origin: (M, 2), facing: (M, 2) unit or NaN -> (M, 6).
    """
    right = np.stack([look[:, 1], -look[:, 0]], axis=1)  # (M, 2): look turned clockwise
    c = centers(boxes)
    s = sizes(boxes)
    rel = c[:, :2] - origin
    cx = np.einsum("md,md->m", rel, right)
    cy = np.einsum("md,md->m", rel, look)
    # extent of the world-axis-aligned footprint along the new axes
    ex = np.abs(right[:, 0]) * s[:, 0] + np.abs(right[:, 1]) * s[:, 1]
    ey = np.abs(look[:, 0]) * s[:, 0] + np.abs(look[:, 1]) * s[:, 1]
    if facing is not None:
        own = own_footprint(boxes, facing)  # (M, 2) depth, width
        known = np.all(np.isfinite(own), axis=1)
        if np.any(known):
            u = facing[known]
            v = np.stack([-u[:, 1], u[:, 0]], axis=1)
            depth, width = own[known, 0], own[known, 1]
            r, lk = right[known], look[known]
            ex[known] = depth * np.abs(np.einsum("md,md->m", u, r)) + width * np.abs(np.einsum("md,md->m", v, r))
            ey[known] = depth * np.abs(np.einsum("md,md->m", u, lk)) + width * np.abs(np.einsum("md,md->m", v, lk))
    lo = np.stack([cx - ex / 2, cy - ey / 2, boxes[:, 2]], axis=1)
    hi = np.stack([cx + ex / 2, cy + ey / 2, boxes[:, 5]], axis=1)
    return np.concatenate([lo, hi], axis=1)
