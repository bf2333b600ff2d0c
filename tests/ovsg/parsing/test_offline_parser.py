"""The offline parser: English referring expressions to query graphs, conventions, vocabulary and errors.

The cases here are not in the parse benchmark (ovsg/data/parse_benchmark_v1.jsonl), so they also
check that the parser generalises beyond the queries it was written against.
"""

from __future__ import annotations

import logging
import subprocess
import sys

import pytest

from ovsg.parsing import OfflineParser, SceneVocabulary, create_parser, parse_query
from ovsg.parsing.offline import parse_uncached, time_offline_parse
from ovsg.query.dsl import format_dsl, parse_dsl
from ovsg.query.graph import QueryNode
from ovsg.spatial.keywords import base_relations_of
from ovsg.spatial.superlatives import read_superlative

CASES = [
    # commands and questions: their opening words are dropped
    ("hey robot, go get me the orange juice in the fridge", "target @ orange juice; orange juice -- in -- fridge"),
    ("could you locate the laptop charger under the desk?", "target @ laptop charger; laptop charger -- under -- desk"),
    ("pick the bottle that is placed inside the fridge", "target @ bottle; bottle -- inside -- fridge"),
    ("Look for the umbrella by the entrance", "target @ umbrella; umbrella -- by -- entrance"),
    ("find Usopp", "target @ usopp {agent}"),
    ("where is the bedroom?", "target @ bedroom {region}"),
    ("Where could the remote be? Maybe under the couch cushion.", "target @ remote; remote -- under -- couch cushion"),
    ("Robot, I dropped my earring. It is somewhere under the bed.", "target @ earring; earring -- under -- bed"),
    ("I think the glasses are on the nightstand", "target @ glasses; glasses -- on -- nightstand"),
    # spatial wording
    ("the stool to the far right of the counter", "target @ stool; stool -- far right of -- counter"),
    (
        "the lamp positioned on the left hand side of the sofa",
        "target @ lamp; lamp -- on the left hand side of -- sofa",
    ),
    ("the speaker mounted above the door", "target @ speaker; speaker -- above -- door"),
    ("find the pillow at the head of the bed", "target @ pillow; pillow -- at the head of -- bed"),
    ("the second drawer of the dresser", "target @ second drawer; second drawer -- in -- dresser"),
    # "with ... it", inverse verbs: the other entity is the subject
    ("the chair with the jacket on it", "target @ chair; jacket -- on -- chair"),
    ("the table with two chairs next to it", "target @ table; chair -- next to -- table"),
    ("the desk that has a lamp and a laptop on it", "target @ desk; lamp -- on -- desk; laptop -- on -- desk"),
    ("the bookcase holding the photo albums", "target @ bookcase; photo album -- on -- bookcase"),
    ("select the bed that is supporting the pillow", "target @ bed; pillow -- on -- bed"),
    # agents and abstract relations
    ("the bin that the robot uses", "target @ bin; robot {agent} -- use [abstract] -- bin"),
    (
        "the cup which Nami likes and Zoro hates",
        "target @ cup; nami {agent} -- like [abstract] -- cup; zoro {agent} -- hate [abstract] -- cup",
    ),
    ("the printer that Nami is neutral about", "target @ printer; nami {agent} -- neutral [abstract] -- printer"),
    ("show me the shoes that belong to Sanji", "target @ shoe; sanji {agent} -- own [abstract] -- shoe"),
    ("Zoro's bed", "target @ bed; zoro {agent} -- own [abstract] -- bed"),
    ("the lamp near Nami", "target @ lamp; lamp -- near -- nami {agent}"),
    (
        "the chair that Luffy is sitting on, in the dining room",
        "target @ chair; luffy {agent} -- on -- chair; chair -- in -- dining room {region}",
    ),
    ("the mug zoro likes", "target @ mug; zoro {agent} -- like [abstract] -- mug"),
    # superlatives and between
    (
        "the tallest bookshelf in the study",
        "target @ bookshelf; bookshelf -- tallest [superlative]; bookshelf -- in -- study {region}",
    ),
    (
        "the armchair that is the farthest from the fireplace",
        "target @ armchair; armchair -- farthest from [superlative] -- fireplace",
    ),
    (
        "the night stand that is closer to the door",
        "target @ night stand; night stand -- closest to [superlative] -- door",
    ),
    ("the towel farther away from the sink", "target @ towel; towel -- farthest from [superlative] -- sink"),
    ("the monitor on the left", "target @ monitor; monitor -- leftmost [superlative]"),
    (
        "the lamp standing next to the bed on the right side",
        "target @ lamp; lamp -- next to -- bed; lamp -- rightmost [superlative]",
    ),
    ("the chair closest to Zoro", "target @ chair; chair -- closest to [superlative] -- zoro {agent}"),
    (
        "the green cup in between the kettle and the red mug",
        "target @ cup (green); cup (green) -- between -- kettle & mug (red)",
    ),
    (
        "find the plant that is in the middle of the couch and the tv stand",
        "target @ plant; plant -- between -- couch & tv stand",
    ),
    # chains, several relations, viewpoint clauses
    (
        "the cup that is on the table that is in the kitchen",
        "target @ cup; cup -- on -- table; table -- in -- kitchen {region}",
    ),
    ("the book lying on the floor beside the bed", "target @ book; book -- on -- floor; book -- beside -- bed"),
    (
        "find the mug that is to the left of the sink and in front of the window",
        "target @ mug; mug -- left of -- sink; mug -- in front of -- window",
    ),
    (
        "looking at the front of the cabinet, select the box that is on the left of it",
        "target @ box; box -- on the left of -- cabinet; view @ -> cabinet",
    ),
    (
        "I left my phone next to the toaster, can you bring it?",
        "target @ phone; phone -- next to -- toaster",
    ),
    (
        "The radiator is below the window and to the right of the desk.",
        "target @ radiator; radiator -- below -- window; radiator -- right of -- desk",
    ),
    (
        "there is a white pillow on the bed. it is the one closest to the wall.",
        "target @ pillow (white); pillow (white) -- on -- bed; pillow (white) -- closest to [superlative] -- wall",
    ),
    ("the shelf holding books and plants", "target @ shelf; book -- on -- shelf; plant -- on -- shelf"),
    # two directions in one relation, and corners or sides named before "of"
    (
        "the chair in front of and to the right of the backpack",
        "target @ chair; chair -- in front of and to the right of -- backpack",
    ),
    ("the chair behind and to the left of the desk", "target @ chair; chair -- behind and to the left of -- desk"),
    ("the lamp in front and to the left of the sofa", "target @ lamp; lamp -- in front and to the left of -- sofa"),
    (
        "the trash can at the right front corner of the fire alarm",
        "target @ trash can; trash can -- at the right front corner of -- fire alarm",
    ),
    ("the picture on the front side of the bed", "target @ picture; picture -- on the front side of -- bed"),
    (
        "the cup in front of the kettle and to the right of the mug",
        "target @ cup; cup -- in front of -- kettle; cup -- right of -- mug",
    ),
    # "one" stands for the kind named before it
    ("Among the chairs, the one closest to the door", "target @ chair; chair -- closest to [superlative] -- door"),
    ("of all the pillows, the smallest one", "target @ pillow; pillow -- smallest [superlative]"),
]


