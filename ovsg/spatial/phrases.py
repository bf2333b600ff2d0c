"""Versioned SRP phrase tables: each phrasing mapped to the base relations it asserts.

A table is data (``ovsg/data/<name>.json``): ``srp_phrases_v2`` holds the 97 training
phrasings (``srp_phrases_v1``'s 90, which the previous SRP was trained on, and seven for
"against"), ``srp_phrases_heldout_v1`` the held-out ones that measure generalisation to new
wording. A phrase is true of a pose pair iff ALL its base relations hold (rules.py).
Checkpoints record ``PhraseTable.hash``, so a model is never silently paired with a
table it was not trained on.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ovsg.spatial.rules import BASE_RELATIONS

DATA_DIR = Path(__file__).resolve().parent.parent / "data"
#: The training table of the default SRP, and the held-out table ``ovsg eval srp`` uses.
TRAIN_TABLE = "srp_phrases_v2"
HELDOUT_TABLE = "srp_phrases_heldout_v1"


@dataclass(frozen=True)
class PhraseTable:
    name: str
    version: int
    note: str
    #: phrase -> sorted base relations it asserts, in file order (sorted by phrase)
    phrases: dict[str, tuple[str, ...]]

    @property
    def hash(self) -> str:
        """sha256 of the canonical JSON of what the table means (name, version, phrases); the note is free."""
        content = {
            "name": self.name,
            "version": self.version,
            "phrases": {p: list(r) for p, r in self.phrases.items()},
        }
        canonical = json.dumps(content, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
        return hashlib.sha256(canonical.encode("utf-8")).hexdigest()

    def texts(self) -> list[str]:
        return list(self.phrases)

    def combinations(self) -> list[tuple[str, ...]]:
        """Distinct relation sets, in a stable order (by size, then alphabetically)."""
        return sorted(set(self.phrases.values()), key=lambda c: (len(c), c))

    def masks(self) -> list[list[bool]]:
        """Per phrase, which of ``BASE_RELATIONS`` it asserts. Shapes: (P, len(BASE_RELATIONS))."""
        return [[rel in rels for rel in BASE_RELATIONS] for rels in self.phrases.values()]

    def __len__(self) -> int:
        return len(self.phrases)


def parse_phrase_table(doc: dict, source: str = "<dict>") -> PhraseTable:
    """Validate a table document: known relations, sorted and non-empty, no duplicate phrase."""
    for key in ("name", "version", "note", "phrases"):
        if key not in doc:
            raise ValueError(f"phrase table {source}: missing key {key!r}")
    phrases: dict[str, tuple[str, ...]] = {}
    for phrase, rels in doc["phrases"].items():
        clean = " ".join(phrase.lower().split())
        if clean != phrase or not clean:
            raise ValueError(f"phrase table {source}: phrase {phrase!r} must be lower case with single spaces")
        unknown = [r for r in rels if r not in BASE_RELATIONS]
        if unknown or not rels:
            raise ValueError(
                f"phrase table {source}: {phrase!r} -> {rels}: relations must be a non-empty subset of "
                f"{', '.join(BASE_RELATIONS)}"
            )
        if list(rels) != sorted(set(rels)):
            raise ValueError(f"phrase table {source}: {phrase!r} -> {rels} must be sorted and without repeats")
        phrases[phrase] = tuple(rels)
    return PhraseTable(name=str(doc["name"]), version=int(doc["version"]), note=str(doc["note"]), phrases=phrases)


@lru_cache(maxsize=16)
def load_phrase_table(name_or_path: str | Path = TRAIN_TABLE) -> PhraseTable:
    """A packaged table by name (``srp_phrases_v1``) or a table JSON file by path."""
    path = Path(name_or_path)
    if path.suffix != ".json":
        path = DATA_DIR / f"{name_or_path}.json"
    if not path.is_file():
        packaged = sorted(p.stem for p in DATA_DIR.glob("srp_phrases*.json"))
        raise FileNotFoundError(
            f"phrase table {str(name_or_path)!r} not found; use a packaged table ({', '.join(packaged)}) "
            "or the path of a table JSON file"
        )
    return parse_phrase_table(json.loads(path.read_text(encoding="utf-8")), str(path))
