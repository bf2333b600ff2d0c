"""One spelling per abstract relation, shared by scene graphs and queries.

A user writes "Zoro likes the mug" in a scene and asks for "the mug Zoro liked"; word
vectors of "likes" and "liked" differ more than those of "like" and "own" (GloVe 6B 50d:
cos(like, own) = 0.80, cos(own, owns) = 0.42). Both sides are therefore reduced to the
base form of the verb before encoding; words outside this table pass through unchanged.
"""

from __future__ import annotations

import re
from functools import lru_cache

#: Abstract verbs (base form) and their inflections.
INFLECTIONS = {
    "like": "likes liked liking",
    "love": "loves loved loving",
    "dislike": "dislikes disliked disliking",
    "hate": "hates hated hating",
    "own": "owns owned owning",
    "prefer": "prefers preferred preferring",
    "use": "uses used using",
    "neutral": "",
}
BASE_FORMS = {form: base for base, forms in INFLECTIONS.items() for form in [base, *forms.split()]}
#: Words that carry no meaning of their own in a stated relation ("is neutral to", "does like").
_FILLER = {"is", "are", "am", "was", "were", "be", "been", "does", "do", "did", "to", "towards", "toward", "about"}
_WORD = re.compile(r"[a-z']+")


@lru_cache(maxsize=4096)
def canonical_predicate(text: str) -> str:
    """ "Likes" -> "like", "is neutral to" -> "neutral", "really likes" -> "really like"."""
    words = [w for w in _WORD.findall(text.lower()) if w not in _FILLER]
    return " ".join(BASE_FORMS.get(w, w) for w in words) or text.strip().lower()
