"""Viewpoints: left and right are the speaker's, from where the query says they stand and look.

A room of our own: a bed against the north wall facing south, two lamps on either side of it
(west and east), a door in the south-west corner and a window in the east wall.
"""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.scenes.scene_file import parse_scene


def box(cx: float, cy: float, sx: float, sy: float, sz: float) -> dict:
    return {"center": [cx, cy, sz / 2], "size": [sx, sy, sz]}


@pytest.fixture(scope="module")
def bedroom(encoders):
    doc = {
        "format": "ovsg-scene",
        "version": 1,
        "name": "bedroom",
        "objects": [
            {"id": 1, "label": "bed", "box": box(3, 4, 2, 2, 0.5), "front": [0, -1]},
            {"id": 2, "label": "lamp", "box": box(1.5, 4.5, 0.3, 0.3, 1.2)},  # west of the bed
            {"id": 3, "label": "lamp", "box": box(4.5, 4.5, 0.3, 0.3, 1.2)},  # east of the bed
            {"id": 4, "label": "door", "box": box(0.5, 0.2, 1.0, 0.1, 2.0)},
            {"id": 5, "label": "window", "box": box(5.9, 2.5, 0.1, 1.2, 1.0)},
        ],
    }
    return parse_scene(doc, source="bedroom.json").build(encoders)


@pytest.mark.parametrize(
    "view, left_lamp",
    [
        ("", 2),  # world frame: looking north (+y), west is left
        ("view @ -> bed", 2),  # from the middle of the room looking at the bed (north-west)
        ("view @ -> window", 3),  # looking east from the middle of the room: north is left
        ("view @ window -> door", 3),  # from the window to the door (south-west): the right hand points north-west
        ("view @ bed -> door", 3),  # from the bed towards the door (south): east is left
    ],
)
def test_leftmost_is_read_in_the_viewers_frame(bedroom, view, left_lamp):
    query = "target @ lamp; lamp -- leftmost [superlative]" + (f"; {view}" if view else "")
    assert Grounder(bedroom, GroundingConfig()).ground(query)[0].node.id == left_lamp


def test_left_of_is_read_in_the_viewers_frame(bedroom):
    """Seen from the bed looking at the door (south), the lamp left of the bed is the eastern one."""
    grounder = Grounder(bedroom, GroundingConfig(spatial_scorer="rules"))
    world = grounder.ground("target @ lamp; lamp -- left of -- bed")[0].node.id
    from_bed = grounder.ground("target @ lamp; lamp -- left of -- bed; view @ bed -> door")[0].node.id
    assert (world, from_bed) == (2, 3)


def test_a_viewer_facing_an_entity_looks_at_it_from_the_middle_of_the_scene(bedroom):
    """Not from before the bed's own front (south of it, looking north): from the middle of the scene."""
    grounder = Grounder(bedroom, GroundingConfig())
    assert grounder._viewer_look(None) is None
    from ovsg.query.dsl import parse_dsl

    look = grounder._viewer_look(parse_dsl("target @ lamp; view @ -> bed").viewpoint)
    to_bed = bedroom.centers[0, :2] - bedroom.centers[:, :2].mean(axis=0)
    np.testing.assert_allclose(look, to_bed / np.linalg.norm(to_bed))
    assert abs(look[0]) > 0.05  # the middle is east of the bed's front, so not due north


def test_a_viewpoint_the_scene_lacks_is_a_warning(bedroom, caplog):
    from ovsg.query.dsl import parse_dsl

    with caplog.at_level("WARNING", logger="ovsg.grounding.engine"):
        look = Grounder(bedroom, GroundingConfig())._viewer_look(
            parse_dsl("target @ lamp; view @ -> giraffe").viewpoint
        )
    assert look is None and "'giraffe', not in this scene" in caplog.text


def test_ablating_viewpoints_reads_left_in_the_configured_frame(bedroom):
    grounder = Grounder(bedroom, GroundingConfig(spatial_scorer="rules", ablate=("viewpoints",)))
    assert grounder.ground("target @ lamp; lamp -- left of -- bed; view @ bed -> door")[0].node.id == 2


@pytest.fixture(scope="module")
def study(encoders):
    """A shelf on the east wall with no known front; the room's things stand west of it."""
    doc = {
        "format": "ovsg-scene",
        "version": 1,
        "name": "study",
        "objects": [
            {"id": 1, "label": "chair", "box": box(2, 3, 0.5, 0.5, 0.9)},
            {"id": 2, "label": "table", "box": box(3, 3, 1.0, 0.8, 0.7)},
            {"id": 3, "label": "sofa", "box": box(1, 2, 0.9, 2.0, 0.8)},
            {"id": 4, "label": "bed", "box": box(2, 1, 2.0, 1.4, 0.5)},
            {"id": 5, "label": "shelf", "box": box(6, 2.5, 0.4, 1.0, 1.8)},
            {"id": 6, "label": "cup", "box": box(6, 3.5, 0.1, 0.1, 0.1)},  # north of the shelf
            {"id": 7, "label": "cup", "box": box(5, 2.5, 0.1, 0.1, 0.1)},  # west of it, towards the room
        ],
    }
    return parse_scene(doc, source="study.json").build(encoders)


@pytest.mark.parametrize("frame, cup", [("room", 6), ("anchor", 7), ("world", 7)])
def test_without_a_viewpoint_the_room_frame_looks_from_amid_the_room(study, frame, cup):
    """From amid the room (west of the shelf) looking east, left is north; the world frame looks north."""
    grounder = Grounder(study, GroundingConfig(spatial_scorer="rules", frame=frame))
    assert grounder.ground("target @ cup; cup -- left of -- shelf")[0].node.id == cup
