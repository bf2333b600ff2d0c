"""Furniture-true relations, by the geometric rules and by the trained SRP, on a study of our own.

Boxes as ScanNet annotates furniture: the desk's box reaches the floor, the bookcase's box holds
its shelves, the wall is a thin tall box. Each relation is checked where it holds and on a near
miss: the bin beside the desk, the book on the floor, the chair 0.6 m off the wall, the stool
behind the chair. "Next to" stays distance alone (see ``rules._near``).
World frame: x right, y away from the viewer, z up, metres.

    y
    2.0  ====================== wall (6 m long, 0.15 m thick) ======================
    1.7       [bookcase]  [cabinet]              chair (0.6 m off the wall)
    0.0  [      desk      ] bin beside        stool-behind  [chair facing +x]  stool-in-front
         (bin under it)
"""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.graph.box import box_from_center_size
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.scenes.scene_file import parse_scene
from ovsg.spatial.rules import margin
from ovsg.spatial.scorer import GeometricRuleScorer
from ovsg.spatial.srp_scorer import CLASSIC_CHECKPOINT, DEFAULT_CHECKPOINT, SRPScorer

# id: (label, centre, size, front)
STUDY = {
    1: ("desk", (0.0, 0.0, 0.38), (1.4, 0.7, 0.76), None),
    2: ("trash bin", (0.3, 0.05, 0.17), (0.3, 0.3, 0.34), None),  # on the floor under the desk's top
    3: ("trash bin", (1.0, 0.0, 0.17), (0.3, 0.3, 0.34), None),  # beside the desk, 0.15 m from it
    4: ("wall", (0.0, 2.075, 1.25), (6.0, 0.15, 2.5), None),
    5: ("bookcase", (-1.0, 1.8, 0.9), (0.9, 0.35, 1.8), None),  # against the wall
    6: ("book", (-1.1, 1.8, 1.3), (0.25, 0.2, 0.2), None),  # on an upper shelf
    7: ("book", (-0.2, 1.2, 0.1), (0.25, 0.2, 0.2), None),  # on the floor, off the bookcase
    8: ("cabinet", (0.5, 1.75, 0.45), (0.8, 0.45, 0.9), None),  # touching the wall
    9: ("chair", (2.0, 1.3, 0.45), (0.5, 0.5, 0.9), None),  # 0.6 m from the wall
    10: ("chair", (3.0, -0.5, 0.45), (0.5, 0.5, 0.9), (1.0, 0.0)),  # faces +x
    11: ("stool", (3.9, -0.5, 0.25), (0.35, 0.35, 0.5), None),  # before the chair's front
    12: ("stool", (2.1, -0.5, 0.25), (0.35, 0.35, 0.5), None),  # behind its back
}

#: (phrase, subject that satisfies it, one that does not, anchor)
CASES = [
    ("under", 2, 3, 1),
    ("below", 2, 3, 1),
    ("beneath", 2, 3, 1),
    ("on", 6, 7, 5),
    ("against", 8, 9, 4),
]


def boxes(*ids: int) -> np.ndarray:
    return np.stack([box_from_center_size(STUDY[i][1], STUDY[i][2]) for i in ids])  # (M, 6)


@pytest.fixture(scope="module")
def study(encoders):
    objects = []
    for i, (label, center, size, front) in STUDY.items():
        entry = {"id": i, "label": label, "box": {"center": list(center), "size": list(size)}}
        if front is not None:
            entry["front"] = list(front)
        objects.append(entry)
    doc = {"format": "ovsg-scene", "version": 1, "name": "study", "objects": objects}
    return parse_scene(doc, source="study.json").build(encoders)


@pytest.fixture(scope="module")
def srp() -> SRPScorer:
    if not DEFAULT_CHECKPOINT.is_file():
        pytest.skip(f"no committed SRP checkpoint at {DEFAULT_CHECKPOINT} (train one: python train/srp.py)")
    return SRPScorer()


# --------------------------------------------------------------------------- the rules' margins
def test_a_bin_on_the_floor_inside_a_desks_footprint_is_under_it() -> None:
    under, beside, desk = boxes(2), boxes(3), boxes(1)
    assert margin("under", under, desk)[0] > 0.1 and margin("under", beside, desk)[0] < 0
    # the classic reading ("below the bottom of the box") the ablation keeps: false for both
    assert margin("under", under, desk, furniture=False)[0] < 0


