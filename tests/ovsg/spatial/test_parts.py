"""Parts of an entity: distances to a footprint's corner, side, end and middle, and grounding with them."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.query.dsl import parse_dsl
from ovsg.scenes.scene_file import parse_scene
from ovsg.spatial.parts import part_distance, part_word, phrase_part

ROOM = np.array([0.0, 0.0, 0.0, 4.0, 2.0, 3.0])  # 4 m along x, 2 m along y


def at(x: float, y: float) -> np.ndarray:
    return np.array([[x - 0.1, y - 0.1, 0.0, x + 0.1, y + 0.1, 0.5]])


@pytest.mark.parametrize(
    "part,x,y,metres",
    [
        ("corner", 0.5, 0.5, np.hypot(0.5, 0.5)),
        ("corner", 3.9, 1.9, np.hypot(0.1, 0.1)),
        ("side", 2.0, 0.3, 0.3),
        ("side", 0.2, 1.0, 0.2),
        ("end", 2.0, 0.3, 2.0),  # the ends of a room 4 m long are its short sides at x = 0 and x = 4
        ("end", 3.5, 1.0, 0.5),
        ("middle", 2.0, 1.0, 0.0),
        ("corner", 5.0, 2.0, 1.0 + 0.0),  # outside: 1 m from the footprint, at its corner's height
    ],
)
def test_part_distance(part, x, y, metres):
    assert part_distance(part, at(x, y), ROOM[None])[0] == pytest.approx(metres)


def test_part_words_read_the_head_noun():
    assert [part_word(n) for n in ("far corner", "Corners", "left side", "centre", "lamp")] == [
        "corner",
        "corner",
        "side",
        "middle",
        None,
    ]
    with pytest.raises(ValueError, match="unknown part 'top'"):
        part_distance("top", at(1, 1), ROOM[None])


def test_phrase_parts_are_parts_unless_a_direction_picks_them():
    phrases = ("at the end of", "in the corner of", "at the head of", "on one side of", "on the left side of")
    assert [phrase_part(p) for p in phrases] == ["end", "corner", "end", "side", None]
    others = ("at the far end of", "in front of", "on top of", "across from the foot of")
    assert [phrase_part(p) for p in others] == [None] * 4


def box(cx: float, cy: float, sx: float, sy: float, sz: float) -> dict:
    return {"center": [cx, cy, sz / 2], "size": [sx, sy, sz]}


@pytest.fixture(scope="module")
def study(encoders):
    """A 6 x 4 m room: a chair in its north-east corner, one in the middle, one by the desk's end, one by its side."""
    doc = {
        "format": "ovsg-scene",
        "version": 1,
        "name": "study",
        "regions": [{"id": "study", "name": "study", "box": {"min": [0, 0, 0], "max": [6, 4, 3]}}],
        "objects": [
            {"id": 1, "label": "chair", "box": box(5.6, 3.6, 0.5, 0.5, 0.9)},
            {"id": 2, "label": "chair", "box": box(3.0, 2.0, 0.5, 0.5, 0.9)},
            {"id": 3, "label": "chair", "box": box(0.6, 1.2, 0.5, 0.5, 0.9)},  # at the desk's west end
            {"id": 4, "label": "desk", "box": box(1.8, 1.2, 1.6, 0.7, 0.75)},
            {"id": 5, "label": "chair", "box": box(1.8, 0.45, 0.5, 0.5, 0.9)},  # at the desk's south side
        ],
    }
    return parse_scene(doc, source="study.json").build(encoders)


@pytest.mark.parametrize(
    "query,chair",
    [
        ("target @ chair; chair -- in -- corner", 1),
        ("target @ chair; chair -- in -- far corner; far corner -- of -- study {region}", 1),
        ("target @ chair; chair -- in -- middle; middle -- of -- study {region}", 2),
        ("target @ chair; chair -- at -- end; end -- of -- desk", 3),
        ("target @ chair; chair -- !in -- corner", 2),
        # a phrase that ends in a part ("at the end of") places the subject at that part of its entity
        ("target @ chair; chair -- at the end of -- desk", 3),
        ("target @ chair; chair -- at the head of -- desk", 3),
        ("target @ chair; chair -- in the corner of -- study {region}", 1),
        ("target @ chair; chair -- in the middle of -- study {region}", 2),
        # a superlative measured to a part of its anchor: to the room's nearest corner, not to the room
        ("target @ chair; chair -- closest to the corner of [superlative] -- study {region}", 1),
        ("target @ chair; chair -- closest to the middle of [superlative] -- study {region}", 2),
        ("target @ chair; chair -- farthest from the middle of [superlative] -- study {region}", 1),
        ("target @ chair; chair -- closest to the end of [superlative] -- desk", 3),
    ],
)
def test_relations_to_parts_ground(study, query, chair):
    assert Grounder(study, GroundingConfig(spatial_scorer="rules")).ground(query)[0].node.id == chair


def test_a_part_pairs_with_its_whole_unless_ablated(study):
    query = parse_dsl("target @ chair; chair -- in -- corner")
    region = [i for i, n in enumerate(study.nodes) if n.type == "region"]
    with_parts = Grounder(study, GroundingConfig(spatial_scorer="rules")).match_table(query)
    ablated = Grounder(study, GroundingConfig(spatial_scorer="rules", ablate=("entity_parts",))).match_table(query)
    assert set(with_parts.edges[0].scene_node) == set(region)  # the room whose corner it is
    assert not set(ablated.edges[0].scene_node) & set(region)  # objects that look most like a "corner"


def test_a_superlative_to_a_part_measures_to_the_whole_when_parts_are_ablated(study):
    grounder = Grounder(study, GroundingConfig(spatial_scorer="rules", ablate=("entity_parts",)))
    to_part = grounder.ground("target @ chair; chair -- closest to the corner of [superlative] -- study {region}")
    to_whole = grounder.ground("target @ chair; chair -- closest to [superlative] -- study {region}")
    assert [(r.node.id, r.score) for r in to_part] == [(r.node.id, r.score) for r in to_whole]
