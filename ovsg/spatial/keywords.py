"""Read the base relations a spatial phrase asserts from its words (for the geometric-rule scorer).

The SRP learns free wording from data; the rule scorer needs a fixed reading of
the phrase. Direction words win over the prepositions they travel with: "on the
left side of" is *left*, "in front of" is *front*, "at the back of" is *behind*.
"""

from __future__ import annotations

import re
from functools import lru_cache

#: Words that name a direction, mapped to the base relation.
DIRECTION_WORDS = {
    "left": "left",
    "leftmost": "left",
    "right": "right",
    "rightmost": "right",
    "front": "front",
    "before": "front",
    "behind": "behind",
    "back": "behind",
    "rear": "behind",
    "beyond": "behind",
    "ahead": "front",
}
#: Words that name a vertical or containment relation.
VERTICAL_WORDS = {
    "above": "above",
    "over": "above",
    "higher": "above",
    "under": "under",
    "underneath": "under",
    "beneath": "under",
    "below": "under",
    "lower": "under",
    "on": "on",
    "onto": "on",
    "atop": "on",
    "upon": "on",
    "top": "on",
    "supported": "on",
    "resting": "on",
    "in": "in",
    "inside": "in",
    "within": "in",
    "into": "in",
    "contained": "in",
}
NEAR_WORDS = {
    "near",
    "next",
    "beside",
    "besides",
    "close",
    "closer",
    "by",
    "around",
    "nearby",
    "adjacent",
    "alongside",
    "neighbouring",
    "neighboring",
    "vicinity",
    "proximity",
}
#: Words that carry no relation of their own.
FILLER = {
    "of",
    "the",
    "a",
    "an",
    "to",
    "at",
    "is",
    "are",
    "it",
    "its",
    "side",
    "corner",
    "part",
    "hand",
    "located",
    "placed",
    "situated",
    "sitting",
    "standing",
    "lying",
    "positioned",
    "just",
    "directly",
    "and",
    "slightly",
    "somewhere",
    "area",
    "end",
    "edge",
    "region",
    "from",
    "with",
    "that",
    "which",
    "sits",
    "stands",
    "lies",
    "found",
    "kept",
    "put",
    "set",
    "far",
    "most",
    "very",
    "also",
    "little",
    "bit",
    "hanging",
    "immediately",
    "off",
    "toward",
    "towards",
    "facing",
    "way",
}
_WORD = re.compile(r"[a-z]+")


class UnknownPhraseError(ValueError):
    """A phrase the geometric-rule scorer has no reading for."""


@lru_cache(maxsize=4096)
def base_relations_of(phrase: str) -> tuple[str, ...]:
    """The base relations a phrase asserts, sorted; e.g. "at the left front corner of" -> (front, left)."""
    words = _WORD.findall(phrase.lower())
    direction = {DIRECTION_WORDS[w] for w in words if w in DIRECTION_WORDS}
    if "on" in words and "top" in words:
        vertical = {"on"}
    else:
        vertical = {VERTICAL_WORDS[w] for w in words if w in VERTICAL_WORDS}
    if direction:
        # "on the left of", "in front of", "at the back of": the preposition only carries the direction
        vertical -= {"on", "in"}
    if any(w in NEAR_WORDS for w in words):
        vertical -= {"in"}  # "in the vicinity of", "in proximity to"
    near = {"near"} if any(w in NEAR_WORDS for w in words) and not (direction or vertical) else set()
    found = direction | vertical | near
    unknown = [
        w
        for w in words
        if w not in DIRECTION_WORDS and w not in VERTICAL_WORDS and w not in NEAR_WORDS and w not in FILLER
    ]
    if not found or unknown:
        what = f"the word(s) {', '.join(repr(w) for w in unknown)}" if unknown else "no relation word"
        raise UnknownPhraseError(
            f"the geometric-rule scorer cannot read the spatial phrase {phrase!r} ({what}); it knows "
            f"left/right/front/behind, on/in/above/under and near; use the SRP scorer for free wording"
        )
    if {"left", "right"} <= found or {"front", "behind"} <= found or {"above", "under"} <= found:
        raise UnknownPhraseError(f"the spatial phrase {phrase!r} asserts opposite directions")
    return tuple(sorted(found))
