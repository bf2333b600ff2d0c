"""Misspelt words read as the scene's own names: "chiar" is the chair when the room has one.

People type fast ("the chiar by the dsk", "teh lamp"); a word that is no English word and lies one
edit (or, in a long word, two) from exactly one word of the scene's names is read as that word.
Only unknown words are touched, so an English word is never "corrected" into another one.
"""

from __future__ import annotations

from collections.abc import Iterable


def edit_distance(a: str, b: str, limit: int) -> int:
    """Optimal-string-alignment distance (insert, delete, substitute, swap neighbours), capped at ``limit + 1``."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    previous2: list[int] = []
    previous = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        row = [i] + [0] * len(b)
        for j in range(1, len(b) + 1):
            cost = a[i - 1] != b[j - 1]
            row[j] = min(previous[j] + 1, row[j - 1] + 1, previous[j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                row[j] = min(row[j], previous2[j - 2] + 1)
        if min(row) > limit:
            return limit + 1
        previous2, previous = previous, row
    return previous[-1]


def allowed_edits(word: str) -> int:
    """Edits a misspelling of this length may hold: none below 3 letters, one up to 7, two from 8
    ("bookshlef", "refridgerator"). A 3-letter word may only have lost a letter ("dsk"): see
    ``scene_spelling``."""
    return 0 if len(word) < 3 else 1 if len(word) < 8 else 2


def scene_spelling(word: str, scene_words: Iterable[str]) -> str | None:
    """The one scene word ``word`` is a misspelling of, or None (none, or several equally near)."""
    limit = allowed_edits(word)
    if limit == 0:
        return None
    best: list[str] = []
    best_distance = limit + 1
    for candidate in scene_words:
        if not candidate.isalpha() or len(candidate) < 3 or (len(word) == 3 and len(candidate) != 4):
            continue  # too many short words lie one edit apart; "dsk" may only be "desk"
        distance = edit_distance(word, candidate, limit)
        if distance < best_distance:
            best, best_distance = [candidate], distance
        elif distance == best_distance and distance <= limit:
            best.append(candidate)
    return best[0] if len(best) == 1 and best_distance <= limit else None


def split_compound(word: str, names: Iterable[str]) -> list[str] | None:
    """The words of the scene name ``word`` runs together ("trashcan" for "trash can"), or None."""
    for name in names:
        if " " in name and name.replace(" ", "") == word:
            return name.split()
    return None