@pytest.fixture(scope="module")
def parser() -> OfflineParser:
    return OfflineParser()


@pytest.mark.parametrize("text, expected", CASES, ids=[c[0][:40] for c in CASES])
def test_parses_english(parser: OfflineParser, text: str, expected: str) -> None:
    got = parser.parse(text)
    assert format_dsl(got) == format_dsl(parse_dsl(expected))


def test_method_examples(parser: OfflineParser) -> None:
    assert parser.parse("I want to get the cracker box around the table in the kitchen") == parse_dsl(
        "target @ cracker box; cracker box -- around -- table; table -- in -- kitchen {region}"
    )
    assert parser.parse("Can you find Mary's favourite coffee cup? It might be in the kitchen") == parse_dsl(
        "target @ coffee cup; mary {agent} -- like [abstract] -- coffee cup; coffee cup -- in -- kitchen {region}"
    )


def test_between_two_of_a_kind_names_both_anchors(parser: OfflineParser) -> None:
    edge = parser.parse("the lamp sandwiched between two vases").edges[0]
    assert (edge.phrase, edge.object, edge.object2) == ("between", QueryNode("vase"), QueryNode("vase"))


# --------------------------------------------------------------------------- scene vocabulary
ZORO_SCENE = SceneVocabulary(
    agents=frozenset({"Zoro"}), regions=frozenset({"kitchen", "pantry nook"}), objects=frozenset({"espresso machine"})
)


def test_vocabulary_makes_a_lower_case_word_an_agent(parser: OfflineParser) -> None:
    without = parser.parse("the chair next to zoro")
    assert without.edges[0].object == QueryNode("zoro", "object")
    with_scene = parser.parse("the chair next to zoro", ZORO_SCENE)
    assert with_scene.edges[0].object == QueryNode("zoro", "agent")


def test_vocabulary_region_names_and_multiword_labels(parser: OfflineParser) -> None:
    got = parser.parse("the mug in the pantry nook", ZORO_SCENE)
    assert got.edges[0].object == QueryNode("pantry nook", "region")
    assert parser.parse("where is the pantry nook", ZORO_SCENE).target == QueryNode("pantry nook", "region")


