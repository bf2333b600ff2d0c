"""Abstract predicates by meaning and polarity: opposites far apart, synonyms close.

Word vectors place opposite predicates near each other (GloVe 6B 50d: cos(like, dislike) =
0.75), so "the cup Zoro likes" would rank the cup Zoro dislikes a close second. Predicates
named in ``ovsg/data/predicate_meanings.json`` carry a meaning class instead: within a class
they are synonyms, classes listed as opposites are opposite polarities, and other classes are
unrelated. A predicate the table does not know keeps its word-vector distance.
"""

from __future__ import annotations

import re
from functools import lru_cache

import numpy as np

from ovsg.graph.predicates import canonical_predicate
from ovsg.word_tables import WordTables

#: Edge distance of two synonyms (at most; closer word vectors keep their distance) ...
SYNONYM_DISTANCE = 0.05
#: ... of two unrelated meaning classes (at least: 1 - dot of orthogonal vectors) ...
UNRELATED_DISTANCE = 1.0
#: ... and of opposite polarities: exp(-10 / sigma_e) = 0.007 at the default sigma_e = 2.
OPPOSITE_DISTANCE = 10.0

_TABLES = WordTables.packaged("predicate_meanings")
_CLASSES: dict[str, list[str]] = _TABLES.take("classes", dict[str, list[str]])
_OPPOSITES: list[list[str]] = _TABLES.take("opposites", list[list[str]])
_TABLES.close()
_CLASS_OF = {canonical_predicate(phrase): name for name, phrases in _CLASSES.items() for phrase in phrases}
_OPPOSITE_PAIRS = {frozenset(pair) for pair in _OPPOSITES}
for _pair in _OPPOSITE_PAIRS:
    if len(_pair) != 2 or not _pair <= set(_CLASSES):
        raise ValueError(f"predicate_meanings.json: opposites {sorted(_pair)} must name two classes")
_LONGEST_FIRST = sorted(_CLASS_OF, key=lambda p: -len(p.split()))


@lru_cache(maxsize=4096)
def meaning_class(predicate: str) -> str | None:
    """The meaning class of a predicate ("really likes" -> "fond"), None when the table has none.

    The whole canonical phrase is looked up first, then the longest known phrase inside it, so
    that adverbs ("really", "kind of") do not hide the verb.
    """
    text = canonical_predicate(predicate)
    if text in _CLASS_OF:
        return _CLASS_OF[text]
    for phrase in _LONGEST_FIRST:
        if re.search(rf"(?<![a-z']){re.escape(phrase)}(?![a-z'])", text):
            return _CLASS_OF[phrase]
    return None


def adjust_predicate_distances(query: str, scene_predicates: list[str], distances: np.ndarray) -> np.ndarray:
    """Word-vector distances ``1 - dot`` of one query predicate to scene predicates, read by meaning.

    Shapes: scene_predicates (P,), distances (P,) -> (P,).
    """
    mine = meaning_class(query)
    if mine is None:
        return distances
    out = np.array(distances, dtype=np.float64, copy=True)
    for i, predicate in enumerate(scene_predicates):
        theirs = meaning_class(predicate)
        if theirs is None:
            continue
        if theirs == mine:
            out[i] = min(out[i], SYNONYM_DISTANCE)
        elif frozenset((mine, theirs)) in _OPPOSITE_PAIRS:
            out[i] = OPPOSITE_DISTANCE
        else:
            out[i] = max(out[i], UNRELATED_DISTANCE)
    return out
