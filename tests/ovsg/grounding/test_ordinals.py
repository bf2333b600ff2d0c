"""Ordinal ranks ("second from the left"), "the middle one" and "the longest" on a row of our own."""

from __future__ import annotations

import pytest

from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.scenes.scene_file import parse_scene


@pytest.fixture(scope="module")
def row(encoders):
    """Four chairs west to east (ids 1-4) and two shelves, the second one long."""
    chairs = [
        {"id": k, "label": "chair", "box": {"center": [float(k), 1.0, 0.45], "size": [0.5, 0.5, 0.9]}}
        for k in (1, 2, 3, 4)
    ]
    shelves = [
        {"id": 5, "label": "shelf", "box": {"center": [1.0, 4.0, 1.0], "size": [0.8, 0.3, 2.0]}},
        {"id": 6, "label": "shelf", "box": {"center": [3.0, 4.0, 1.0], "size": [2.0, 0.3, 1.2]}},
    ]
    doc = {"format": "ovsg-scene", "version": 1, "name": "row", "objects": chairs + shelves}
    return parse_scene(doc, source="row.json").build(encoders)


@pytest.mark.parametrize(
    "query, expected",
    [
        ("target @ chair; chair -- leftmost [superlative]", 1),
        ("target @ chair; chair -- second leftmost [superlative]", 2),
        ("target @ chair; chair -- third leftmost [superlative]", 3),
        ("target @ chair; chair -- second rightmost [superlative]", 3),
        ("target @ chair; chair -- second rightmost [superlative]; view @ -> shelf", 3),
        ("target @ chair; chair -- second leftmost [superlative]; view @ shelf -> chair", 3),  # looking south
        ("target @ shelf; shelf -- longest [superlative]", 6),
        ("target @ shelf; shelf -- tallest [superlative]", 5),
    ],
)
def test_ranked_superlatives(row, query, expected):
    assert Grounder(row, GroundingConfig()).ground(query)[0].node.id == expected


def test_the_middle_of_three(row):
    three = "target @ chair; chair -- middle [superlative]; chair -- near -- other chair"
    top = Grounder(row, GroundingConfig(top_k=2)).ground(three)
    assert {r.node.id for r in top} == {2, 3}  # four chairs: the two inner ones are the middle


def test_the_middle_of_a_row_that_runs_north_without_a_viewer(encoders):
    """Five stools in a north-south row: with no viewer named, the middle one is the group's centre,
    whichever way the row runs (not the median of world x, on which all five tie)."""
    stools = [
        {"id": k, "label": "stool", "box": {"center": [2.0, float(k), 0.35], "size": [0.4, 0.4, 0.7]}}
        for k in (1, 2, 3, 4, 5)
    ]
    doc = {"format": "ovsg-scene", "version": 1, "name": "bar", "objects": stools}
    graph = parse_scene(doc, source="bar.json").build(encoders)
    top = Grounder(graph, GroundingConfig()).ground("target @ stool; stool -- middle [superlative]")
    assert top[0].node.id == 3 and top[0].score > top[1].score


def test_of_two_the_middle_one_is_nearer_the_middle_of_the_room(encoders):
    """Two ottomans have no middle one between them; "the ottoman in the middle" is the one nearer the
    room's middle (the median of the objects), not a tie."""
    things = [
        {"id": 1, "label": "ottoman", "box": {"center": [0.6, 0.6, 0.2], "size": [0.5, 0.5, 0.4]}},
        {"id": 2, "label": "ottoman", "box": {"center": [2.4, 2.1, 0.2], "size": [0.5, 0.5, 0.4]}},
        *(
            {"id": 10 + k, "label": label, "box": {"center": xy + [0.5], "size": [0.6, 0.6, 1.0]}}
            for k, (label, xy) in enumerate([("sofa", [2.0, 2.0]), ("lamp", [3.0, 3.0]), ("table", [2.5, 1.5])])
        ),
    ]
    doc = {"format": "ovsg-scene", "version": 1, "name": "lounge", "objects": things}
    graph = parse_scene(doc, source="lounge.json").build(encoders)
    top = Grounder(graph, GroundingConfig()).ground("target @ ottoman; ottoman -- middle [superlative]")
    assert top[0].node.id == 2 and top[0].score > top[1].score


@pytest.fixture(scope="module")
def hall(encoders):
    """Four chairs west to east (ids 1-4), a door west of them (id 7)."""
    chairs = [
        {"id": k, "label": "chair", "box": {"center": [float(k), 1.0, 0.45], "size": [0.5, 0.5, 0.9]}}
        for k in (1, 2, 3, 4)
    ]
    door = {"id": 7, "label": "door", "box": {"center": [-0.5, 1.0, 1.0], "size": [0.1, 0.9, 2.0]}}
    doc = {"format": "ovsg-scene", "version": 1, "name": "hall", "objects": [*chairs, door]}
    return parse_scene(doc, source="hall.json").build(encoders)


@pytest.mark.parametrize(
    "query, expected",
    [
        ("target @ chair; chair -- closest to [superlative] -- door", 1),
        ("target @ chair; chair -- second closest to [superlative] -- door", 2),
        ("target @ chair; chair -- third farthest from [superlative] -- door", 2),
        ("the chair second closest to the door", 2),
        ("the second chair from the door", 2),
    ],
)
def test_ranks_measured_from_an_anchor(hall, query, expected):
    assert Grounder(hall, GroundingConfig()).ground(query)[0].node.id == expected