def test_vocabulary_from_a_scene_graph(demo_graph) -> None:
    vocab = SceneVocabulary.from_graph(demo_graph)
    assert {"zoro", "nami", "luffy"} <= vocab.agents
    assert {"kitchen", "living room"} <= vocab.regions
    assert "espresso machine" in vocab.objects
    assert vocab.type_of("Living  Room") == "region" and vocab.type_of("nothing") is None


def test_parse_query_reads_dsl_or_english() -> None:
    dsl = "target @ cup; cup -- on -- shelf"
    assert parse_query(dsl) == parse_dsl(dsl)
    assert parse_query("the cup on the shelf") == parse_dsl(dsl)
    assert parse_query("the cup on the shelf", dsl=False) == parse_dsl(dsl)
    with pytest.raises(ValueError, match="line 1: expected 'target @ NAME"):
        parse_query("the cup on the shelf", dsl=True)


def test_create_parser_by_name() -> None:
    assert isinstance(create_parser("Offline"), OfflineParser)
    with pytest.raises(ValueError, match="unknown query parser 'gpt'.*llm, offline"):
        create_parser("gpt")


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "text, problem",
    [
        ("", "empty"),
        ("   ", "empty"),
        ("???", "has no words"),
        ("asdf qwer", "no word of it .* is English"),
        ("the one on the left", "could not find what to look for"),
        ("it is on", "could not find what to look for"),  # a thing not named, with nothing said of it
        ("it is hung on.", "could not find what to look for"),
        ("nothing", "says what is not there"),
        ("there is no lamp by the door", "says what is not there"),
    ],
)
def test_text_that_names_nothing_is_a_clear_value_error(parser: OfflineParser, text: str, problem: str) -> None:
    with pytest.raises(ValueError, match=problem):
        parser.parse(text)


@pytest.mark.parametrize(
    "text, graph, unread",
    [
        ("on the table", "target @ table", "the sentence shape (the target 'table'"),
        ("go to the nearest chair", "target @ chair", "'nearest' compares distances"),
        ("the chair that is closest", "target @ chair", "'closest' compares distances, but nothing follows"),
        ("the lamp between the bed and", "target @ lamp", "'between bed' needs two"),
    ],
)
def test_a_partial_read_keeps_what_it_could_and_reports_the_rest(
    parser: OfflineParser, text: str, graph: str, unread: str
) -> None:
    """The parser does not give up on a sentence that names a thing: it says what it left out."""
    report = parser.parse_with_report(text)
    assert report.graph == parse_dsl(graph)
    assert any(line.startswith(unread) for line in report.unread), report.unread


def test_word_salad_gives_a_graph_or_a_value_error() -> None:
    import random

    words = "the a cup on left of it its top 's and between with two closest far one . ; - ' zoro likes in".split()
    rng = random.Random(0)
    for _ in range(300):
        text = " ".join(rng.choice(words) for _ in range(rng.randint(1, 10)))
        try:
            parse_uncached(text)
        except ValueError:
            pass


def test_ignored_content_words_are_logged(parser: OfflineParser, caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.WARNING, logger="ovsg.parsing.offline"):
        got = parse_uncached("the lamp that flickers next to the window")
    assert got == parse_dsl("target @ lamp; lamp -- next to -- window")
    assert "could not read word 'flickers'" in caplog.text


# --------------------------------------------------------------------------- what it emits
def test_every_emitted_phrase_is_readable_by_the_scorers(parser: OfflineParser) -> None:
    from ovsg.evaluation.parse_eval import load_benchmark

    queries = [c.query for c in load_benchmark()] + [c[0] for c in CASES]
    for query in queries:
        for edge in parser.parse(query).edges:
            if edge.type == "superlative":
                read_superlative(edge.phrase)
            elif edge.type == "spatial" and edge.object2 is None:
                assert base_relations_of(edge.phrase), (query, edge.phrase)
            elif edge.type == "spatial":
                assert edge.phrase == "between"


def test_results_are_cached_per_text_and_vocabulary(parser: OfflineParser) -> None:
    assert parser.parse("the red cup on the shelf") is parser.parse("the red cup on the shelf")
    assert parser.parse("the cup near zoro", ZORO_SCENE) != parser.parse("the cup near zoro")


def test_importing_ovsg_does_not_import_spacy() -> None:
    code = "import sys, ovsg, ovsg.parsing, ovsg.evaluation.parse_eval; print('spacy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_time_offline_parse_reports_latency() -> None:
    report = time_offline_parse(["the cup on the table", "the chair closest to the door"], 5)
    assert report["queries"] == 5
    assert 0 < report["p50_ms"] <= report["p95_ms"]


