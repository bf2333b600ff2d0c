"""Word lists and phrase patterns of the offline parser, kept apart from its grammar.

The grammar (``offline.py``) decides *where* a relation stands; these tables decide
*what* the words mean and how each is written in the DSL. The tables themselves are data
(``ovsg/data/parser_lexicon.json``, read once at import); this module names them, says what
each is for and compiles the patterns. Every spatial phrase emitted comes from ``SPATIAL``
and is readable by ``ovsg.spatial.keywords.base_relations_of`` (a test checks this), every
superlative by ``ovsg.spatial.superlatives.read_superlative``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TypedDict

from ovsg.graph.predicates import BASE_FORMS
from ovsg.word_tables import WordTables

# ----------------------------------------------------------------------------- patterns
#: A pattern is written as space-separated slots; a slot lists alternatives with ``|`` and
#: is optional when it ends in ``?``: ``"to|on|at the? left of"``.
Pattern = tuple[tuple[frozenset[str], bool], ...]


def compile_pattern(text: str) -> Pattern:
    """``"to|on the? left of"`` -> slots of (alternatives, optional)."""
    slots = []
    for slot in text.split():
        optional = slot.endswith("?")
        slots.append((frozenset(slot.rstrip("?").split("|")), optional))
    return tuple(slots)


def match_pattern(pattern: Pattern, words: list[str], start: int) -> int | None:
    """End index of the longest match of ``pattern`` at ``words[start:]``, or None."""
    best: int | None = None

    def walk(slot: int, pos: int) -> None:
        nonlocal best
        if slot == len(pattern):
            best = pos if best is None else max(best, pos)
            return
        alternatives, optional = pattern[slot]
        if pos < len(words) and words[pos] in alternatives:
            walk(slot + 1, pos + 1)
        if optional:
            walk(slot + 1, pos)

    walk(0, start)
    return best if best is not None and best > start else None


# ----------------------------------------------------------------------------- spatial relations
@dataclass(frozen=True)
class SpatialEntry:
    """A spatial phrase form.

    ``phrase`` None keeps the user's words (cleaned by ``clean_spatial``); ``inverse``
    means the anchor is the subject ("the table supporting the lamp": lamp on table);
    ``alone`` is the unary superlative the phrase means when no anchor follows ("the
    chair on the left" -> leftmost).
    """

    pattern: Pattern
    phrase: str | None = None
    inverse: bool = False
    alone: str | None = None


class _PatternRow(TypedDict):
    pattern: str


class _SpatialRow(_PatternRow, total=False):
    phrase: str
    inverse: bool
    alone: str


class _BetweenRow(_PatternRow):
    needs_two: bool


def _patterns(texts: list[str]) -> tuple[Pattern, ...]:
    return tuple(compile_pattern(p) for p in texts)


def _pattern_map(table: Mapping[str, str | None]) -> tuple[tuple[Pattern, str | None], ...]:
    return tuple((compile_pattern(p), word) for p, word in table.items())


_TABLES = WordTables.packaged("parser_lexicon")


def _word_set(name: str) -> frozenset[str]:
    return frozenset(_TABLES.take(name, list[str]))


SPATIAL: tuple[SpatialEntry, ...] = tuple(
    SpatialEntry(compile_pattern(row["pattern"]), row.get("phrase"), row.get("inverse", False), row.get("alone"))
    for row in _TABLES.take("spatial", list[_SpatialRow])
)

#: Words dropped from the front of a kept spatial phrase: "to the left of" -> "left of".
_SPATIAL_LEAD = {"to", "toward", "towards"}


def clean_spatial(words: list[str]) -> str:
    """The DSL form of matched spatial words: articles kept, "to the" before left/right dropped."""
    words = [w for w in words if w != "-"]
    if len(words) >= 2 and words[0] in _SPATIAL_LEAD:
        rest = words[1:]
        if rest[0] == "the":
            rest = rest[1:]
        if rest and rest[0] in {"left", "right", "far", "very", "immediate"}:
            words = rest
    return " ".join(words)


#: Adverbs that may stand before a relation and mean nothing to it ("right next to", "directly above").
INTENSIFIERS = set(_TABLES.take("intensifiers", list[str]))

# ----------------------------------------------------------------------------- between
_BETWEEN_ROWS: list[_BetweenRow] = _TABLES.take("between", list[_BetweenRow])
BETWEEN = _patterns([row["pattern"] for row in _BETWEEN_ROWS])
#: Of the ``BETWEEN`` forms, those that mean "between" only before two anchors ("in the middle of X and Y").
BETWEEN_NEEDS_TWO = {i for i, row in enumerate(_BETWEEN_ROWS) if row["needs_two"]}

# ----------------------------------------------------------------------------- superlatives
#: Superlative and comparative words, as the DSL writes them.
SUPERLATIVE_WORDS: dict[str, str] = _TABLES.take("superlative_words", dict[str, str])
#: Superlatives that measure a distance, with the preposition the DSL writes after them.
ANCHORED_SUPERLATIVES: dict[str, str] = _TABLES.take("anchored_superlatives", dict[str, str])
#: Phrases that name a superlative in several words ("far away from", "left-most"); None: the matched word.
SUPERLATIVE_PHRASES = _pattern_map(_TABLES.take("superlative_phrases", dict[str, str | None]))

# ----------------------------------------------------------------------------- abstract relations
#: Abstract verbs (by lemma) and the base form the DSL writes; GloVe knows each of them.
ABSTRACT_LEMMAS: dict[str, str] = _TABLES.take("abstract_lemmas", dict[str, str])
#: Several-word abstract forms after an agent: "Luffy is neutral to", "Nami doesn't like".
ABSTRACT_PHRASES = _pattern_map(_TABLES.take("abstract_phrases", dict[str, str]))
#: Passive and prepositional forms whose agent follows: "the mug owned by Luffy", "belongs to".
ABSTRACT_PASSIVE = _pattern_map(_TABLES.take("abstract_passive", dict[str, str]))
#: Adjectives inside a possessed noun phrase that name the relation: "Mary's favourite cup".
POSSESSIVE_ADJECTIVES: dict[str, str] = _TABLES.take("possessive_adjectives", dict[str, str])
#: Inflected abstract verbs -> base form (the evaluation compares the base form).
ABSTRACT_FORMS = BASE_FORMS
#: Inflected forms of the abstract verbs, read as verbs whatever the tagger says ("Luffy dislikes").
ABSTRACT_VERB_FORMS = {
    form: base for base, forms in _TABLES.take("abstract_verb_forms", dict[str, list[str]]).items() for form in forms
}

# ----------------------------------------------------------------------------- nouns and names
#: Rooms and other places that are regions unless the scene says otherwise.
ROOM_WORDS = _word_set("room_words")
#: Last words that make a place name a region ("reading area", "east wing").
REGION_HEADS = _word_set("region_heads")
#: Nouns that name a person: an agent even without a name.
PERSON_WORDS = _word_set("person_words")
#: Surfaces and rooms: a phrase after them describes the thing before them ("the box on the floor
#: beside the shelf": the box is beside the shelf, not the floor).
SURFACE_WORDS = _word_set("surface_words")
#: Plural nouns whose singular means something else.
PLURALIA_TANTUM = _word_set("pluralia_tantum")
#: Heads of "X of Y" names: "a bottle of water", "a pair of shoes".
CONTAINER_NOUNS = _word_set("container_nouns")
#: Names whose words the tagger may read as verbs or modals ("trash can", "tv stand").
COMPOUND_NOUNS = _word_set("compound_nouns")
#: Determiners and other words a name drops.
DETERMINERS = _word_set("determiners")
#: Number words and how many they name.
NUMBER_WORDS: dict[str, int] = _TABLES.take("number_words", dict[str, int])

# ----------------------------------------------------------------------------- fillers
#: Command and question openings, dropped before the target ("can you find", "I'm looking for").
LEADING_FILLERS = _patterns(_TABLES.take("leading_fillers", list[str]))
#: Phrases that say the next noun phrase is the target, wherever they stand ("..., choose the window").
SELECTION_CUES = _patterns(_TABLES.take("selection_cues", list[str]))
#: Words that carry nothing anywhere in a query ("please", "thanks").
POLITE = _word_set("polite")
#: Relative pronouns, copulas and placement verbs between a noun and its relation.
GLUE = _word_set("glue")
#: Pronouns that stand for an entity already named.
PRONOUNS = _word_set("pronouns")
#: Words that start a "with" construction: "the table with a lamp on it", "that has a lamp on it".
WITH_WORDS = _patterns(_TABLES.take("with_words", list[str]))
#: The same construction denied: "without a bag on it", "that doesn't have magazines in front of it".
NEGATED_WITH_WORDS = _patterns(_TABLES.take("negated_with_words", list[str]))
#: Words that deny the relation after them: "the table not in the row", "that is never by the door".
NEGATION_WORDS = _word_set("negation_words")
#: Ordinals and the directional superlative they rank by: "second from the left" is leftmost, rank 2.
ORDINAL_WORDS: dict[str, int] = _TABLES.take("ordinal_words", dict[str, int])
ORDINAL_DIRECTIONS: dict[str, str] = _TABLES.take("ordinal_directions", dict[str, str])
#: "a row of tables", "the pile of books": a collective noun before "of" stands for what it collects.
COLLECTIVE_NOUNS = _word_set("collective_nouns")

# ----------------------------------------------------------------------------- viewpoints and "the one"
#: A viewer clause: "when|if ... you are standing at X facing|looking at Y".
VIEW_OPENERS = _word_set("view_openers")  # "of" is a common typo of "if"
VIEWER_WORDS = _word_set("viewer_words")
STAND_VERBS = _word_set("stand_verbs")
FACE_VERBS = _word_set("face_verbs")
#: Words between a viewer verb and its entity ("looking directly at", "towards").
VIEW_PREPOSITIONS = _word_set("view_prepositions")
#: Parts of an entity a viewer stands at or faces ("the middle of the room", "the front of the bed").
PART_WORDS = _word_set("part_words")
#: Words before "one" that pick the referent rather than describe it ("the correct one").
SELECTION_WORDS = _word_set("selection_words")
#: Words before a name that pick the referent, not describe it: "the correct bin" is a bin.
SUBJECTIVE_WORDS = _word_set("subjective_words")
#: Quantities before a plural ("lots of towels", "a few chairs"): the name is what follows.
QUANTITY_WORDS = _word_set("quantity_words")
#: A part of an anchor after a spatial phrase stays in the phrase, the anchor is the whole:
#: "on the far side of the room" is ``on the far side of -- room``.
PART_OF_ANCHOR = compile_pattern(_TABLES.take("part_of_anchor", str))
#: Direction words of a unary place ("on the top right", "in the middle") and their superlative.
UNARY_DIRECTIONS: dict[str, str] = _TABLES.take("unary_directions", dict[str, str])
#: "to its left", "on its right side", "at its front": the phrase a direction word means about "it".
ITS_DIRECTIONS: dict[str, str] = _TABLES.take("its_directions", dict[str, str])
#: Parts of an entity ("with four legs", "a black screen"): not entities of the scene, left out of the graph.
ENTITY_PARTS = _word_set("entity_parts")
#: Nouns that name what a thing is like ("has a dark brown color"): their attributes are the thing's.
QUALITY_NOUNS = _word_set("quality_nouns")
#: Parts too small to say what colour the whole is ("a brown desk with black legs" is a brown desk).
MINOR_PARTS = _word_set("minor_parts")
#: What "facing" may name that is an orientation, not an entity ("facing the right", "facing forward").
FACING_DIRECTIONS = _word_set("facing_directions")
#: Words that name no kind ("the object is a blue pillow"): the noun phrase after a copula names it.
GENERIC_NOUNS = _word_set("generic_nouns")
#: Adjectives after a copula that say nothing of the entity itself ("it is visible", "it is next ...").
PREDICATE_NON_ATTRIBUTES = _word_set("predicate_non_attributes")

# ----------------------------------------------------------------------------- attributes
#: Words about an entity that are not its kind: a query node keeps them as attributes ("box (brown)").
COLOUR_WORDS = _word_set("colour_words")
#: Shades that join the colour after them into one attribute ("light brown").
COLOUR_SHADES = _word_set("colour_shades")
MATERIAL_WORDS = _word_set("material_words")
SIZE_SHAPE_WORDS = _word_set("size_shape_words")
ATTRIBUTE_WORDS = COLOUR_WORDS | SIZE_SHAPE_WORDS | MATERIAL_WORDS
#: Attribute words that never name a kind by themselves ("it is tall and narrow"), where a material
#: may ("the glass").
DESCRIBING_WORDS = COLOUR_WORDS | SIZE_SHAPE_WORDS
_TABLES.close()