@pytest.fixture(scope="module")
def dining(encoders):
    """A table with three chairs along it (ids 2-4, west to east) and a chair alone far to the west (id 1)."""
    chairs = [
        {"id": k, "label": "chair", "box": {"center": [x, 1.0, 0.45], "size": [0.5, 0.5, 0.9]}}
        for k, x in ((1, -4.0), (2, 1.0), (3, 2.0), (4, 3.0))
    ]
    table = {"id": 9, "label": "table", "box": {"center": [2.0, 1.7, 0.4], "size": [3.0, 0.9, 0.8]}}
    doc = {"format": "ovsg-scene", "version": 1, "name": "dining", "objects": [*chairs, table]}
    return parse_scene(doc, source="dining.json").build(encoders)


@pytest.mark.parametrize(("rank", "expected"), [("", 2), ("second ", 3), ("third ", 4)])
def test_a_rank_counts_the_chairs_that_fit_the_rest(dining, rank, expected):
    """'The chair at the table, second from the left' counts chairs at the table, not the lone chair by the wall."""
    query = f"target @ chair; chair -- next to -- table; chair -- {rank}leftmost [superlative]"
    assert Grounder(dining, GroundingConfig(frame="world")).ground(query)[0].node.id == expected
    ablated = GroundingConfig(frame="world", ablate=("ranks_among_fitting",))
    counted_all = Grounder(dining, ablated).ground(query)[0].node.id
    assert rank == "" or counted_all != expected


@pytest.fixture(scope="module")
def east_wall(encoders):
    """Three chairs along the east wall, south to north (ids 1-3), the rest of the room to the west."""
    chairs = [
        {"id": k, "label": "chair", "box": {"center": [x, y, 0.45], "size": [0.5, 0.5, 0.9]}}
        for k, x, y in ((1, 3.8, 0.0), (2, 4.0, 1.0), (3, 4.2, 2.0))
    ]
    rest = [
        {"id": 4, "label": "table", "box": {"center": [0.0, 1.0, 0.4], "size": [1.2, 0.8, 0.8]}},
        {"id": 5, "label": "sofa", "box": {"center": [0.0, 2.5, 0.4], "size": [2.0, 0.9, 0.8]}},
        {"id": 6, "label": "lamp", "box": {"center": [0.0, -0.5, 0.8], "size": [0.3, 0.3, 1.6]}},
    ]
    doc = {"format": "ovsg-scene", "version": 1, "name": "east wall", "objects": [*chairs, *rest]}
    return parse_scene(doc, source="east_wall.json").build(encoders)


def test_without_a_viewpoint_ranks_are_seen_from_the_room(east_wall):
    """Looking at the chairs from the room (east), the leftmost is the northern one; world axes say the western."""
    assert Grounder(east_wall).ground("target @ chair; chair -- leftmost [superlative]")[0].node.id == 3
    assert Grounder(east_wall).ground("target @ chair; chair -- rightmost [superlative]")[0].node.id == 1
    world = Grounder(east_wall, GroundingConfig(frame="world"))
    assert world.ground("target @ chair; chair -- leftmost [superlative]")[0].node.id == 1


def _washroom(encoders, doors: list[list[float]]):
    """A 6 x 6 m room: four walls, a towel on the west wall and one on the east wall, a bed in the middle,
    and a door at each of ``doors`` (x, y)."""
    walls = [
        {"id": 1, "label": "wall", "box": {"center": [0.0, 3.0, 1.2], "size": [0.1, 6.0, 2.4]}},  # west
        {"id": 2, "label": "wall", "box": {"center": [6.0, 3.0, 1.2], "size": [0.1, 6.0, 2.4]}},  # east
        {"id": 3, "label": "wall", "box": {"center": [3.0, 0.0, 1.2], "size": [6.0, 0.1, 2.4]}},  # south
        {"id": 4, "label": "wall", "box": {"center": [3.0, 6.0, 1.2], "size": [6.0, 0.1, 2.4]}},  # north
    ]
    rest = [
        {"id": 5, "label": "towel", "box": {"center": [0.1, 3.0, 1.2], "size": [0.05, 0.5, 0.8]}},
        {"id": 6, "label": "towel", "box": {"center": [5.9, 3.0, 1.2], "size": [0.05, 0.5, 0.8]}},
        {"id": 7, "label": "bed", "box": {"center": [3.0, 3.0, 0.3], "size": [2.0, 2.0, 0.6]}},
    ]
    for i, (x, y) in enumerate(doors):
        rest.append({"id": 8 + i, "label": "door", "box": {"center": [x, y, 1.0], "size": [1.0, 0.1, 2.0]}})
    doc = {"format": "ovsg-scene", "version": 1, "name": "washroom", "objects": [*walls, *rest]}
    return parse_scene(doc, source="washroom.json").build(encoders)


@pytest.mark.parametrize("doors, right_towel", [([[3.0, 0.1]], 6), ([[3.0, 5.9]], 5), ([], 6)])
def test_the_right_wall_is_seen_from_the_door(encoders, doors, right_towel):
    """Walls surround the room's middle, so no look from the middle picks one out: the speaker stands at the
    door. Entering from the south the right wall is the east one; from the north, the west one; with no
    door, world axes (looking north)."""
    grounder = Grounder(_washroom(encoders, doors))
    query = "target @ towel; towel -- on -- wall; wall -- rightmost [superlative]"
    assert grounder.ground(query)[0].node.id == right_towel


def test_doors_are_compared_from_the_middle_of_the_room(encoders):
    """Two doors in the south wall: the speaker cannot stand at the doors to compare them, so looks at them
    from the room's middle (south): the left door is the eastern one."""
    grounder = Grounder(_washroom(encoders, [[1.5, 0.1], [4.5, 0.1]]))
    assert grounder.ground("target @ door; door -- leftmost [superlative]")[0].node.id == 9
