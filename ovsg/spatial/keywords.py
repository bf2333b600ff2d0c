"""Read the base relations a spatial phrase asserts from its words (for the geometric-rule scorer).

The SRP learns free wording from data; the rule scorer needs a fixed reading of
the phrase. Direction words win over the prepositions they travel with: "on the
left side of" is *left*, "in front of" is *front*, "at the back of" is *behind*.
The word tables are data: ``ovsg/data/spatial_keywords.json``.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Literal

from ovsg.word_tables import WordTables

_TABLES = WordTables.packaged("spatial_keywords")
#: Words that name a direction, mapped to the base relation.
DIRECTION_WORDS: dict[str, str] = _TABLES.take(
    "direction_words", dict[str, Literal["left", "right", "front", "behind"]]
)
#: Words that name a vertical or containment relation.
VERTICAL_WORDS: dict[str, str] = _TABLES.take("vertical_words", dict[str, Literal["above", "under", "on", "in"]])
#: Words that name contact ("against the wall").
CONTACT_WORDS: dict[str, str] = _TABLES.take("contact_words", dict[str, Literal["against"]])
#: Words that name nearness.
NEAR_WORDS = set(_TABLES.take("near_words", list[str]))
#: Words that carry no relation of their own.
FILLER = set(_TABLES.take("filler", list[str]))
_TABLES.close()
#: Every word that names a relation (direction, vertical or containment, nearness).
RELATION_WORDS = frozenset(DIRECTION_WORDS) | frozenset(VERTICAL_WORDS) | frozenset(NEAR_WORDS)
_WORD = re.compile(r"[a-z]+")


def phrase_words(phrase: str) -> list[str]:
    """The words of a spatial phrase, lower case (what both spatial scorers read)."""
    return _WORD.findall(phrase.lower())


class UnknownPhraseError(ValueError):
    """A phrase the geometric-rule scorer has no reading for."""


@lru_cache(maxsize=4096)
def base_relations_of(phrase: str) -> tuple[str, ...]:
    """The base relations a phrase asserts, sorted; e.g. "at the left front corner of" -> (front, left)."""
    words = phrase_words(phrase)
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
    contact = {CONTACT_WORDS[w] for w in words if w in CONTACT_WORDS}
    near = {"near"} if any(w in NEAR_WORDS for w in words) and not (direction or vertical or contact) else set()
    found = direction | vertical | near | contact
    unknown = [
        w
        for w in words
        if w not in DIRECTION_WORDS
        and w not in VERTICAL_WORDS
        and w not in CONTACT_WORDS
        and w not in NEAR_WORDS
        and w not in FILLER
    ]
    if not found or unknown:
        what = f"the word(s) {', '.join(repr(w) for w in unknown)}" if unknown else "no relation word"
        raise UnknownPhraseError(
            f"the geometric-rule scorer cannot read the spatial phrase {phrase!r} ({what}); it knows "
            f"left/right/front/behind, on/in/above/under, against and near; use the SRP scorer for free wording"
        )
    if {"left", "right"} <= found or {"front", "behind"} <= found or {"above", "under"} <= found:
        raise UnknownPhraseError(f"the spatial phrase {phrase!r} asserts opposite directions")
    return tuple(sorted(found))
