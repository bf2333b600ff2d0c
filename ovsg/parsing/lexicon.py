"""Word lists and phrase patterns of the offline parser, kept apart from its grammar.

The grammar (``offline.py``) decides *where* a relation stands; these tables decide
*what* the words mean and how each is written in the DSL. Every spatial phrase emitted
comes from ``SPATIAL`` and is readable by ``ovsg.spatial.keywords.base_relations_of``
(a test checks this), every superlative by ``ovsg.spatial.superlatives.read_superlative``.
"""

from __future__ import annotations

from dataclasses import dataclass

from ovsg.graph.predicates import BASE_FORMS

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


def _sp(text: str, phrase: str | None = None, inverse: bool = False, alone: str | None = None) -> SpatialEntry:
    return SpatialEntry(compile_pattern(text), phrase, inverse, alone)


_SIDE = "hand? side|part|end|edge|corner?"
SPATIAL: tuple[SpatialEntry, ...] = (
    # left / right
    _sp(f"to|on|at|towards|toward the? far|very|immediate? left {_SIDE} of|from", alone="leftmost"),
    _sp(f"to|on|at|towards|toward the? far|very|immediate? right {_SIDE} of|from", alone="rightmost"),
    _sp("to|on|at|towards|toward the? far|very|immediate? left hand? side|part|end|edge|corner?", alone="leftmost"),
    _sp("to|on|at|towards|toward the? far|very|immediate? right hand? side|part|end|edge|corner?", alone="rightmost"),
    _sp(f"left {_SIDE} of|from"),
    _sp(f"right {_SIDE} of|from"),
    # combined corners, either order: "at the front left corner of", "at the left front corner of"
    _sp("at|on|in|to the? front|back|rear left|right corner|side|part? of"),
    _sp("at|on|in|to the? left|right front|back|rear corner|side|part? of"),
    # two directions joined: "in front of and to the left of", "behind and to the right of"
    _sp("in front|back of? and to|on|at the? left|right hand? side? of"),
    _sp("behind and to|on|at the? left|right hand? side? of"),
    # front / behind
    _sp("in|at|on|to the? front of"),
    _sp("in|at|on|to the? front side|part|end|edge|face of"),
    _sp("in|at the front", alone="frontmost"),
    _sp("in back of"),
    _sp("behind"),
    _sp("at|on|in|to the? back|rear side|end|part? of"),
    _sp("at|in|on the back|rear", alone="backmost"),
    # vertical
    _sp("on top of"),
    _sp("at|on the top of"),
    _sp("at|on the top", alone="highest"),
    _sp("on top"),
    _sp("on the surface of", "on"),
    _sp("on|onto|upon|atop"),
    _sp("above|over"),
    _sp("higher than", "above"),
    _sp("lower than", "below"),
    _sp("under|underneath|beneath|below"),
    _sp("at|on|in the bottom of", "under"),
    _sp("at|on|in the bottom", alone="lowest"),
    _sp("supported|held by", "on"),
    _sp("resting on", "on"),
    _sp("leaning on|against", "next to"),
    # containment
    _sp("in|at the corner of", "in the corner of"),
    _sp("inside of?"),
    _sp("in"),
    _sp("within|into"),
    _sp("in the middle|center|centre of", "in"),
    # proximity
    _sp("next|close to"),
    _sp("close by"),
    _sp("near|nearby to?"),
    _sp("beside|besides|alongside|by|around"),
    _sp("adjacent to"),
    _sp("at|by the side of", "beside"),
    _sp("at|by the head|foot of", "near"),
    _sp("against", "next to"),
    # inverse forms: the anchor is the subject
    _sp("supporting|supports|support|holding|holds|hold|carrying|carries|bearing|bears", "on", inverse=True),
    _sp("covered|topped by|with", "on", inverse=True),
    _sp("containing|contains|contain|housing|houses|storing|stores", "in", inverse=True),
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
INTENSIFIERS = {
    "right",
    "directly",
    "just",
    "immediately",
    "exactly",
    "slightly",
    "somewhere",
    "probably",
    "maybe",
    "perhaps",
    "also",
    "mostly",
    "straight",
    "precisely",
    "somewhat",
    "all",
    "still",
    "usually",
    "currently",
    "now",
}

# ----------------------------------------------------------------------------- between
BETWEEN = tuple(
    compile_pattern(p)
    for p in (
        "sandwiched|situated|located|placed|positioned|squeezed|halfway? in? between",
        "in the middle|center|centre of",
        "flanked by",
        "amid|amidst|among",
    )
)
#: Of the ``BETWEEN`` forms, those that mean "between" only before two anchors ("in the middle of X and Y").
BETWEEN_NEEDS_TWO = {1, 3}

# ----------------------------------------------------------------------------- superlatives
#: Superlative and comparative words, as the DSL writes them.
SUPERLATIVE_WORDS = {
    "closest": "closest",
    "closer": "closest",
    "nearest": "nearest",
    "nearer": "nearest",
    "farthest": "farthest",
    "farther": "farthest",
    "furthest": "furthest",
    "further": "furthest",
    "largest": "largest",
    "larger": "largest",
    "biggest": "biggest",
    "bigger": "biggest",
    "smallest": "smallest",
    "smaller": "smallest",
    "tiniest": "tiniest",
    "tallest": "tallest",
    "taller": "tallest",
    "shortest": "shortest",
    "shorter": "shortest",
    "highest": "highest",
    "higher": "highest",
    "topmost": "topmost",
    "uppermost": "uppermost",
    "lowest": "lowest",
    "lower": "lowest",
    "bottommost": "bottommost",
    "leftmost": "leftmost",
    "rightmost": "rightmost",
    "frontmost": "frontmost",
    "backmost": "backmost",
    "rearmost": "rearmost",
}
#: Superlatives that measure a distance, with the preposition the DSL writes after them.
ANCHORED_SUPERLATIVES = {"closest": "to", "nearest": "to", "farthest": "from", "furthest": "from"}
#: Phrases that name a superlative in several words ("far away from", "left-most").
SUPERLATIVE_PHRASES = tuple(
    (compile_pattern(p), word)
    for p, word in (
        ("the? closest|closer|nearest|nearer to?", None),
        ("the? farthest|farther|furthest|further away? from", None),
        ("the? far away? from", "farthest"),
        ("the? most distant from", "farthest"),
        ("the? left most", "leftmost"),
        ("the? right most", "rightmost"),
        ("the? farthest|furthest to the left", "leftmost"),
        ("the? farthest|furthest to the right", "rightmost"),
    )
)

# ----------------------------------------------------------------------------- abstract relations
#: Abstract verbs (by lemma) and the base form the DSL writes; GloVe knows each of them.
ABSTRACT_LEMMAS = {
    "like": "like",
    "enjoy": "like",
    "love": "love",
    "adore": "love",
    "dislike": "dislike",
    "hate": "hate",
    "detest": "hate",
    "loathe": "hate",
    "despise": "hate",
    "own": "own",
    "possess": "own",
    "prefer": "prefer",
    "use": "use",
    "have": "own",
}
#: Several-word abstract forms after an agent: "Luffy is neutral to", "Nami doesn't like".
ABSTRACT_PHRASES = tuple(
    (compile_pattern(p), verb)
    for p, verb in (
        ("is|are|'s|am|feels|feel|seems|remains|stays neutral to|about|towards|toward|on|regarding|with", "neutral"),
        ("is|are|'s|am|feels|feel|seems indifferent to|about|towards|toward", "neutral"),
        ("has|have|feels|feel no strong? feelings|opinion about|for|towards", "neutral"),
        ("is|are|'s|am really|very? fond of", "like"),
        ("is|are|'s|am crazy|mad about", "love"),
        ("does|do|did not really? like|love|want|enjoy", "dislike"),
        ("does|do|did not care for", "dislike"),
        ("can|could|cannot not? stand|bear", "hate"),
        ("is|are|'s|am|was using", "use"),
        ("uses|used", "use"),
    )
)
#: Passive and prepositional forms whose agent follows: "the mug owned by Luffy", "belongs to".
ABSTRACT_PASSIVE = tuple(
    (compile_pattern(p), verb)
    for p, verb in (
        ("liked|enjoyed by", "like"),
        ("loved|adored by", "love"),
        ("disliked by", "dislike"),
        ("hated|detested|loathed|despised by", "hate"),
        ("owned|possessed by", "own"),
        ("preferred by", "prefer"),
        ("used by", "use"),
        ("belongs|belonging|belonged|belong to", "own"),
    )
)
#: Adjectives inside a possessed noun phrase that name the relation: "Mary's favourite cup".
POSSESSIVE_ADJECTIVES = {"favourite": "like", "favorite": "like", "fave": "like", "preferred": "prefer"}
#: Inflected abstract verbs -> base form (the evaluation compares the base form).
ABSTRACT_FORMS = BASE_FORMS
#: Inflected forms of the abstract verbs, read as verbs whatever the tagger says ("Luffy dislikes").
ABSTRACT_VERB_FORMS = {
    form: base
    for base, forms in {
        "like": "likes liked enjoys enjoyed",
        "love": "loves loved adores adored",
        "dislike": "dislikes disliked",
        "hate": "hates hated detests detested loathes loathed despises despised",
        "own": "owns owned possesses possessed has had",
        "prefer": "prefers preferred",
        "use": "uses used",
    }.items()
    for form in forms.split()
}

# ----------------------------------------------------------------------------- nouns and names
#: Rooms and other places that are regions unless the scene says otherwise.
ROOM_WORDS = frozenset(
    {
        "kitchen",
        "bedroom",
        "bathroom",
        "living room",
        "dining room",
        "office",
        "hallway",
        "hall",
        "corridor",
        "garage",
        "lobby",
        "lounge",
        "study",
        "library",
        "basement",
        "attic",
        "laundry room",
        "pantry",
        "foyer",
        "entryway",
        "porch",
        "balcony",
        "patio",
        "garden",
        "yard",
        "nursery",
        "den",
        "playroom",
        "gym",
        "classroom",
        "restroom",
        "washroom",
        "kitchenette",
        "studio",
        "apartment",
        "house",
        "building",
        "room",
        "guest room",
        "master bedroom",
        "guest bedroom",
        "conference room",
        "meeting room",
        "break room",
        "storage room",
        "utility room",
        "family room",
        "sitting room",
        "reception",
        "workshop",
        "lab",
        "laboratory",
        "cafeteria",
    }
)
#: Last words that make a place name a region ("reading area", "east wing").
REGION_HEADS = frozenset({"room", "area", "hallway", "corridor", "wing", "zone", "kitchen", "bedroom", "bathroom"})
#: Nouns that name a person: an agent even without a name.
PERSON_WORDS = frozenset(
    {
        "person",
        "people",
        "someone",
        "somebody",
        "anyone",
        "anybody",
        "man",
        "woman",
        "guy",
        "lady",
        "child",
        "kid",
        "boy",
        "girl",
        "user",
        "robot",
        "mom",
        "mum",
        "dad",
        "mother",
        "father",
        "friend",
        "guest",
    }
)
#: Surfaces and rooms: a phrase after them describes the thing before them ("the box on the floor
#: beside the shelf": the box is beside the shelf, not the floor).
SURFACE_WORDS = frozenset({"floor", "ground", "wall", "ceiling", "carpet"})
#: Plural nouns whose singular means something else.
PLURALIA_TANTUM = frozenset(
    {
        "glasses",
        "sunglasses",
        "scissors",
        "pants",
        "trousers",
        "jeans",
        "shorts",
        "headphones",
        "earphones",
        "stairs",
        "clothes",
        "tongs",
        "pliers",
        "binoculars",
        "goggles",
        "dishes",
        "blinds",
        "drapes",
    }
)
#: Heads of "X of Y" names: "a bottle of water", "a pair of shoes".
CONTAINER_NOUNS = frozenset(
    {
        "bottle",
        "cup",
        "glass",
        "box",
        "bag",
        "pair",
        "pile",
        "stack",
        "set",
        "bunch",
        "jar",
        "can",
        "pack",
        "packet",
        "roll",
        "bowl",
        "plate",
        "basket",
        "bucket",
        "carton",
        "mug",
        "tin",
        "tube",
        "bar",
        "piece",
        "sheet",
        "loaf",
        "vase",
        "pot",
    }
)
#: Names whose words the tagger may read as verbs or modals ("trash can", "tv stand").
COMPOUND_NOUNS = frozenset(
    {
        "trash can",
        "garbage can",
        "watering can",
        "paint can",
        "soda can",
        "tv stand",
        "night stand",
        "music stand",
        "plant stand",
        "coat stand",
        "umbrella stand",
        "light switch",
        "light bulb",
        "ceiling light",
        "desk light",
        "floor light",
        "remote control",
        "file cabinet",
        "filing cabinet",
        "coffee maker",
        "washing machine",
        "paper towel",
        "toilet paper",
        "range hood",
        "fire extinguisher",
        "shower curtain",
        "copy machine",
        "vending machine",
        "water cooler",
        "dish rack",
        "coat rack",
        "towel rack",
        "shoe rack",
        "living room",
        "dining room",
        "laundry room",
        "dining table",
        "sitting room",
        "changing table",
        "ironing board",
        "cutting board",
        "washing basket",
        "recycling bin",
        "sleeping bag",
    }
)
#: Determiners and other words a name drops.
DETERMINERS = frozenset(
    {
        "the",
        "a",
        "an",
        "this",
        "that",
        "these",
        "those",
        "some",
        "any",
        "my",
        "your",
        "his",
        "her",
        "their",
        "our",
        "every",
        "each",
        "another",
        "other",
        "both",
        "all",
        "same",
        "certain",
        "particular",
        "only",
        "single",
    }
)
NUMBER_WORDS = {"two": 2, "2": 2, "both": 2, "pair": 2, "couple": 2, "three": 3, "3": 3, "several": 3}

# ----------------------------------------------------------------------------- fillers
#: Command and question openings, dropped before the target ("can you find", "I'm looking for").
LEADING_FILLERS = tuple(
    compile_pattern(p)
    for p in (
        "hey|hi|hello|ok|okay|so|now|well|um|uh|robot|please|kindly|and|then",
        "can|could|would|will you please? kindly?",
        "would you mind",
        "is it possible to",
        "i|we am|'m|are|'re just? looking|searching|trying for|to",
        "i|we would|'d like|love to?",
        "i|we want|need|wish to?",
        "i|we would|'d want|need",
        "let|lets us|'s",
        "help me|us to?",
        "tell|show me|us where",
        "is|are there",
        "there is|are|'s",
        "do|can|could you see|spot|find",
        "have you seen|spotted",
        "where is|are|'s|was|were",
        "where did|do|have i|we|you leave|left|put",
        "what|how about",
        "which of|among",
        "which|what one? is|are",
        "which|what",
        "is|are|was|were|does|do|did",
        "it|this|that is|'s",
        "you will|'ll|should see|find",
        "look|search|go|going for|at|to",
        "go|going|move|walk|drive|head|navigate|run|come|get over? to|towards|toward",
        "point to|at|towards|out",
        "pick|picking up",
        "give|hand|pass|bring|fetch|get|grab|show|find|take me|us?",
        "find|locate|get|grab|fetch|bring|take|select|choose|identify|detect|spot|approach|reach|touch|see",
        "open|close|clean|check|turn on|off?",
        "to",
        "me|us",
        "for me|us",
        "up",
    )
)
#: Words that carry nothing anywhere in a query ("please", "thanks").
POLITE = frozenset({"please", "thanks", "thank", "kindly", "thx", "pls"})
#: Relative pronouns, copulas and placement verbs between a noun and its relation.
GLUE = frozenset(
    {
        "that",
        "which",
        "who",
        "whom",
        "where",
        "is",
        "are",
        "was",
        "were",
        "be",
        "been",
        "being",
        "'s",
        "am",
        "should",
        "might",
        "may",
        "must",
        "could",
        "would",
        "will",
        "can",
        "seems",
        "appears",
        "to",
        "located",
        "placed",
        "situated",
        "positioned",
        "sitting",
        "sits",
        "sat",
        "sit",
        "standing",
        "stands",
        "stood",
        "stand",
        "lying",
        "lies",
        "lay",
        "laying",
        "lays",
        "resting",
        "rests",
        "hanging",
        "hangs",
        "hung",
        "mounted",
        "attached",
        "fixed",
        "pinned",
        "taped",
        "hooked",
        "plugged",
        "folded",
        "stacked",
        "piled",
        "displayed",
        "arranged",
        "parked",
        "propped",
        "perched",
        "tucked",
        "kept",
        "stored",
        "put",
        "found",
        "set",
        "there",
        "usually",
        "normally",
        "typically",
        "i",
        "think",
        "guess",
        "believe",
    }
)
#: Pronouns that stand for an entity already named.
PRONOUNS = frozenset({"it", "them", "they", "its", "it's", "itself", "him", "her"})
#: Words that start a "with" construction: "the table with a lamp on it", "that has a lamp on it".
WITH_WORDS = tuple(compile_pattern(p) for p in ("that|which has|have|had", "with|having|has|have"))
#: Viewpoint clauses of Sr3D-style expressions, dropped ("looking at the front of the sofa, ...").
VIEWPOINT = tuple(
    compile_pattern(p)
    for p in (
        "if? you are|'re? looking|facing at? the? front|back? of?",
        "when|while? looking at|towards the? front|back? of?",
        "facing|face the? front|back? of?",
        "from the? perspective|view|viewpoint of",
        "standing in front of",
    )
)
