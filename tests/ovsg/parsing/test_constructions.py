"""Constructions of human descriptions the offline parser reads (sentences written for these tests).

Each group is one mechanism of the grammar: later sentences merged into one graph, what an entity
is said to be like, parts of an anchor, places without an anchor, possession, negation, reference,
viewpoints inside a description, collectives and typos.
"""

from __future__ import annotations

import pytest

from ovsg.parsing import OfflineParser
from ovsg.parsing.offline import read_query
from ovsg.parsing.vocabulary import SceneVocabulary
from ovsg.query.dsl import parse_dsl


@pytest.fixture(scope="module")
def parser() -> OfflineParser:
    return OfflineParser()


def check(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected), text


@pytest.mark.parametrize(
    "text, expected",
    [
        # what the entity is like, said after a copula, in any sentence
        ("the stool is red. it is under the bar.", "target @ stool (red); stool (red) -- under -- bar"),
        ("a lamp. the lamp is tall and mushroom-shaped.", "target @ lamp (mushroom-shaped, tall)"),
        ("the vase is blue in colour", "target @ vase (blue)"),
        ("the rug is the striped one", "target @ rug (striped)"),
        ("the bin is next to the door and is a grey bin", "target @ bin (grey); bin (grey) -- next to -- door"),
        ("the crate is dark green", "target @ crate (dark green)"),
        ("the sofa is a grey couch", "target @ sofa (grey)"),
        ("the kettle is a white box with a black lid", "target @ kettle (black, white)"),
        # a word after an attribute that says what kind of attribute it was
        ("a medium size lamp", "target @ lamp (medium)"),
        ("a brown coloured crate", "target @ crate (brown)"),
        # a colour "with" names is the entity's, unless it is on a minor part of it
        ("the rug is grey with some red and yellow in it", "target @ rug (grey, red, yellow)"),
        ("the stool is black with white on the legs", "target @ stool (black)"),
        ("the crate with a red lamp on it", "target @ crate; lamp (red) -- on -- crate"),
        # the target named again, by its name or its last word
        (
            "the tiny coffee table. the table is left of the sofa.",
            "target @ coffee table (tiny); coffee table (tiny) -- left of -- sofa",
        ),
        ("a kettle. the white kettle is on the stove.", "target @ kettle (white); kettle (white) -- on -- stove"),
        # a generic noun names nothing: what follows the copula does
        ("the object is a green mat. it is by the door.", "target @ mat (green); mat (green) -- by -- door"),
        ("the item you are looking for is a kettle.", "target @ kettle"),
        ("the red stools by the bar. that is the option.", "target @ stool (red); stool (red) -- by -- bar"),
    ],
)
def test_what_an_entity_is_like(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # later sentences about other entities join the graph when they reach it
        ("the sink is white. there is a mirror above it.", "target @ sink (white); mirror -- above -- sink (white)"),
        ("a fridge. to the right of the fridge is a broom.", "target @ fridge; broom -- right of -- fridge"),
        ("the printer. placed beside the copier.", "target @ printer; printer -- beside -- copier"),
        ("the bench. with two bags.", "target @ bench; bag -- near -- bench"),
        ("the bench. there is a cat on the sofa.", "target @ bench"),
    ],
)
def test_several_sentences_make_one_graph(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # a part of the anchor stays in the phrase; the anchor is the whole
        ("the plant on the far side of the hall", "target @ plant; plant -- on the far side of -- hall {region}"),
        ("the mat at the foot of the bunk", "target @ mat; mat -- at the foot of -- bunk"),
        ("the pen under the left side of the desk", "target @ pen; pen -- under the left side of -- desk"),
        ("the cup next to the corner of the sink", "target @ cup; cup -- next to the corner of -- sink"),
        ("the fan in the middle of the room", "target @ fan; fan -- in the middle of -- room {region}"),
        # places without an anchor are superlatives of the entity the clause is about
        (
            "the frame is on the top left.",
            "target @ frame; frame -- highest [superlative]; frame -- leftmost [superlative]",
        ),
        ("the stool on the far side", "target @ stool; stool -- backmost [superlative]"),
        ("the mug in the middle", "target @ mug; mug -- middle [superlative]"),
        ("the clock up high", "target @ clock; clock -- highest [superlative]"),
        ("the jar on the top shelf", "target @ jar; shelf -- highest [superlative]; jar -- on -- shelf"),
        ("the bowl closest to the viewer", "target @ bowl; bowl -- frontmost [superlative]"),
        # one anchor for two phrases
        (
            "the poster is above, and to the right of the bed",
            "target @ poster; poster -- right of -- bed; poster -- above -- bed",
        ),
        (
            "the stool opposite and farthest from the oven",
            "target @ stool; stool -- farthest from [superlative] -- oven; stool -- opposite -- oven",
        ),
    ],
)
def test_places(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("the sofa with a lamp to its left", "target @ sofa; lamp -- left of -- sofa"),
        ("the bed that has a rug on its right side", "target @ bed; rug -- right of -- bed"),
        ("the desk with a fan mounted on top", "target @ desk; fan -- on top of -- desk"),
        ("the table with two stools directly behind it", "target @ table; stool -- behind -- table"),
        ("the crib that has a teddy bear standing behind it", "target @ crib; teddy bear -- behind -- crib"),
        ("the chair with four legs", "target @ chair"),
        ("the counter with a few plates on it", "target @ counter; plate -- on -- counter"),
        # a "with" inside a "with": of the thing it follows
        (
            "the cabinet with a box with a blue lid on it",
            "target @ cabinet; box (blue) -- on -- cabinet",
        ),
        # what comes after the things' copula is said of the owner
        (
            "a rack with many coats is placed against the wall",
            "target @ rack; coat -- near -- rack; rack -- against -- wall",
        ),
        # a thing beside the entity, named after a copula: later relations are of that thing
        (
            "the lamp. to its left is a desk near the door",
            "target @ lamp; desk -- left of -- lamp; desk -- near -- door",
        ),
        ("the stool, on its right is a bin.", "target @ stool; bin -- right of -- stool"),
        (
            "there is a stool by the bar. directly in front is a crate.",
            "target @ stool; stool -- by -- bar; crate -- in front of -- stool",
        ),
        ("the stool on the right is red", "target @ stool (red); stool (red) -- rightmost [superlative]"),
        ("the stool on its own", "target @ stool; other stool -- !near -- stool"),
        # a thing said to be on "its" side is beside the target; in a chain, the target is on the anchor's side
        (
            "the shelf. the door is on its left and a crate is on its right.",
            "target @ shelf; door -- left of -- shelf; crate -- right of -- shelf",
        ),
        (
            "the stool is at the side of the bar to its right.",
            "target @ stool; stool -- beside -- bar; stool -- right of -- bar",
        ),
        # fastened to, hanging up: on
        ("the shelf is attached to the wall", "target @ shelf; shelf -- on -- wall"),
        ("a clock hanging up the wall", "target @ clock; clock -- on -- wall"),
        # a later sentence opening with a participle of the target
        ("it is a brown stool. straddled by a crate.", "target @ stool (brown); stool (brown) -- by -- crate"),
        ("there's a black stool here next to the bar", "target @ stool (black); stool (black) -- next to -- bar"),
        # the same wall as another thing: the wall that thing is by
        (
            "the clock on the same wall as the sink",
            "target @ clock; clock -- on -- wall; sink -- near -- wall",
        ),
        # "away from" measures the farthest; "facing away from" is its back to the thing: by it
        ("the stool away from the other stools", "target @ stool; stool -- farthest from [superlative] -- other stool"),
        ("the stool facing away from the bar", "target @ stool; stool -- near -- bar"),
        ("the stool is facing away.", "target @ stool"),
        # the target said again with a place word: "is an upper cabinet"
        ("the cabinet that is an upper cabinet", "target @ cabinet; cabinet -- highest [superlative]"),
        # "there is a X" in a later sentence brings in another one; a comparative anchor is that other one
        (
            "the office chair. there is a chair to the left.",
            "target @ office chair; other chair -- left of -- office chair",
        ),
        (
            "the shelf is left of a smaller shelf",
            "target @ shelf; other shelf -- smallest [superlative]; shelf -- left of -- other shelf",
        ),
        ("the very large table", "target @ table (large)"),
        # "these are": an opening like "this is"; "covering": by it; "floor to ceiling": how far it reaches
        ("these are grey crates. they are facing a bench.", "target @ crate (grey); crate (grey) -- facing -- bench"),
        (
            "the grey, floor to ceiling curtains covering the window",
            "target @ curtain (grey); curtain (grey) -- near -- window",
        ),
        # "but no X" goes on with the last "with", negated
        (
            "the shelf that has a vase on it, but no clock and no lamp",
            "target @ shelf; vase -- on -- shelf; clock -- !on -- shelf; lamp -- !on -- shelf",
        ),
    ],
)
def test_possession(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("the bin against the wall", "target @ bin; bin -- against -- wall"),
        ("the bin pushed up against the wall", "target @ bin; bin -- against -- wall"),
        ("the stool opposite the fridge", "target @ stool; stool -- opposite -- fridge"),
        ("the sofa across from the tv", "target @ sofa; sofa -- across from -- tv"),
        ("the shelf along the wall", "target @ shelf; shelf -- along -- wall"),
        ("the box touching the door", "target @ box; box -- touching -- door"),
        ("the chair facing the piano", "target @ chair; chair -- facing -- piano"),
        ("the cart ahead of the copier", "target @ cart; cart -- ahead of -- copier"),
        ("the man at the counter", "target @ man {agent}; man {agent} -- at -- counter"),
        ("the chair facing forward. it is by the desk.", "target @ chair; chair -- by -- desk"),
    ],
)
def test_relation_words(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("the stool is not standing at the bar", "target @ stool; stool -- !at -- bar"),
        ("the mug is on the shelf, not the desk", "target @ mug; mug -- on -- shelf; mug -- !on -- desk"),
        (
            "the plate that is not the one closest to the oven",
            "target @ plate; plate -- !closest to [superlative] -- oven",
        ),
        (
            "a towel on the rack. it is not the towels on the floor.",
            "target @ towel; towel -- on -- rack; towel -- !on -- floor",
        ),
        ("the lamp that is alone", "target @ lamp; other lamp -- !near -- lamp"),
        ("the correct box is the one by itself", "target @ box; other box -- !near -- box"),
        (
            "the crate farthest from the door by itself",
            "target @ crate; crate -- farthest from [superlative] -- door; other crate -- !near -- crate",
        ),
        ("the jar not contained in a crate", "target @ jar; jar -- !in -- crate"),
        # an adverb between "not" and the relation
        ("the jar not directly under the tap", "target @ jar; jar -- !under -- tap"),
        ("the jar that is not really near the tap", "target @ jar; jar -- !near -- tap"),
        # a thing brought in with "no" or "nothing": its relation to the target is denied
        ("there is no crate under this stool", "target @ stool; crate -- !under -- stool"),
        (
            "there is no rug along the wall behind this bench",
            "target @ bench; rug -- along -- wall; rug -- !behind -- bench",
        ),
        ("the shelf with nothing on it", "target @ shelf; object -- !on -- shelf"),
        # one of its own kind denied in a later sentence is another one, and "it" there is the target
        (
            "the stool is in the row. there are no stools to the right of it.",
            "target @ stool; other stool -- !right of -- stool",
        ),
        # denied after "and": only what is said of it from there on
        (
            "the stool. there is a stool to the left of it, and no stools to the right of it.",
            "target @ stool; other stool -- left of -- stool; other stool -- !right of -- stool",
        ),
    ],
)
def test_negation(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # an anchor of the target's own name is another entity of its kind, attributes kept
        ("the red cup. it is left of the green cup.", "target @ cup (red); cup (red) -- left of -- other cup (green)"),
        (
            "the tall lamp is behind the lamp with the vase",
            "target @ lamp (tall); lamp (tall) -- behind -- other lamp; vase -- near -- other lamp",
        ),
        (
            "the stool next to the stool that is tight against the bar",
            "target @ stool; stool -- next to -- other stool; other stool -- against -- bar",
        ),
        ("the plate between the other two", "target @ plate; plate -- between -- other plate & other plate"),
        (
            "the cushion on top of the ones by the window",
            "target @ cushion; cushion -- on top of -- other cushion; other cushion -- by -- window",
        ),
        # "it" in a later sentence is the target
        (
            "the lamp is on a desk. there is a cup in front of it.",
            "target @ lamp; lamp -- on -- desk; cup -- in front of -- lamp",
        ),
    ],
)
def test_reference(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("the bin on the right, when facing the sinks", "target @ bin; bin -- rightmost [superlative]; view @ -> sink"),
        (
            "When facing the row of three ovens, it is the oven on the far left.",
            "target @ oven; oven -- leftmost [superlative]; view @ -> oven",
        ),
        (
            "the pillows on the sofa, the left one",
            "target @ pillow; pillow -- on -- sofa; pillow -- leftmost [superlative]",
        ),
        ("the right side lamp on the desk", "target @ lamp; lamp -- rightmost [superlative]; lamp -- on -- desk"),
        (
            "The mugs are the green ones. When standing at the sink looking at the mugs, it is the middle one.",
            "target @ mug (green); mug (green) -- middle [superlative]; view @ sink -> mug (green)",
        ),
    ],
)
def test_viewpoints_and_collectives(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("the stool next to to the bar", "target @ stool; stool -- next to -- bar"),
        ("left mug on the tray", "target @ mug; mug -- leftmost [superlative]; mug -- on -- tray"),
        ("the small, fluffy blanket", "target @ blanket (fluffy, small)"),
        ("a brown wooden v shaped desk", "target @ desk (brown, v-shaped, wooden)"),
        ("the correct kettle on the stove", "target @ kettle; kettle -- on -- stove"),
        ("the cup near the laundry hamper", "target @ cup; cup -- near -- laundry hamper"),
        (
            "the coffee table far from the table",
            "target @ coffee table; coffee table -- farthest from [superlative] -- table",
        ),
        ("the man in red near the door", "target @ man {agent} (red); man {agent} (red) -- near -- door"),
        # modifiers run on to their noun, adverbs in "-ly" among them (one attribute with the word they
        # modify, unless that is a colour)
        ("the bin under the big swirly pink poster", "target @ bin; bin -- under -- poster (big, pink, swirly)"),
        ("the mug in the brightly lit cupboard", "target @ mug; mug -- in -- cupboard (brightly lit)"),
        ("the stool near the alone lamp", "target @ stool; stool -- near -- alone lamp"),  # before a noun: no "alone"
        # a number and a singular noun say how a thing is built; a plural says how many
        ("the 3 tier shelf by the sink", "target @ shelf; shelf -- by -- sink"),
        ("the two grey stools", "target @ stool (grey)"),
        # a direction word alone picks one of the kind just named
        ("facing the stools, right", "target @ stool; stool -- rightmost [superlative]; view @ -> stool"),
        ("facing the stools, right stool", "target @ stool; stool -- rightmost [superlative]; view @ -> stool"),
        (
            "the right-hand of the two side-by-side doors",
            "target @ side-by-side door; side-by-side door -- rightmost [superlative]",
        ),
        ("to the left of the sofa", "target @ sofa"),
        # a relation to all others of its kind is a superlative; a second anchor repeats the superlative
        ("the pillow that is above all other pillows", "target @ pillow; pillow -- highest [superlative]"),
        (
            "the stool closest to the bar and the door",
            "target @ stool; stool -- closest to [superlative] -- bar; stool -- closest to [superlative] -- door",
        ),
        # "another" alone is another of the subject's kind
        ("the stool that sits next to another", "target @ stool; stool -- next to -- other stool"),
        # "the closest" with nothing named to measure from: from where the speaker stands
        (
            "If you are standing at the bar, it is the closest stool.",
            "target @ stool; stool -- closest to [superlative] -- bar; view @ bar",
        ),
        # "if viewed from": where the viewer stands
        (
            "the bin. if viewed from the door, it is on the left",
            "target @ bin; bin -- leftmost [superlative]; view @ door",
        ),
        # a later sentence's other thing on a bare side: beside the target
        ("the door. there is a crate to the left.", "target @ door; crate -- left of -- door"),
        # a direction before "side of" belongs to the relation, not to a rank
        (
            "the first stool on the left side of the bar",
            "target @ stool; stool -- on the left side of -- bar",
        ),
        # a back to an entity: the viewer stands there
        (
            "If your back is against the window, the stool on the left",
            "target @ stool; stool -- leftmost [superlative]; view @ window",
        ),
        (
            "the crate right of the bar, when one's back is to the bar",
            "target @ crate; crate -- right of -- bar; view @ bar",
        ),
        (
            "facing the front parts of the stools, the left one",
            "target @ stool; stool -- leftmost [superlative]; view @ -> stool",
        ),
        # a rank measured from an anchor
        ("the stool second closest to the bar", "target @ stool; stool -- second closest to [superlative] -- bar"),
        ("the second closest stool to the bar", "target @ stool; stool -- second closest to [superlative] -- bar"),
        (
            "the stool is the second closest one to the bar",
            "target @ stool; stool -- second closest to [superlative] -- bar",
        ),
        ("the second stool from the door", "target @ stool; stool -- second closest to [superlative] -- door"),
        ("the stool is the third one from the left", "target @ stool; stool -- third leftmost [superlative]"),
        (
            "the crate at the 2nd shelf from the window",
            "target @ crate; shelf -- second closest to [superlative] -- window; crate -- at -- shelf",
        ),
        # a part of the anchor of a superlative: measured to the whole
        (
            "the stool closest to the foot of the bed",
            "target @ stool; stool -- closest to the foot of [superlative] -- bed",
        ),
        (
            "the stool closest to the corner of the room",
            "target @ stool; stool -- closest to the corner of [superlative] -- room {region}",
        ),
        (  # a part picked by a direction or distance is measured to the whole, as before
            "the stool closest to the far side of the room",
            "target @ stool; stool -- closest to [superlative] -- room {region}",
        ),
        ("the two bar stools", "target @ bar stool"),
        # a compound adjective written without its hyphen
        (
            "the wall mounted mirror above the sink",
            "target @ wall mounted mirror; wall mounted mirror -- above -- sink",
        ),
        # an ordinal before a relation to an anchor counts outward from that anchor
        (
            "the 2nd crate behind the sofa",
            "target @ crate; crate -- behind -- sofa; crate -- second closest to [superlative] -- sofa",
        ),
        (
            "the third red mug by the tap",
            "target @ mug (red); mug (red) -- by -- tap; mug (red) -- third closest to [superlative] -- tap",
        ),
        ("the second drawer of the dresser", "target @ second drawer; second drawer -- in -- dresser"),
        # "it's" for "its" after a preposition
        ("a stool with a crate on it's left", "target @ stool; crate -- left of -- stool"),
        ("a stool. a crate is to it's right side.", "target @ stool; crate -- right of -- stool"),
        # how a rank is counted
        ("the second stool counting from the left", "target @ stool; stool -- second leftmost [superlative]"),
        ("the first stool from left to right", "target @ stool; stool -- leftmost [superlative]"),
    ],
)
def test_typos_and_adjectives(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


def test_a_bracketed_aside_is_reported_not_read() -> None:
    report = read_query("the lower [bottom/behind] pillow on the left (AKA cushion)")
    assert report.graph == parse_dsl(
        "target @ pillow; pillow -- lowest [superlative]; pillow -- leftmost [superlative]"
    )
    assert report.unread == ("aside '[bottom/behind]'", "aside '(AKA cushion)'")
    assert read_query("(the pillow)").graph == parse_dsl("target @ pillow")  # nothing but an aside: read it


def test_what_a_later_sentence_could_not_attach_is_reported() -> None:
    report = read_query("the bench. there is a cat on the sofa.")
    assert any("cat" in item for item in report.unread)


ROOM = SceneVocabulary(
    objects=frozenset(
        {"armchair", "bookcase", "lamp", "stand", "lamp stand", "can", "desk", "wastebasket", "waste bin", "sink"}
        | {"kitchen cabinet", "kitchen cabinets"}
    )
)


@pytest.mark.parametrize(
    "text, expected",
    [
        # a misspelt word read as the scene's word; an English word is never respelt
        ("the armchiar by the lamp", "target @ armchair; armchair -- by -- lamp"),
        ("the lamp on the dsk", "target @ lamp; lamp -- on -- desk"),
        ("the bookcsae next to the wastebasket", "target @ bookcase; bookcase -- next to -- wastebasket"),
        ("the wastebin under the sink", "target @ waste bin; waste bin -- under -- sink"),
        ("the lamp by the disk", "target @ lamp; lamp -- by -- disk"),
        # words that usually glue a clause, as nouns the scene holds
        ("the stand is metal. it is left of the desk.", "target @ stand (metal); stand (metal) -- left of -- desk"),
        ("an aluminium can on the desk", "target @ can (aluminium); can (aluminium) -- on -- desk"),
        ("the lamp can be seen on the desk", "target @ lamp; lamp -- on -- desk"),
        ("a handle can be seen on the desk", "target @ handle; handle -- on -- desk"),
        # the scene's plural label is meant by the plural, with or without adjectives before it
        ("the kitchen cabinets by the sink", "target @ kitchen cabinets; kitchen cabinets -- by -- sink"),
        ("there are tall white kitchen cabinets", "target @ kitchen cabinets (tall, white)"),
        ("the white kitchen cabinet", "target @ kitchen cabinet (white)"),
        # a phrase the tagger cut early runs on to the scene's name
        ("the blue or teal looking armchair", "target @ armchair (blue, teal)"),
        ("the far wider bookcase", "target @ bookcase; bookcase -- widest [superlative]"),
        ("Lone pair of armchairs by the sink", "target @ armchair; armchair -- by -- sink"),
        (
            "the plastic and metal desk by the sink",
            "target @ desk (metal, plastic); desk (metal, plastic) -- by -- sink",
        ),
        ("a u-shaped dark red and white armchair", "target @ armchair (dark red, u-shaped, white)"),
        ("the mug between the jug and lamp", "target @ mug; mug -- between -- jug & lamp"),
        # the target named again by the first word of its name, when the scene has no such thing
        ("the waste bin. the waste is by the sink.", "target @ waste bin; waste bin -- by -- sink"),
        ("the lamp stand. the lamp is on it.", "target @ lamp stand; lamp -- on -- lamp stand"),
        # a first name that is no kind of thing in the room is renamed by what it turns out to be
        (
            "the object is a jumble by the sink. it also appears to be a desk.",
            "target @ desk; desk -- by -- sink",
        ),
        ("the armchair is by the sink. it also appears to be a desk.", "target @ armchair; armchair -- by -- sink"),
    ],
)
def test_names_read_against_the_scene(text: str, expected: str) -> None:
    assert read_query(text, ROOM).graph == parse_dsl(expected), text


@pytest.mark.parametrize(
    "text, expected",
    [
        # a selection phrase after the scene is set names the target; what came before is context
        (
            "On the shelf with a clock on the same wall, choose the vase on the left.",
            "target @ vase; vase -- leftmost [superlative]; vase -- on -- shelf; clock -- on -- wall",
        ),
        (
            "Look at the two stools by the bar. You want the plant to the right.",
            "target @ plant; plant -- rightmost [superlative]",
        ),
        ("choose the lamp by the sofa", "target @ lamp; lamp -- by -- sofa"),
        # "of" opening a group is no "if"; "this stool" is no "this is"
        (
            "Of the two stools by the bar, this stool is closest to the door.",
            "target @ stool; stool -- by -- bar; stool -- closest to [superlative] -- door",
        ),
        (
            "If you are washing up at the sink its the towel on the left",
            "target @ towel; towel -- leftmost [superlative]",
        ),
        # a viewer clause before the selection phrase ends at its comma, whatever it names
        (
            "When you enter the study through the hall, you will find the easel on your right",
            "target @ easel; easel -- rightmost [superlative]; view @ hall {region}",
        ),
        # "it is the X" in a later sentence names the target when X is another kind of thing
        (
            "There is a sofa between two lamps. It is the lamp on the left.",
            "target @ lamp; sofa -- between -- lamp & lamp; lamp -- leftmost [superlative]",
        ),
        ("the stool is red. it is a small seat by the bar.", "target @ stool (red); stool (red) -- by -- bar"),
        (
            "this is a grey stool. it is the second from the left.",
            "target @ stool (grey); stool (grey) -- second leftmost [superlative]",
        ),
        ("the mug is by the sink. it is the white mug.", "target @ mug (white); mug (white) -- by -- sink"),
        # a place without an anchor, said with "your" or a superlative
        ("the vase on your left", "target @ vase; vase -- leftmost [superlative]"),
        (
            "the vase on the right, not the vase to your left",
            "target @ vase; vase -- rightmost [superlative]; vase -- !leftmost [superlative]",
        ),
        ("the far left of the four lamps", "target @ lamp; lamp -- leftmost [superlative]"),
        ("the table with five chairs around it", "target @ table; chair -- around -- table"),
        # the rank after the name; what is sought, said in a relative clause
        (
            "facing the sink it is the towel 2nd from the right",
            "target @ towel; towel -- second rightmost [superlative]; view @ -> sink",
        ),
        ("the mug you want to pick is on the left.", "target @ mug; mug -- leftmost [superlative]"),
        # facing a place with things on it, the things are what is picked
        (
            "Facing the shelf with vases on it, it is on the top right.",
            "target @ vase; vase -- highest [superlative]; vase -- rightmost [superlative]; view @ -> shelf",
        ),
        # a viewer clause whose entity has relations of its own
        (
            "Facing the sofa between the lamps, the lamp on the left.",
            "target @ lamp; lamp -- leftmost [superlative]; view @ -> sofa",
        ),
        # an ordinal with no noun is one of the kind in view
        (
            "facing the stools, pick the third from the right.",
            "target @ stool; stool -- third rightmost [superlative]; view @ -> stool",
        ),
        (
            "this is a grey stool. it is on the rightmost side.",
            "target @ stool (grey); stool (grey) -- rightmost [superlative]",
        ),
    ],
)
def test_what_the_speaker_picks(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # a part or a quality of the entity says what the entity is like, and is no entity itself
        ("the stool with a red seat", "target @ stool (red)"),
        ("a desk with a glass top by the lamp", "target @ desk (glass); desk (glass) -- by -- lamp"),
        (
            "the stool has a light green color. it is by the bar.",
            "target @ stool (light green); stool (light green) -- by -- bar",
        ),
        ("the stool with three legs", "target @ stool"),
        ("the stool without a bag on it", "target @ stool; bag -- !on -- stool"),
    ],
)
def test_parts_and_qualities_describe_the_entity(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # place words before a noun rank it among its kind; "front" or "back" alone stays in the name
        ("the upper vent", "target @ vent; vent -- highest [superlative]"),
        (
            "the back left speaker",
            "target @ speaker; speaker -- leftmost [superlative]; speaker -- backmost [superlative]",
        ),
        ("the front door", "target @ front door"),
        # a bare collective noun is the others of the thing's kind
        ("the stool in the middle of the group", "target @ stool; stool -- middle [superlative]"),
        ("the stool at the end of the row", "target @ stool; stool -- at the end of -- other stool"),
        ("the plate on top of the stack", "target @ plate; plate -- highest [superlative]"),
        ("the stool in the centre of the three", "target @ stool; stool -- middle [superlative]"),
        ("the centre stool", "target @ stool; stool -- middle [superlative]"),
        ("the stool in the center of the hall", "target @ stool; stool -- in the center of -- hall {region}"),
        # "furthest left" with no anchor is the leftmost, beside an anchored superlative
        (
            "a stool. it is furthest left and closest to the bar.",
            "target @ stool; stool -- leftmost [superlative]; stool -- closest to [superlative] -- bar",
        ),
        ("the stool in a row of stools by the bar", "target @ stool; stool -- by -- bar"),
        ("the rows of stools by the bar", "target @ stool; stool -- by -- bar"),
        # a relation to the others of the target's kind is the target's, wherever the chain has got to
        (
            "the mug on the shelf that is next to the other three mugs",
            "target @ mug; mug -- on -- shelf; mug -- next to -- other mug",
        ),
        ("two sets of glass doors on the wall", "target @ door (glass); door (glass) -- on -- wall"),
        ("the stool NOT butted up against the bar", "target @ stool; stool -- !against -- bar"),
        (
            "the cup on top of the ones by the sink",
            "target @ cup; cup -- on top of -- other cup; other cup -- by -- sink",
        ),
    ],
)
def test_places_among_its_kind(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # a fronted place with the kind picked from: "the one" is of that kind, on that place
        (
            "On the shelf with three vases, it is the one on the left.",
            "target @ vase; vase -- on -- shelf; vase -- leftmost [superlative]",
        ),
        (
            "Beside the bed with two lamps standing on the floor, the lamp on the right.",
            "target @ lamp; lamp -- beside -- bed; lamp -- on -- floor; lamp -- rightmost [superlative]",
        ),
        # a group clause with relations of its own
        (
            "Of the three stools by the bar, it is the one closest to the door",
            "target @ stool; stool -- by -- bar; stool -- closest to [superlative] -- door",
        ),
        # a group clause ending at a selection phrase, with its superlative
        (
            "Of the four tallest lamps in a row by the bed select the middle one.",
            "target @ lamp; lamp -- tallest [superlative]; lamp -- middle [superlative]; lamp -- by -- bed",
        ),
        (
            "There are three vases on the shelf, you need to select the top vase.",
            "target @ vase; vase -- highest [superlative]; vase -- on -- shelf",
        ),
        # "there is ... this X": the X is meant
        ("There are two bags next to this sofa.", "target @ sofa; bag -- next to -- sofa"),
        ("there is a grey stool. this stool is by the bar.", "target @ stool (grey); stool (grey) -- by -- bar"),
        (
            "there is a stool by the bar. it is near that wall.",
            "target @ stool; stool -- by -- bar; stool -- near -- wall",
        ),
        # a later "the object is the X" says what was meant
        (
            "there is a sofa in the den. the marked object is the grey cushion on the sofa.",
            "target @ cushion (grey); sofa -- in -- den {region}; cushion (grey) -- on -- sofa",
        ),
        ("the stool. the item is the stool by the bar.", "target @ stool; stool -- by -- bar"),
        # a place opening with the things it holds, then "the one" picked from them
        (
            "The shelf with three vases, the tallest one.",
            "target @ vase; vase -- tallest [superlative]; vase -- near -- shelf",
        ),
        (
            "The wall with two clocks, it is the one on the left.",
            "target @ clock; clock -- on -- wall; clock -- leftmost [superlative]",
        ),
        ("The end with two stools, the smaller one", "target @ stool; stool -- smallest [superlative]"),
        ("The shelf with the vase, near the sink", "target @ shelf; vase -- near -- shelf; shelf -- near -- sink"),
        # how a group stands says nothing of one member
        ("Of the two stools side by side, the one on the right", "target @ stool; stool -- rightmost [superlative]"),
        (
            "On the wall with two clocks next to each other, the larger one",
            "target @ clock; clock -- largest [superlative]; clock -- on -- wall",
        ),
        ("Two lamps are side by side on the desk", "target @ lamp; lamp -- on -- desk"),
    ],
)
def test_the_kind_picked_from(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # relations first, then a copula or placement verb, then the target
        ("To the left of the sofa is a lamp.", "target @ lamp; lamp -- left of -- sofa"),
        ("next to the fridge sits a small bin", "target @ bin (small); bin (small) -- next to -- fridge"),
        (
            "Hanging on the back wall and to the right of the desk is a clock.",
            "target @ clock; clock -- on -- back wall; clock -- right of -- desk",
        ),
        ("to the left of the sofa", "target @ sofa"),  # no copula: the place names the target's anchor only
        # a chain of places before the copula: each relation of the anchor before it
        (
            "in front of the desk by the window is a stool",
            "target @ stool; stool -- in front of -- desk; desk -- by -- window",
        ),
        # fronted relations in a chain, up to the comma
        (
            "By the heater to the left of the desk, the bin behind the chair",
            "target @ bin; bin -- by -- heater; bin -- left of -- desk; bin -- behind -- chair",
        ),
        # how an attribute is said after it
        (
            "the crates are square in shape and under the bench",
            "target @ crate (square); crate (square) -- under -- bench",
        ),
        ("the rug is striped in pattern", "target @ rug (striped)"),
        # a part's size is not the entity's, its colour is
        ("the door with the big handle", "target @ door"),
        ("the stool with the brass seat", "target @ stool (brass)"),
        ("the door with the brass handle", "target @ door"),  # a minor part's colour or material is its own
        ("the laptop has a silver body and a black screen", "target @ laptop (black, silver)"),
    ],
)
def test_the_target_named_last(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


def test_on_the_right_to_is_right_of(parser: OfflineParser) -> None:
    from ovsg.spatial.keywords import base_relations_of

    graph = parser.parse("the bin on the right to the sofa")
    assert [(e.subject.name, e.object.name if e.object else None) for e in graph.edges] == [("bin", "sofa")]
    assert base_relations_of(graph.edges[0].phrase) == base_relations_of("right of")


@pytest.mark.parametrize(
    "text, expected",
    [
        # one of a group is one of its kind
        ("one of the stools sits by the bar", "target @ stool; stool -- by -- bar"),
        ("one of several lamps is next to the bed", "target @ lamp; lamp -- next to -- bed"),
        ("it is one of the stools at the counter", "target @ stool; stool -- at -- counter"),
        # where a part of a thing is, the thing is
        ("the back of the sofa is against the wall", "target @ sofa; sofa -- against -- wall"),
        ("a red sofa. the side of it is by the window.", "target @ sofa (red); sofa (red) -- by -- window"),
        # verbs of place
        # "with its back to" is said of the thing described, wherever the chain has got to
        (
            "a stool. it is at the corner of the bar with its back to the wall.",
            "target @ stool; stool -- at the corner of -- bar; stool -- near -- wall",
        ),
        # how a thing is put, then where; "where X is" is X
        ("the board has a map drawn on it", "target @ board; map -- on -- board"),
        ("the stool near where the crate is kept", "target @ stool; stool -- near -- crate"),
        ("the stool sits before the bar", "target @ stool; stool -- in front of -- bar"),
        ("the stools surrounding the bar", "target @ stool; stool -- around -- bar"),
        ("the bar is surrounded by stools", "target @ bar; stool -- around -- bar"),
        ("the bar. it is surrounded by stools.", "target @ bar; stool -- around -- bar"),
        ("the cabinets lining the wall", "target @ cabinet; cabinet -- along -- wall"),
        # a capital after a determiner is a kind, not a person; a person after a noun the tagger misreads
        ("the Towel by the Toilet", "target @ towel; towel -- by -- toilet"),
        ("the chair next to Bob", "target @ chair; chair -- next to -- bob {agent}"),
        ("the mug below Shelves", "target @ mug; mug -- below -- shelf"),
        # "high" or "low" before the thing's place says where it is among its kind, not what it is called
        ("the lamp high on the wall", "target @ lamp; lamp -- highest [superlative]; lamp -- on -- wall"),
        ("the lamp is high", "target @ lamp (high)"),
        ("the crate far left of the door", "target @ crate; crate -- left of -- door"),
        ("the mug Anna likes", "target @ mug; anna {agent} -- like [abstract] -- mug"),
        # "it" is never a person; "the scene" is the room shown
        (
            "the mug on the shelf by Anna, left of it",
            "target @ mug; mug -- on -- shelf; shelf -- by -- anna {agent}; mug -- left of -- shelf",
        ),
        ("the crate on the left of the scene", "target @ crate; crate -- on the left of -- scene {region}"),
        (
            "if you stood at the door, the stool on the left",
            "target @ stool; stool -- leftmost [superlative]; view @ door",
        ),
        # how a thing is turned is not where it is; the ones it is picked from are no anchor; what it is made of
        ("the armchair is facing to the right. it is by the lamp.", "target @ armchair; armchair -- by -- lamp"),
        ("the stool is the leftmost one out of the four stools", "target @ stool; stool -- leftmost [superlative]"),
        ("the crate is made out of wood", "target @ crate (wood)"),
        ("a crate made of tin by the door", "target @ crate (tin); crate (tin) -- by -- door"),
        ("the second stool down from the left", "target @ stool; stool -- second leftmost [superlative]"),
        # the target named again after a comma with its place
        ("crate by the sink, bottom crate", "target @ crate; crate -- by -- sink; crate -- lowest [superlative]"),
        ("the mug by the kettle, top one", "target @ mug; mug -- by -- kettle; mug -- highest [superlative]"),
        # misspelt colour and size words are still what the thing is like
        ("the bronw stool", "target @ stool (brown)"),
        ("a lond blakc bench", "target @ bench (black, long)"),
        # which way one turns is no entity faced
        ("when you walk in the door, look to your right: the lamp", "target @ lamp; view @ door"),
        # a back turned to a thing is beside it
        ("the stool with its back to the tall shelf", "target @ stool; stool -- near -- shelf (tall)"),
        # where one comes in is where one stands, said after the target too ("as the sofa" is no viewer)
        ("the lamp on the left as you walk in the door", "target @ lamp; lamp -- leftmost [superlative]; view @ door"),
        ("the lamp on the same wall as the sofa", "target @ lamp; lamp -- on -- wall; sofa -- near -- wall"),
        (
            "when you walk in from the hall door, the lamp on the left",
            "target @ lamp; lamp -- leftmost [superlative]; view @ hall door",
        ),
        (
            "coming through the door, it is the stool on the right",
            "target @ stool; stool -- rightmost [superlative]; view @ door",
        ),
        # the closest on one side of an anchor
        (
            "the mat closest to the left of the sink",
            "target @ mat; mat -- closest to [superlative] -- sink; mat -- left of -- sink",
        ),
        (
            "the closest mat to the right of the sink",
            "target @ mat; mat -- closest to [superlative] -- sink; mat -- right of -- sink",
        ),
        ("the nearest Kettle to the stove", "target @ kettle; kettle -- nearest to [superlative] -- stove"),
    ],
)
def test_members_parts_and_placing_verbs(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        # a later sentence that opens with a relation is about the target, whatever word opens it
        (
            "there is a green crate. to the right of the sofa.",
            "target @ crate (green); crate (green) -- right of -- sofa",
        ),
        ("the crate. to the left of stools.", "target @ crate; crate -- left of -- stool"),
        # a relation, its anchor, then ", there is" and what stands there
        (
            "a crate is by the sofa. to the right of it, there is a lamp.",
            "target @ crate; crate -- by -- sofa; lamp -- right of -- crate",
        ),
        ("to the left of the sofa, there is a lamp", "target @ lamp; lamp -- left of -- sofa"),
        ("the crate. to the left was a lamp.", "target @ crate; lamp -- left of -- crate"),
        # a bare side is the target's side, not an anchor named "front"
        (
            "the crate is on the bench. in front, there is a stool.",
            "target @ crate; crate -- on -- bench; stool -- in front of -- crate",
        ),
        # "can be seen" presents a thing as "there is" does; "can" there is no (trash) can
        ("the sofa. a lamp can be seen behind the sofa.", "target @ sofa; lamp -- behind -- sofa"),
        ("the sofa. behind it a lamp can also be seen.", "target @ sofa; lamp -- behind -- sofa"),
        ("a kettle can be seen on the stove", "target @ kettle; kettle -- on -- stove"),
        ("the sofa. in front of the sofa a stool is also there.", "target @ sofa; stool -- in front of -- sofa"),
        ("the sofa. behind it a lamp is placed.", "target @ sofa; lamp -- behind -- sofa"),
        # "that" after the relation is the thing named last when no clause follows it as a determiner
        (
            "the sofa is by the bench. behind that is a lamp.",
            "target @ sofa; sofa -- by -- bench; lamp -- behind -- bench",
        ),
        (
            "the sofa is by the bench. behind that white lamps can be seen.",
            "target @ sofa; sofa -- by -- bench; lamp (white) -- behind -- bench",
        ),
        ("the sofa. behind that lamp is a stool.", "target @ sofa; stool -- behind -- lamp"),
        # a new clause after "and" is about its own subject, and a bare side there is beside the target
        (
            "the lamp is on the right, and the stool is on the left",
            "target @ lamp; lamp -- rightmost [superlative]; stool -- left of -- lamp",
        ),
        # what a shape is like, the entity is; how a thing is angled is no place; an arrangement of X is X
        ("the crate is shaped like a rectangular prism", "target @ crate (rectangular)"),
        ("this is a crate. it sets against the wall.", "target @ crate; crate -- against -- wall"),
        # "parallel / perpendicular to" is beside it; "the stack of two" is a group of the target's kind
        ("the bench parallel to the sofa", "target @ bench; bench -- parallel to -- sofa"),
        ("it's the top crate in the stack of two", "target @ crate; crate -- highest [superlative]"),
        ("the lamp is on the desk, angled to the left", "target @ lamp; lamp -- on -- desk"),
        ("the bench is part of a long arrangement of benches", "target @ bench"),
        # a later "of the X(s), it is the one ..." picks the target from its own kind
        (
            "the red stool. of the stools in the bar, it is the one in front of the shelf.",
            "target @ stool (red); stool (red) -- in -- bar; stool (red) -- in front of -- shelf",
        ),
        # a hedge names the thing all the same
        ("the bench with what looks like plants on it", "target @ bench; plant -- on -- bench"),
        ("the shelf with something that appears to be a box on it", "target @ shelf; box -- on -- shelf"),
        # an ordinal waits for the relation after the target, not one fronted before it
        (
            "by the heater, the 2nd bin behind the chair",
            "target @ bin; bin -- by -- heater; bin -- behind -- chair;"
            " bin -- second closest to [superlative] -- chair",
        ),
        # the target named again with its words run together
        (
            "the night stand is by the bed. a lamp is on this nightstand.",
            "target @ night stand; night stand -- by -- bed; lamp -- on -- night stand",
        ),
        # a compass direction says only that it is beside the anchor (the scene has no north)
        ("the lamp is east of the bed", "target @ lamp; lamp -- near -- bed"),
        # hyphened colour words are colours
        ("the cream-colored mat", "target @ mat (cream)"),
        ("the light-brown mat", "target @ mat (light brown)"),
        ("the blue-green mat", "target @ mat (blue, green)"),
        # less common colour names and "-ish" colours are colours; "-less" words say what a thing is like
        ("the mauve mat", "target @ mat (mauve)"),
        ("a greyish mat", "target @ mat (greyish)"),
        ("the arm-less stool", "target @ stool (arm-less)"),
        # colour said as a noun; adjectives listed with commas and "and"
        ("the crate is the color green", "target @ crate (green)"),
        ("the rug is small, square, and tan", "target @ rug (small, square, tan)"),
        ("the big, brown, round rug", "target @ rug (big, brown, round)"),
        # "a similar X" is another X
        ("the crate is left of a similar crate", "target @ crate; crate -- left of -- other crate"),
        # "its" opening a sentence is written for "it's"; "its" before a noun is the possessive
        ("this is a crate. its white and green.", "target @ crate (green, white)"),
        ("this is a crate. its lid is by the sofa.", "target @ crate; crate -- by -- sofa"),
        # an aside that says which way a rank is counted is read; a host said before "mounted" is where
        (
            "the first crate (from left to right) by the sofa",
            "target @ crate; crate -- leftmost [superlative]; crate -- by -- sofa",
        ),
        ("the second crate ( right to left)", "target @ crate; crate -- second rightmost [superlative]"),
        ("the crate (on the left) by the sofa", "target @ crate; crate -- by -- sofa"),
        ("the clock is wall mounted.", "target @ clock; clock -- on -- wall"),
        ("the clock is wall-mounted above the sofa", "target @ clock; clock -- on -- wall; clock -- above -- sofa"),
        ("a wall mounted clock above the sofa", "target @ wall mounted clock; wall mounted clock -- above -- sofa"),
        ("the mat that is seated at the foot of the bed", "target @ mat; mat -- at the foot of -- bed"),
        # a target that names no kind is named by a later "it is a X", with all that was said of it
        ("the object is on the sofa. it is a crate.", "target @ crate; crate -- on -- sofa"),
        (
            "the white item is by the sofa. it is a small crate.",
            "target @ crate (small, white); crate (small, white) -- by -- sofa",
        ),
        ("the object is next to a crate. it is a crate.", "target @ crate; crate -- next to -- other crate"),
        ("this is a crate. it is a small box.", "target @ crate (small)"),
        # a description that opens with "it is <relation>" is about a thing named later, or never
        ("it is on the sofa. it is a black crate.", "target @ crate (black); crate (black) -- on -- sofa"),
        ("it is hung on the wall above the sofa.", "target @ object; object -- on -- wall; object -- above -- sofa"),
        (
            "it is wall mounted. under it a sofa can be seen.",
            "target @ object; object -- on -- wall; sofa -- under -- object",
        ),
        # "not any of the ones" is "not the ones"; a wall "with" things has them on it, unless they are placed
        (
            "the crate on the wall, not any of the ones on the shelf.",
            "target @ crate; crate -- on -- wall; crate -- !on -- shelf",
        ),
        (
            "the sofa opposite the wall with the pictures",
            "target @ sofa; sofa -- opposite -- wall; picture -- near -- wall",
        ),
        (
            "the sofa is against a wall with a crate to its left.",
            "target @ sofa; sofa -- against -- wall; crate -- left of -- sofa",
        ),
        (
            "the sofa against the wall with a crate sitting in front of it",
            "target @ sofa; sofa -- against -- wall; crate -- in front of -- sofa",
        ),
        # "in the middle of a row of" its own kind is the middle one; "pulled up to" is at; "rainbow" is a colour
        (
            "there is a white crate. it is in the middle of a row of crates on the sofa.",
            "target @ crate (white); crate (white) -- middle [superlative]; crate (white) -- on -- sofa",
        ),
        ("the crate is in the middle of a row of crates", "target @ crate; crate -- middle [superlative]"),
        ("the stool in the middle of the two sofas", "target @ stool; stool -- between -- sofa & sofa"),
        ("the stool pulled up to the bar", "target @ stool; stool -- at -- bar"),
        ("these crates are toward the middle of the long row.", "target @ crate; crate -- middle [superlative]"),
        ("the small, rainbow mat", "target @ mat (rainbow, small)"),
        # a shape word after a copula is what the thing is like, even where the tagger took it for an adverb
        ("the ottoman. it is square shaped.", "target @ ottoman (square-shaped)"),
        # a part of an anchor may be told apart by "outer", "inner", "opposite"
        ("the stool at the outer corner of the table", "target @ stool; stool -- at the outer corner of -- table"),
        ("the stool on the opposite side of the table", "target @ stool; stool -- on the opposite side of -- table"),
        # "with a Y <relation> it" where Y is of the target's kind is another one, placed by the target;
        # "on one wall" is on a wall
        ("the crate, with a crate to the right of it.", "target @ crate; other crate -- right of -- crate"),
        ("the crate with one crate on top of it", "target @ crate; other crate -- on top of -- crate"),
        ("the crate on one wall", "target @ crate; crate -- on -- wall"),
        # one comes down or up the stairs to stand at them; a turn after it is reported, not read
        (
            "if you come down the stairs, the crate is under the window",
            "target @ crate; crate -- under -- window; view @ stairs",
        ),
        (
            "the crate. if you come down the stairs and turn left the crate is under the window.",
            "target @ crate; crate -- under -- window; view @ stairs",
        ),
        # one comes in where one enters a room through; a second viewer clause that names nothing says no more
        (
            "if you were to enter the room through the double doors, choose the crate to the right when you walk in.",
            "target @ crate; crate -- rightmost [superlative]; view @ door (double)",
        ),
        (
            "when you enter the kitchen from the hallway, the crate on the left",
            "target @ crate; crate -- leftmost [superlative]; view @ hallway {region}",
        ),
        # when no sentence has the shape of a description, the sentences after the one whose first thing
        # named is taken for the target are still read as about it
        (
            "under the wooden crate and chairs. it is by the sofa.",
            "target @ crate (wooden); crate (wooden) -- by -- sofa",
        ),
        # "furthest on / to the left" is the leftmost; "of" an anchor after it, left of that anchor too
        (
            "the crate is against the wall. it is the one furthest on the left.",
            "target @ crate; crate -- against -- wall; crate -- leftmost [superlative]",
        ),
        (
            "the crate furthest to the right of the sofa",
            "target @ crate; crate -- rightmost [superlative]; crate -- right of -- sofa",
        ),
        ("the crate furthest to the left of the two crates", "target @ crate; crate -- leftmost [superlative]"),
        # a part of the anchor just named is a part of that anchor, not of another of its kind
        (
            "a stool is under a table at the head of the table.",
            "target @ stool; stool -- under -- table; stool -- at the head of -- table",
        ),
        (
            "the lamp on the table next to the table",
            "target @ lamp; lamp -- on -- table; table -- next to -- other table",
        ),
        # where a part of the target is ("the chair's back"), the target is
        ("this is a crate. the crate's side is against the wall.", "target @ crate; crate -- against -- wall"),
        # a word mistyped as another word, told by the word after it
        ("the crate closes to the sofa", "target @ crate; crate -- closest to [superlative] -- sofa"),
        ("the crate is closed to the sofa", "target @ crate; crate -- close to -- sofa"),
        ("the crate is a the corner of the sofa", "target @ crate; crate -- at the corner of -- sofa"),
        ("the closet to the left of the sofa", "target @ closet; closet -- left of -- sofa"),
        # a later sentence may name the target by the word its one-word name is built on
        (
            "the little armchair. the chair is in the corner.",
            "target @ armchair (little); armchair (little) -- in -- corner {region}",
        ),
        ("the armchair is next to the chair", "target @ armchair; armchair -- next to -- chair"),
        # what the viewer faces may be placed by a relation of its own
        (
            "facing the sofa by the window, the crate on the right",
            "target @ crate; sofa -- by -- window; crate -- rightmost [superlative]; view @ -> sofa",
        ),
        (
            "the crate on the right, facing the wall with two crates on it.",
            "target @ crate; crate -- rightmost [superlative]; crate -- on -- wall; view @ -> wall",
        ),
        # "all the way" says how far, which the place after it says already
        ("the crate all the way on the right", "target @ crate; crate -- rightmost [superlative]"),
        ("the crate is all the way to the left of the sofa", "target @ crate; crate -- left of -- sofa"),
        # a viewer facing "them" faces the kind just named; facing "it", the thing just named
        (
            "the right-hand of the two crates, when facing them.",
            "target @ crate; crate -- rightmost [superlative]; view @ -> crate",
        ),
        (
            "the crate right of the sofa if you were facing it",
            "target @ crate; crate -- right of -- sofa; view @ -> sofa",
        ),
        # "and there is a Y <relation> it" brings in Y, placed by the target
        (
            "the crate is black and there is a lamp directly above it.",
            "target @ crate (black); lamp -- above -- crate (black)",
        ),
        (
            "the crate is by the sofa, and there is a lamp sitting on it.",
            "target @ crate; crate -- by -- sofa; lamp -- on -- crate",
        ),
        (
            "the crate is by the sofa and there is a crate to the left of it",
            "target @ crate; crate -- by -- sofa; other crate -- left of -- crate",
        ),
        # "one" before modifiers and a noun is a determiner
        (
            "this is one large gray crate by the sofa.",
            "target @ crate (gray, large); crate (gray, large) -- by -- sofa",
        ),
        # after a copula, colour, size and shape words say what the thing is like, not what it is
        ("this item is tall and narrow.", "target @ item (narrow, tall)"),
        ("it is tall and thin. it is next to the sofa.", "target @ object (tall, thin); object -- next to -- sofa"),
        ("it is white and square. it is a crate.", "target @ crate (square, white)"),
        (
            "this is rectangular and is in front of the sofa.",
            "target @ object (rectangular); object (rectangular) -- in front of -- sofa",
        ),
        ("the white square on the wall", "target @ square (white); square -- on -- wall"),
        # a word that usually glues a clause is a noun after adjectives
        (
            "a dark brown rectangular stand by the sofa.",
            "target @ stand (dark brown, rectangular); stand (dark brown, rectangular) -- by -- sofa",
        ),
        # a part named with the target's name is the target's ("the crate top is white")
        ("a long black crate. the crate top is white.", "target @ crate (black, long, white)"),
        ("the lamp is on the crate. the crate top is white.", "target @ lamp; lamp -- on -- crate"),
        # a later sentence opening with "not" denies what it says of the target's kind
        (
            "The crate nearest the window. NOT the crate that is between the two sofas.",
            "target @ crate; crate -- nearest to [superlative] -- window; crate -- !between -- sofa & sofa",
        ),
        (
            "The crate by the sofa. Not the one on the shelf.",
            "target @ crate; crate -- by -- sofa; crate -- !on -- shelf",
        ),
        (
            "the crate by the sofa, not the crate that is next to the door",
            "target @ crate; crate -- by -- sofa; crate -- !next to -- door",
        ),
        # a group of counts joined by "and" stands for what it holds
        (
            "the bottom rows of three and four crates are against the wall.",
            "target @ crate; crate -- lowest [superlative]; crate -- against -- wall",
        ),
    ],
)
def test_openings_and_presented_things(parser: OfflineParser, text: str, expected: str) -> None:
    check(parser, text, expected)
