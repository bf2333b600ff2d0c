"""Parts of an entity that people place things at: "in the corner of the room", "on the side of the tub".

Scene graphs hold whole entities only (no box is called "corner"), so a relation to a part is
read from the whole's box: how far the subject's footprint centre lies from the nearest such
part of the whole's footprint, in metres. Each part word names one geometry:

- corner: the nearest of the four footprint corners;
- side (edge): the nearest of the four footprint sides;
- end: the nearer of the two short sides (the ends of the long axis);
- middle (centre): the footprint's centre.

A subject outside the whole's footprint also pays its distance to the footprint, so "the chair
in the corner of the kitchen" prefers chairs in the kitchen to chairs beyond its corners.
"""

from __future__ import annotations

import numpy as np

#: Part words (singular and plural, British and American) and the geometry each names.
PART_WORDS = {
    "corner": "corner",
    "corners": "corner",
    "side": "side",
    "sides": "side",
    "edge": "side",
    "edges": "side",
    "end": "end",
    "ends": "end",
    "middle": "middle",
    "center": "middle",
    "centre": "middle",
}


def part_word(name: str) -> str | None:
    """The geometry a query name's head word names ("far corner" -> "corner"), else None."""
    words = name.lower().split()
    return PART_WORDS.get(words[-1]) if words else None


def part_distance(part: str, subject: np.ndarray, whole: np.ndarray) -> np.ndarray:
    """Metres from each subject's footprint centre to the nearest ``part`` of its whole's footprint.

    Shapes: subject (M, 6), whole (M, 6) -> (M,).
    """
    if part not in set(PART_WORDS.values()):
        raise ValueError(f"unknown part {part!r}; the parts are: {', '.join(sorted(set(PART_WORDS.values())))}")
    p = (subject[:, :2] + subject[:, 3:5]) / 2  # (M, 2) footprint centres
    lo, hi = whole[:, :2], whole[:, 3:5]
    outside = np.linalg.norm(np.maximum(0.0, np.maximum(lo - p, p - hi)), axis=1)
    q = np.clip(p, lo, hi)  # the nearest point of the footprint
    if part == "middle":
        return np.linalg.norm(p - (lo + hi) / 2, axis=1)
    if part == "corner":
        corner = np.where(q - lo < hi - q, lo, hi)  # per axis, the nearer bound
        return np.linalg.norm(q - corner, axis=1) + outside
    to_bound = np.minimum(q - lo, hi - q)  # (M, 2) distance to the nearer side along each axis
    if part == "side":
        return to_bound.min(axis=1) + outside
    long_axis = np.argmax(hi - lo, axis=1)  # the ends cut the long axis
    return to_bound[np.arange(len(p)), long_axis] + outside


#: Part words a relation's phrase may end in ("at the head of the table"), with the part each names.
PHRASE_PARTS = {**PART_WORDS, "head": "end", "foot": "end"}
#: Words that make a phrase's part a direction or a distance ("the left side of", "the far end of").
_NOT_A_PART = frozenset(
    {"left", "right", "front", "back", "top", "bottom", "upper", "lower", "far", "other", "opposite", "same"}
)
#: Words a phrase that places a subject at a part opens with ("at", "in the corner of", "above the middle
#: of": parts are of the footprint); others relate it to the part in their own way ("across from the foot of").
_AT_WORDS = frozenset({"at", "on", "in", "into", "by", "near", "next", "above", "over", "under", "underneath", "below"})


def phrase_part(phrase: str) -> str | None:
    """The part a relation phrase puts its subject at ("at the corner of" -> "corner"), else None.

    Only a phrase that places ("at", "in", "on", ...) and ends in "<part> of", with no direction in
    it: "on the left side of the bed" is a side picked by direction, read by the spatial scorer.
    """
    words = phrase.lower().split()
    return span_part(words) if len(words) >= 3 and words[0] in _AT_WORDS else None


def span_part(words: list[str]) -> str | None:
    """The part a span ending in "<part> of" names ("the corner of" -> "corner"), or None, also where a
    direction or a distance picks the part ("the far side of", "the left end of")."""
    if len(words) < 2 or words[-1] != "of" or _NOT_A_PART & set(words):
        return None
    return PHRASE_PARTS.get(words[-2])