# --------------------------------------------------------------------------- attributes, viewpoints, "the one"
@pytest.mark.parametrize(
    "text, expected",
    [
        ("the light brown box on the floor", "target @ box (light brown); box (light brown) -- on -- floor"),
        ("a white and blue vase", "target @ vase (blue, white)"),
        ("the large wooden table", "target @ table (large, wooden)"),
        ("the orange juice in the fridge", "target @ orange juice; orange juice -- in -- fridge"),
        ("the coffee table", "target @ coffee table"),
    ],
)
def test_colour_size_and_material_words_are_attributes(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected)


def test_a_scene_label_keeps_its_attribute_words(parser: OfflineParser) -> None:
    vocabulary = SceneVocabulary(objects=frozenset({"white board", "chair"}))
    assert parser.parse("the chair next to the white board", vocabulary) == parse_dsl(
        "target @ chair; chair -- next to -- white board"
    )


@pytest.mark.parametrize(
    "text, expected",
    [
        (
            "Facing the sinks, it's the one on the right",
            "target @ sink; sink -- rightmost [superlative]; view @ -> sink",
        ),
        (
            "when facing the bed choose the lamp on the left",
            "target @ lamp; lamp -- leftmost [superlative]; view @ -> bed",
        ),
        (
            "if you are standing at the door looking at the windows, the chair on the left",
            "target @ chair; chair -- leftmost [superlative]; view @ door -> window",
        ),
        (
            "standing in the middle of the room facing the shelves, the correct one is on the right",
            "target @ shelf; shelf -- rightmost [superlative]; view @ room {region} -> shelf",
        ),
    ],
)
def test_viewer_clauses_become_the_viewpoint(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("The smaller of the two mugs.", "target @ mug; mug -- smallest [superlative]"),
        ("the taller of the lamps by the bed", "target @ lamp; lamp -- tallest [superlative]; lamp -- by -- bed"),
        ("among the chairs, the brown one", "target @ chair (brown)"),
    ],
)
def test_the_target_compared_with_its_own_kind(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("The door between the other 2 doors.", "target @ door; door -- between -- other door & other door"),
        ("the picture that is above another picture", "target @ picture; picture -- above -- other picture"),
        ("the cup next to the cup", "target @ cup; cup -- next to -- other cup"),
        ("The table not in the row of tables", "target @ table; table -- !in -- other table"),
    ],
)
def test_another_of_the_same_kind_is_an_other_node(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("the chair without a bag on it", "target @ chair; bag -- !on -- chair"),
        ("the desk that doesn't have a lamp on it", "target @ desk; lamp -- !on -- desk"),
        ("the lamp that is not next to the bed", "target @ lamp; lamp -- !next to -- bed"),
        ("the pile of books on the desk", "target @ book; book -- on -- desk"),
        ("a row of chairs by the window", "target @ chair; chair -- by -- window"),
    ],
)
def test_negation_and_collective_nouns(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected)


def test_a_scene_label_that_is_a_collective_stays_whole(parser: OfflineParser) -> None:
    vocabulary = SceneVocabulary(objects=frozenset({"stack of chairs", "window"}))
    assert parser.parse("the stack of chairs under the window", vocabulary) == parse_dsl(
        "target @ stack of chairs; stack of chairs -- under -- window"
    )


def test_the_small_words_of_scene_labels_name_nothing(parser: OfflineParser) -> None:
    """A room with "boxes of paper" makes no noun of "of" ("in the stack of two" is no anchor "of")."""
    vocabulary = SceneVocabulary(objects=frozenset({"box", "boxes of paper"}))
    assert parser.parse("its the top box in the stack of two", vocabulary) == parse_dsl(
        "target @ box; box -- highest [superlative]"
    )


@pytest.mark.parametrize(
    "text, expected",
    [
        ("the second chair from the left", "target @ chair; chair -- second leftmost [superlative]"),
        ("the chair that is third from the right", "target @ chair; chair -- third rightmost [superlative]"),
        ("the middle pillow on the couch", "target @ pillow; pillow -- middle [superlative]; pillow -- on -- couch"),
        ("the longest shelf", "target @ shelf; shelf -- longest [superlative]"),
        ("the chair in the middle of the room", "target @ chair; chair -- in the middle of -- room {region}"),
    ],
)
def test_ordinals_and_the_middle_one(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("'the mug on the shelf'", "target @ mug; mug -- on -- shelf"),
        ("Face the door. The bin is on the left.", "target @ bin; bin -- leftmost [superlative]; view @ -> door"),
        (
            "staring at the sinks from the toilet, you want the towel on the left",
            "target @ towel; towel -- leftmost [superlative]; view @ toilet -> sink",
        ),
    ],
)
def test_quotes_and_imperative_viewer_clauses(parser: OfflineParser, text: str, expected: str) -> None:
    assert parser.parse(text) == parse_dsl(expected)
