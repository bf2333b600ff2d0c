"""Superlatives: relations that compare the candidates with each other.

"The chair closest to the door" is not a property of one chair: it ranks every chair
by its distance to the door. A superlative names a measure and a direction; the
grounding engine turns each candidate's measure into a likelihood relative to the best
candidate, ``exp(-(best - goodness) / scale)``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ovsg.graph.box import centers, largest_face, sizes
from ovsg.spatial.keywords import UnknownPhraseError
from ovsg.spatial.parts import part_distance, span_part
from ovsg.spatial.rules import proximity


@dataclass(frozen=True)
class Superlative:
    #: What is compared: distance to an anchor, or a property of the candidate itself.
    measure: str
    #: True when the largest measure wins ("farthest", "largest").
    maximise: bool
    #: How much worse than the best (in the measure's unit) costs a factor e.
    scale: float

    @property
    def anchored(self) -> bool:
        return self.measure == "distance"


_WORDS: dict[str, Superlative] = {}
for _words, _sup in [
    ("closest nearest closer nearer", Superlative("distance", False, 0.5)),
    ("farthest furthest farther further", Superlative("distance", True, 0.5)),
    ("largest biggest larger bigger", Superlative("log_size", True, 0.5)),
    ("smallest tiniest smaller", Superlative("log_size", False, 0.5)),
    ("tallest taller", Superlative("height", True, 0.2)),
    ("shortest shorter", Superlative("height", False, 0.2)),
    ("highest higher topmost uppermost", Superlative("z", True, 0.2)),
    ("lowest lower bottommost", Superlative("z", False, 0.2)),
    ("middle", Superlative("middle", True, 0.3)),
    ("longest longer widest wider", Superlative("length", True, 0.3)),
    ("leftmost", Superlative("x", False, 0.3)),
    ("rightmost", Superlative("x", True, 0.3)),
    ("frontmost", Superlative("y", False, 0.3)),
    ("backmost rearmost", Superlative("y", True, 0.3)),
]:
    for _w in _words.split():
        _WORDS[_w] = _sup


def measured_part(phrase: str) -> tuple[str, str | None]:
    """A superlative phrase without the part of its anchor it measures to, and that part's geometry
    (``ovsg.spatial.parts``): "closest to the corner of" -> ("closest to", "corner"); else (phrase, None)."""
    words = phrase.lower().split()
    if len(words) >= 4 and words[-3] == "the" and (part := span_part(words[-2:])):
        return " ".join(words[:-3]), part
    return phrase, None


@lru_cache(maxsize=1024)
def read_superlative(phrase: str) -> Superlative:
    """The superlative a phrase names ("closest to", "the farthest from", "largest", "closest to the corner of")."""
    found = {_WORDS[w] for w in re.findall(r"[a-z]+", measured_part(phrase)[0].lower()) if w in _WORDS}
    if len(found) != 1:
        problem = "names no superlative" if not found else "names several superlatives"
        raise UnknownPhraseError(f"the superlative {phrase!r} {problem}; known words: {', '.join(sorted(_WORDS))}")
    return found.pop()


def goodness(
    sup: Superlative,
    subject: np.ndarray,
    anchor: np.ndarray | None = None,
    look: np.ndarray | None = None,
    part: str | None = None,
) -> np.ndarray:
    """How well each subject satisfies the superlative (larger is better).

    ``look`` (a viewer's look direction) puts leftmost/rightmost/frontmost/backmost in the
    viewer's frame: x to their right, y away from them; without it they are world x and y.
    ``part`` measures an anchored superlative to that part of the anchor's footprint
    (``measured_part``: "closest to the corner of the room") instead of to the anchor.

    Shapes:
        subject: (M, 6), anchor: (M, 6) for anchored superlatives, look: (2,) unit -> (M,)
    """
    if sup.anchored:
        if anchor is None:
            raise ValueError("this superlative compares distances to an anchor, but none was given")
        value = part_distance(part, subject, anchor) if part else proximity(subject, anchor)
    elif sup.measure == "log_size":
        value = np.log(largest_face(subject)) / 2.0  # in log metres, as the other measures
    elif sup.measure == "height":
        value = sizes(subject)[:, 2]
    elif sup.measure == "length":  # the longer side of the footprint
        value = np.max(sizes(subject)[:, :2], axis=1)
    elif sup.measure == "middle" and look is not None:  # nearest the middle of the compared row, left to right
        x = centers(subject)[:, :2] @ np.array([look[1], -look[0]])
        value = -np.abs(x - np.median(x))
    elif sup.measure == "middle":  # no viewer: nearest the middle of the group on the floor, whichever way it runs
        xy = centers(subject)[:, :2]
        value = -np.linalg.norm(xy - np.median(xy, axis=0), axis=1)
    elif look is not None and sup.measure in ("x", "y"):
        right = np.array([look[1], -look[0]])
        value = centers(subject)[:, :2] @ (right if sup.measure == "x" else np.asarray(look))
    else:
        value = centers(subject)[:, "xyz".index(sup.measure)]
    return value if sup.maximise else -value
