"""What the generator can say: the relation sets a fact asserts, and the words for everything.

The relation sets are code (the geometric rules decide them); names, phrasings and sentence
forms are data (``ovsg/data/emulated_words.json``, read once at import and checked). The
vocabulary study's spatial wording comes from the SRP's held-out phrase table.
"""

from __future__ import annotations

import logging
from typing import Literal

from ovsg.word_tables import WordTables

log = logging.getLogger(__name__)

#: Base relations (one or two at once) a spatial fact may assert, subject = target.
FACT_RELATIONS: tuple[tuple[str, ...], ...] = (
    ("on",),
    ("under",),
    ("above",),
    ("in",),
    ("left",),
    ("right",),
    ("front",),
    ("behind",),
    ("near",),
    ("front", "left"),
    ("front", "right"),
    ("behind", "left"),
    ("behind", "right"),
)
#: Marks the inverse fact "anchor on target" ("the table with a lamp on it").
SUPPORTS = ("supports",)

#: Wordings per relation set, in ``FACT_RELATIONS`` order.
Wording = dict[tuple[str, ...], tuple[str, ...]]

_TABLES = WordTables.packaged("emulated_words")


def _wording(name: str) -> Wording:
    """A table keyed by relation sets ("front left"), which must be exactly ``FACT_RELATIONS``."""
    table = {tuple(key.split()): tuple(v) for key, v in _TABLES.take(name, dict[str, list[str]]).items()}
    if set(table) != set(FACT_RELATIONS):
        missing = [" ".join(r) for r in FACT_RELATIONS if r not in table]
        unknown = [" ".join(r) for r in table if r not in FACT_RELATIONS]
        raise ValueError(
            f"{_TABLES.path}: {name} must key every fact relation set: missing {missing}, unknown {unknown}"
        )
    return {rels: table[rels] for rels in FACT_RELATIONS}


#: Agent names, drawn without replacement per building.
AGENT_NAMES: tuple[str, ...] = tuple(_TABLES.take("agent_names", list[str]))
#: Abstract predicates as stored in the scene ("Nami likes r1/4") and the base verb a query graph names.
PREDICATES: dict[str, str] = _TABLES.take("predicates", dict[str, str])
#: ScanNet labels that are structure or a catch-all, never a target or an anchor.
NON_REFERABLE = frozenset(_TABLES.take("non_referable", list[str]))
#: ScanNet scene types whose first part is not a room name people say, and the name used instead.
ROOM_NAMES: dict[str, str] = _TABLES.take("room_names", dict[str, str])
#: Scene types that name no room at all: their scans are not used.
UNNAMED_SCENE_TYPES = frozenset(_TABLES.take("unnamed_scene_types", list[str]))
#: Objects an agent may stand on (the floor itself, rugs).
WALKABLE = frozenset(_TABLES.take("walkable", list[str]))

#: Wording of each relation set in the standard rendering: phrasings of the SRP training table
#: (``srp_phrases_v1``) that the geometric-rule scorer and the offline parser read as meant.
RENDER_PHRASES = _wording("render_phrases")
#: "anchor on target", worded from the target's side; ``{a}`` is "a lamp" / "an oven".
SUPPORT_FORMS: tuple[str, ...] = tuple(_TABLES.take("support_forms", list[str]))
#: A negated spatial fact, after the target; ``{be}`` is "is" / "are", ``{a}`` "a bin". After another
#: relation only the forms starting with "not" are used (a relative clause would describe that anchor).
NEGATION_FORMS: tuple[str, ...] = tuple(_TABLES.take("negation_forms", list[str]))
#: "no anchor on target" ("that doesn't have a bag on it"); ``{do}``/``{have}`` agree with the target;
#: after another relation only the forms starting with "with" are used.
NEGATED_SUPPORT_FORMS: tuple[str, ...] = tuple(_TABLES.take("negated_support_forms", list[str]))
#: How each size rule (``facts.SIZE_RULES``) is said: (form, word), a superlative or an attribute of the target.
SIZE_WORDS: dict[str, tuple[tuple[Literal["superlative", "attribute"], str], ...]] = {
    rule: tuple((form, word) for form, word in words)
    for rule, words in _TABLES.take(
        "size_words", dict[str, list[tuple[Literal["superlative", "attribute"], str]]]
    ).items()
}
#: The region fact "target in room" (repeats weight the draw).
REGION_PHRASES: tuple[str, ...] = tuple(_TABLES.take("region_phrases", list[str]))
#: Ways of saying an agent relation, per base verb: (form, template); a "prefix" form replaces the article.
AGENT_FORMS: dict[str, tuple[tuple[str, str], ...]] = {
    verb: tuple((form, template) for form, template in forms)
    for verb, forms in _TABLES.take("agent_forms", dict[str, list[tuple[Literal["clause", "prefix"], str]]]).items()
}
#: How a query is asked; ``{np}`` is the noun phrase (repeats weight the draw).
COMMANDS: tuple[str, ...] = tuple(_TABLES.take("commands", list[str]))
#: A region said in a second sentence: "Find the towel next to the sink. It is in the bathroom."
REGION_SENTENCES: tuple[str, ...] = tuple(_TABLES.take("region_sentences", list[str]))
#: Synonyms of common ScanNet labels for the vocabulary study (hand-written; WordNet synsets in
#: ScanNet's label table name a sense, not the words people use).
SYNONYMS: dict[str, tuple[str, ...]] = {
    label: tuple(words) for label, words in _TABLES.take("synonyms", dict[str, list[str]]).items()
}
#: Alternative spatial wordings used when the SRP held-out phrase table is absent (never the case
#: in a full checkout: ``ovsg/data/srp_phrases_heldout_v1.json`` ships with ovsg).
FALLBACK_STUDY_PHRASES = _wording("fallback_study_phrases")
_TABLES.close()
if set(PREDICATES.values()) != set(AGENT_FORMS):
    raise ValueError(f"{_TABLES.path}: agent_forms must word exactly the verbs of predicates")


def study_phrases() -> tuple[Wording, str]:
    """Spatial wordings of the vocabulary study per relation set, and where they come from."""
    from ovsg.spatial.phrases import HELDOUT_TABLE, load_phrase_table

    try:
        table = load_phrase_table(HELDOUT_TABLE)
    except FileNotFoundError:
        log.warning("no %s phrase table: the vocabulary study uses ovsg's own alternative wordings", HELDOUT_TABLE)
        return FALLBACK_STUDY_PHRASES, "fallback"
    out: dict[tuple[str, ...], list[str]] = {}
    for phrase, rels in table.phrases.items():
        out.setdefault(tuple(rels), []).append(phrase)
    merged = {rels: tuple(out.get(rels, FALLBACK_STUDY_PHRASES[rels])) for rels in FACT_RELATIONS}
    return merged, f"{table.name} ({table.hash[:12]})"