def test_under_a_table_needs_a_table_high_anchor_and_room_below_its_top() -> None:
    bin_box, desk = boxes(2), boxes(1)
    tall = desk.copy()
    tall[:, 5] = 1.8  # a cabinet-high box: what stands inside it is in it, not under it
    assert margin("under", bin_box, tall)[0] < 0
    chair = bin_box.copy()
    chair[:, 5] = 0.7  # a pushed-in chair reaching the desk's top
    assert margin("under", chair, desk)[0] < 0


def test_a_book_on_an_upper_shelf_is_on_the_bookcase() -> None:
    assert margin("on", boxes(6), boxes(5))[0] > 0 > margin("on", boxes(7), boxes(5))[0]
    for bottom in (0.0, 0.5):  # on the box's floor or a lower shelf: in the bookcase, not on it
        low = boxes(6)
        low[:, [2, 5]] = [bottom, bottom + 0.2]
        assert margin("on", low, boxes(5))[0] < 0
        assert margin("in", low, boxes(5))[0] > 0
    assert margin("on", boxes(6), boxes(5), furniture=False)[0] < 0


def test_against_is_touching_face_to_face() -> None:
    assert margin("against", boxes(8), boxes(4))[0] > 0 > margin("against", boxes(9), boxes(4))[0]
    corner = boxes(8)
    corner[:, [0, 3]] = [2.9, 3.7]  # touches the wall's end by 0.1 m of its 0.8 m face only
    wall = boxes(4)
    assert margin("against", corner, wall)[0] < 0


# --------------------------------------------------------------------------- both scorers
@pytest.mark.parametrize("scorer_name", ["rules", "srp"])
@pytest.mark.parametrize(("phrase", "true", "false", "anchor"), CASES)
def test_scorers_read_furniture_true(request, scorer_name, phrase, true, false, anchor) -> None:
    scorer = GeometricRuleScorer() if scorer_name == "rules" else request.getfixturevalue("srp")
    p = scorer.score(phrase, boxes(true, false), boxes(anchor, anchor))
    # the rules never score a shelf reading above 0.69 (it is less sure than resting on a seen top)
    assert p[0] > (0.9 if phrase in ("under", "below", "beneath") else 0.6) and p[1] < 0.2, (phrase, p)


@pytest.mark.parametrize("scorer_name", ["rules", "srp"])
@pytest.mark.parametrize(
    ("query", "expected"),
    [
        ("target @ trash bin; trash bin -- under -- desk", 2),
        ("target @ trash bin; trash bin -- beside -- desk", 2),  # by distance, as Sr3D's "near" (rules._near)
        ("target @ book; book -- on -- bookcase", 6),
        ("target @ chair; chair -- against -- wall", None),  # no chair touches the wall
        ("target @ cabinet; cabinet -- against -- wall", 8),
        ("target @ stool; stool -- in front of -- chair", 11),
        ("target @ stool; stool -- behind -- chair", 12),
    ],
)
def test_grounding_in_the_study(request, study, scorer_name, query, expected) -> None:
    """In the anchor's frame (as Sr3D and Nr3D are read) "in front of the chair" is before its own front."""
    config = GroundingConfig(spatial_scorer=scorer_name, frame="anchor")
    spatial = request.getfixturevalue("srp") if scorer_name == "srp" else None
    results = Grounder(study, config, spatial).ground(query)
    if expected is None:
        assert all(r.score < 0.2 for r in results)
    else:
        assert results[0].node.id == expected


def test_ablating_furniture_relations_builds_the_classic_scorers() -> None:
    ablated = GroundingConfig(spatial_scorer="rules", ablate=("furniture_relations",)).create_spatial_scorer()
    assert isinstance(ablated, GeometricRuleScorer) and not ablated.furniture
    assert ablated.score("under", boxes(2), boxes(1))[0] < 0.05  # the bin under the desk, read the old way
    assert GroundingConfig(spatial_scorer="rules").create_spatial_scorer().furniture
    if CLASSIC_CHECKPOINT.is_file():
        srp = GroundingConfig(spatial_scorer="srp", ablate=("furniture_relations",)).create_spatial_scorer()
        assert isinstance(srp, SRPScorer) and srp.checkpoint == CLASSIC_CHECKPOINT
