"""Geometric rules, reference frames, phrase keywords and the geometric-rule scorer on hand-built boxes.

World frame: x to the right, y away from the viewer ("in front of" = smaller y), z up, metres.
"""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.graph.box import box_from_center_size, centers
from ovsg.spatial.frames import WORLD_LOOK, look_for_anchor, look_for_viewer, to_frame
from ovsg.spatial.keywords import UnknownPhraseError, base_relations_of
from ovsg.spatial.rules import BASE_RELATIONS, NEAR_DISTANCE, holds, margin
from ovsg.spatial.scorer import SPATIAL_SCORERS, GeometricRuleScorer, pragmatic_log_prior


def box(center: tuple[float, float, float], size: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> np.ndarray:
    return box_from_center_size(center, size)[None, :]  # (1, 6)


ANCHOR = box((0.0, 0.0, 0.5))  # unit cube standing on the floor at the origin
TABLE = box((0.0, 0.0, 0.375), (1.6, 1.0, 0.75))  # top at z = 0.75
CUP_ON_TABLE = box((0.2, 0.1, 0.80), (0.1, 0.1, 0.1))  # bottom at z = 0.75, over the table top
LAMP_OVER_TABLE = box((0.0, 0.0, 2.0), (0.3, 0.3, 0.2))  # hangs 1.15 m above the table top
CHAIR_UNDER_TABLE = box((0.0, 0.0, 0.25), (0.4, 0.4, 0.5))  # below the table top, inside its footprint

# subject placed clearly in each direction of ANCHOR, 1.5 m away (0.5 m gap), same height
PLACED = {
    "left": box((-1.5, 0.0, 0.5)),
    "right": box((1.5, 0.0, 0.5)),
    "front": box((0.0, -1.5, 0.5)),
    "behind": box((0.0, 1.5, 0.5)),
}
OPPOSITE = {"left": "right", "right": "left", "front": "behind", "behind": "front", "above": "under", "under": "above"}


def m(relation: str, subject: np.ndarray, anchor: np.ndarray) -> float:
    out = margin(relation, subject, anchor)
    assert out.shape == (1,)
    return float(out[0])


# --------------------------------------------------------------------------- base rules
@pytest.mark.parametrize("relation", ["left", "right", "front", "behind"])
def test_directional_relation_holds_and_opposite_does_not(relation: str) -> None:
    subject = PLACED[relation]
    assert m(relation, subject, ANCHOR) > 0.5
    assert m(OPPOSITE[relation], subject, ANCHOR) < 0
    # and the anchor is in the opposite direction of the subject
    assert m(OPPOSITE[relation], ANCHOR, subject) > 0.5
    assert m(relation, ANCHOR, subject) < 0


@pytest.mark.parametrize("relation", ["left", "right", "front", "behind"])
def test_directional_margin_holds_only_for_its_own_placement(relation: str) -> None:
    for placed, subject in PLACED.items():
        assert (m(relation, subject, ANCHOR) > 0) == (placed == relation), (relation, placed)


def test_front_means_smaller_y() -> None:
    near_viewer = box((0.0, -3.0, 0.5))
    assert m("front", near_viewer, ANCHOR) > 0
    assert m("behind", near_viewer, ANCHOR) < 0


def test_overlapping_boxes_are_on_the_side_they_stick_out_of() -> None:
    """Classic rules: a centre inside the anchor's x range is neither left nor right. Furniture-true,
    a box pushed in under the anchor's right edge (sticking out 0.3 m, centre on the right half) is
    right of it, as a chair pulled in under a desk's front is in front of it; never left of it."""
    overlapping = box((0.3, 0.0, 0.5))
    assert margin("left", overlapping, ANCHOR, furniture=False)[0] < 0
    assert margin("right", overlapping, ANCHOR, furniture=False)[0] < 0
    assert m("right", overlapping, ANCHOR) > 0 > m("left", overlapping, ANCHOR)
    resting_on_top = box((0.45, 0.0, 1.05), (0.3, 0.3, 0.1))  # sticks out, but stands on the top
    assert m("right", resting_on_top, ANCHOR) < 0


def test_cup_on_table() -> None:
    assert m("on", CUP_ON_TABLE, TABLE) > 0
    assert m("above", CUP_ON_TABLE, TABLE) > 0
    assert m("under", CUP_ON_TABLE, TABLE) < 0
    assert m("in", CUP_ON_TABLE, TABLE) < 0
    # the table is under the cup, not on it
    assert m("under", TABLE, CUP_ON_TABLE) > 0
    assert m("on", TABLE, CUP_ON_TABLE) < 0
    assert m("above", TABLE, CUP_ON_TABLE) < 0


def test_on_needs_support_and_footprint() -> None:
    hovering = box((0.2, 0.1, 1.05), (0.1, 0.1, 0.1))  # 25 cm above the table top
    beside = box((1.5, 0.0, 0.80), (0.1, 0.1, 0.1))  # at table-top height but off the table
    assert m("on", hovering, TABLE) < 0 and m("above", hovering, TABLE) > 0
    assert m("on", beside, TABLE) < 0 and m("above", beside, TABLE) < 0


def test_above_and_under() -> None:
    assert m("above", LAMP_OVER_TABLE, TABLE) > 0
    assert m("under", LAMP_OVER_TABLE, TABLE) < 0
    assert m("on", LAMP_OVER_TABLE, TABLE) < 0
    assert m("under", CHAIR_UNDER_TABLE, LAMP_OVER_TABLE) > 0
    assert m("above", CHAIR_UNDER_TABLE, LAMP_OVER_TABLE) < 0


def test_in() -> None:
    fridge = box((0.0, 0.0, 1.0), (0.8, 0.8, 2.0))
    milk = box((0.1, 0.1, 1.0), (0.1, 0.1, 0.25))
    assert m("in", milk, fridge) > 0
    assert m("in", fridge, milk) < 0
    assert m("in", box((2.0, 0.0, 1.0), (0.1, 0.1, 0.25)), fridge) < 0  # outside
    assert m("in", fridge, fridge) <= 0  # a box is not inside itself


def test_near() -> None:
    touching = box((1.0, 0.0, 0.5))  # shares a face with the anchor
    close = box((1.0 + NEAR_DISTANCE / 2, 0.0, 0.5))
    metre_away = box((2.0, 0.0, 0.5))  # 1 m gap
    assert m("near", touching, ANCHOR) > 0
    assert m("near", close, ANCHOR) > 0
    assert m("near", metre_away, ANCHOR) < 0
    assert m("near", ANCHOR, metre_away) == pytest.approx(m("near", metre_away, ANCHOR))  # symmetric


def test_margin_is_batched() -> None:
    subjects = np.concatenate([PLACED["left"], PLACED["right"], CUP_ON_TABLE])
    anchors = np.concatenate([ANCHOR, ANCHOR, TABLE])
    out = margin("left", subjects, anchors)
    assert out.shape == (3,)
    assert out[0] > 0 and out[1] < 0
    assert holds(("left",), subjects, anchors).tolist() == [True, False, False]
    assert holds(("on", "above"), subjects, anchors).tolist() == [False, False, True]
    assert holds((), subjects, anchors).tolist() == [True, True, True]


def test_single_boxes_are_accepted() -> None:
    assert margin("left", PLACED["left"][0], ANCHOR[0]).shape == (1,)


def test_unknown_base_relation() -> None:
    with pytest.raises(ValueError, match="unknown base relation 'beside'.*left, right"):
        margin("beside", ANCHOR, ANCHOR)


@pytest.mark.parametrize("relation", BASE_RELATIONS)
def test_degenerate_boxes_give_finite_margins(relation: str) -> None:
    point = np.array([[0.5, 0.5, 0.5, 0.5, 0.5, 0.5]])
    flat = np.array([[0.0, 0.0, 0.0, 1.0, 1.0, 0.0]])
    for subject, anchor in [(point, point), (point, ANCHOR), (ANCHOR, point), (flat, flat), (flat, point)]:
        with np.errstate(all="raise"):
            out = margin(relation, subject, anchor)
        assert np.all(np.isfinite(out)), (relation, subject, anchor)


# --------------------------------------------------------------------------- frames
def test_world_look_is_a_pure_translation() -> None:
    boxes = np.concatenate([ANCHOR, CUP_ON_TABLE, box((3.0, -2.0, 1.0), (0.4, 0.2, 2.0))])
    origin = np.array([[1.0, 2.0]] * 3)
    look = np.repeat(WORLD_LOOK[None, :], 3, axis=0)
    out = to_frame(boxes, look, origin)
    expected = boxes - np.array([1.0, 2.0, 0.0, 1.0, 2.0, 0.0])
    np.testing.assert_allclose(out, expected, atol=1e-12)


def test_rotation_keeps_heights_and_swaps_footprint_extents() -> None:
    b = box((2.0, 0.0, 1.0), (0.4, 0.2, 2.0))
    out = to_frame(b, np.array([[-1.0, 0.0]]), np.zeros((1, 2)))
    np.testing.assert_allclose(out[0, [2, 5]], b[0, [2, 5]])
    size = out[0, 3:] - out[0, :3]
    np.testing.assert_allclose(size, [0.2, 0.4, 2.0])  # quarter turn: x and y extents swap


def test_look_for_anchor() -> None:
    facing = np.array([[1.0, 0.0], [0.0, 1.0], [np.nan, np.nan]])
    look = look_for_anchor(facing)
    np.testing.assert_allclose(look, [[-1.0, 0.0], [0.0, -1.0], WORLD_LOOK])
    assert np.isnan(facing).sum() == 2  # the input is not modified


def test_look_for_anchor_with_partial_nan_falls_back_to_world() -> None:
    np.testing.assert_allclose(look_for_anchor(np.array([[1.0, np.nan]])), [WORLD_LOOK])


def anchor_frame(subject: np.ndarray, anchor: np.ndarray, facing: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """Subject and anchor boxes in the anchor's own frame, rotating about the anchor's centre."""
    look = look_for_anchor(np.array([facing], dtype=float))
    origin = centers(anchor)[:, :2]
    return to_frame(subject, look, origin), to_frame(anchor, look, origin)


def test_anchor_facing_plus_x_front_is_the_side_it_faces() -> None:
    in_its_face = box((2.0, 0.0, 0.5))  # larger x: on the side the anchor faces
    s, a = anchor_frame(in_its_face, ANCHOR, (1.0, 0.0))
    assert m("front", s, a) > 0 and m("behind", s, a) < 0
    assert m("left", s, a) < 0 and m("right", s, a) < 0
    # in the world frame the same object is to the right
    assert m("right", in_its_face, ANCHOR) > 0 and m("front", in_its_face, ANCHOR) < 0
    s, a = anchor_frame(box((-2.0, 0.0, 0.5)), ANCHOR, (1.0, 0.0))
    assert m("behind", s, a) > 0 and m("front", s, a) < 0


def test_anchor_facing_plus_x_left_is_toward_its_own_right_hand() -> None:
    # Facing +x, the anchor's own right hand points to -y. A person facing its front (looking -x)
    # has -y on their left, so "left of the anchor" is at smaller y.
    at_its_right_hand = box((0.0, -2.0, 0.5))
    s, a = anchor_frame(at_its_right_hand, ANCHOR, (1.0, 0.0))
    assert m("left", s, a) > 0 and m("right", s, a) < 0
    s, a = anchor_frame(box((0.0, 2.0, 0.5)), ANCHOR, (1.0, 0.0))
    assert m("right", s, a) > 0 and m("left", s, a) < 0


def test_anchor_facing_away_from_viewer_mirrors_left_and_right() -> None:
    # A chair facing +y (the way the world viewer looks): its own right hand is +x, so an object at
    # larger x is "left of the chair" in the chair's frame, but right of it in the world frame.
    chair = box((0.0, 0.0, 0.45), (0.5, 0.5, 0.9))
    at_larger_x = box((1.5, 0.0, 0.45), (0.5, 0.5, 0.9))
    s, a = anchor_frame(at_larger_x, chair, (0.0, 1.0))
    assert m("left", s, a) > 0 and m("right", s, a) < 0
    assert m("right", at_larger_x, chair) > 0 and m("left", at_larger_x, chair) < 0
    # and front/behind flip too: the chair's front is at larger y, behind it is smaller y
    s, a = anchor_frame(box((0.0, 1.5, 0.45), (0.5, 0.5, 0.9)), chair, (0.0, 1.0))
    assert m("front", s, a) > 0
    s, a = anchor_frame(box((0.0, -1.5, 0.45), (0.5, 0.5, 0.9)), chair, (0.0, 1.0))
    assert m("behind", s, a) > 0


def test_anchor_facing_the_viewer_agrees_with_world_frame() -> None:
    # Facing -y (toward the world viewer), the anchor frame's look is +y: the world look.
    for relation, subject in PLACED.items():
        s, a = anchor_frame(subject, ANCHOR, (0.0, -1.0))
        assert m(relation, s, a) == pytest.approx(m(relation, subject, ANCHOR))


def test_nan_facing_falls_back_to_world_frame() -> None:
    for relation, subject in PLACED.items():
        s, a = anchor_frame(subject, ANCHOR, (np.nan, np.nan))
        assert np.all(np.isfinite(s)) and np.all(np.isfinite(a))
        assert m(relation, s, a) == pytest.approx(m(relation, subject, ANCHOR))


def test_vertical_relations_do_not_depend_on_frame() -> None:
    for facing in [(1.0, 0.0), (0.0, 1.0), (-0.6, 0.8)]:
        s, a = anchor_frame(CUP_ON_TABLE, TABLE, facing)
        assert m("on", s, a) > 0 and m("under", s, a) < 0


def test_look_for_viewer() -> None:
    look = look_for_viewer(np.array([0.0, -2.0]), np.array([[0.0, 3.0], [4.0, -2.0], [0.0, -2.0]]))
    np.testing.assert_allclose(look, [[0.0, 1.0], [1.0, 0.0], WORLD_LOOK])  # viewer on the target: world look
    assert np.all(np.isfinite(look))


# --------------------------------------------------------------------------- keywords
@pytest.mark.parametrize(
    "phrase, relations",
    [
        ("on the left side of", ("left",)),
        ("in front of", ("front",)),
        ("at the left front corner of", ("front", "left")),
        ("on top of", ("on",)),
        ("beneath", ("under",)),
        ("in", ("in",)),
        ("inside", ("in",)),
        ("next to", ("near",)),
        ("near", ("near",)),
        ("at the back of", ("behind",)),
        ("right to", ("right",)),
        ("behind and to the left of", ("behind", "left")),
        ("Above", ("above",)),
        ("on", ("on",)),
    ],
)
def test_base_relations_of(phrase: str, relations: tuple[str, ...]) -> None:
    assert base_relations_of(phrase) == relations


@pytest.mark.parametrize("phrase, word", [("hovering", "hovering"), ("xyzzy of", "xyzzy"), ("left of the mug", "mug")])
def test_unknown_phrase_names_the_word(phrase: str, word: str) -> None:
    with pytest.raises(UnknownPhraseError, match=f"'{word}'"):
        base_relations_of(phrase)


@pytest.mark.parametrize("phrase", ["of the", "", "from"])
def test_phrase_without_relation_word(phrase: str) -> None:
    with pytest.raises(UnknownPhraseError, match="no relation word"):
        base_relations_of(phrase)


@pytest.mark.parametrize("phrase", ["left and right of", "in front of and behind", "above and under"])
def test_contradictory_phrase(phrase: str) -> None:
    with pytest.raises(UnknownPhraseError, match="opposite directions"):
        base_relations_of(phrase)


def test_unknown_phrase_error_is_a_value_error() -> None:
    assert issubclass(UnknownPhraseError, ValueError)


# --------------------------------------------------------------------------- the geometric-rule scorer
@pytest.fixture
def scorer() -> GeometricRuleScorer:
    return GeometricRuleScorer()


def test_scorer_is_registered() -> None:
    assert SPATIAL_SCORERS.get("rules") is GeometricRuleScorer


@pytest.mark.parametrize(
    "phrase, true_pair, false_pair",
    [
        ("on the left side of", (PLACED["left"], ANCHOR), (PLACED["right"], ANCHOR)),
        ("in front of", (PLACED["front"], ANCHOR), (PLACED["behind"], ANCHOR)),
        ("at the back of", (PLACED["behind"], ANCHOR), (PLACED["front"], ANCHOR)),
        ("on top of", (CUP_ON_TABLE, TABLE), (TABLE, CUP_ON_TABLE)),
        ("beneath", (CHAIR_UNDER_TABLE, LAMP_OVER_TABLE), (LAMP_OVER_TABLE, CHAIR_UNDER_TABLE)),
        ("next to", (box((1.1, 0.0, 0.5)), ANCHOR), (box((2.5, 0.0, 0.5)), ANCHOR)),
    ],
)
def test_scorer_prefers_the_true_pair(
    scorer: GeometricRuleScorer,
    phrase: str,
    true_pair: tuple[np.ndarray, np.ndarray],
    false_pair: tuple[np.ndarray, np.ndarray],
) -> None:
    subjects = np.concatenate([true_pair[0], false_pair[0]])
    anchors = np.concatenate([true_pair[1], false_pair[1]])
    p = scorer.score(phrase, subjects, anchors)
    assert p.shape == (2,)
    assert np.all((p >= 0) & (p <= 1))
    assert p[0] > 0.5 > p[1]


def test_scorer_prefers_the_nearer_of_two_cups_left_of_the_machine(scorer: GeometricRuleScorer) -> None:
    machine = box((0.0, 0.0, 0.9), (0.3, 0.3, 0.35))
    near_cup = box((-0.35, 0.0, 0.8), (0.1, 0.1, 0.11))
    far_cup = box((-2.0, 0.0, 0.8), (0.1, 0.1, 0.11))
    p = scorer.score("left of", np.concatenate([near_cup, far_cup]), np.concatenate([machine, machine]))
    assert m("left", near_cup, machine) > 0 and m("left", far_cup, machine) > 0  # both are left of it
    assert p[0] > p[1]


def test_pragmatic_prior_prefers_the_nearer_and_the_straight_ahead() -> None:
    machine = box((0.0, 0.0, 0.9), (0.3, 0.3, 0.35))
    near_cup, far_cup = box((-0.35, 0.0, 0.8), (0.1, 0.1, 0.11)), box((-2.0, 0.0, 0.8), (0.1, 0.1, 0.11))
    prior = pragmatic_log_prior("left of", np.concatenate([near_cup, far_cup]), np.repeat(machine, 2, axis=0))
    assert prior[0] > prior[1]
    straight, diagonal = box((0.0, -1.5, 0.5)), box((1.5, -1.5, 0.5))
    prior = pragmatic_log_prior("in front of", np.concatenate([straight, diagonal]), np.repeat(ANCHOR, 2, axis=0))
    assert prior[0] > prior[1]
    for phrase in ("on top of", "xyzzy of"):  # no preference beyond truth, or a phrase nobody can read
        np.testing.assert_array_equal(pragmatic_log_prior(phrase, near_cup, machine), [0.0])


def test_rule_scorer_is_its_margins_plus_the_prior(scorer: GeometricRuleScorer) -> None:
    from scipy.special import log_expit

    assert scorer.pragmatic  # so the engine does not add the prior a second time
    subject, anchor = box((-1.6, 0.2, 0.45), (0.5, 0.5, 0.9)), TABLE
    want = log_expit(m("left", subject, anchor) / scorer.temperature) + pragmatic_log_prior("left of", subject, anchor)
    np.testing.assert_allclose(scorer.log_score("left of", subject, anchor), want)


def test_scorer_compound_phrase_needs_every_relation(scorer: GeometricRuleScorer) -> None:
    left_front = box((-1.5, -1.5, 0.5))
    subjects = np.concatenate([left_front, PLACED["left"], PLACED["front"]])
    p = scorer.score("at the left front corner of", subjects, np.repeat(ANCHOR, 3, axis=0))
    assert p[0] > 0.5 and p[1] < 0.5 and p[2] < 0.5


def test_scorer_output_on_a_batch_is_in_unit_interval(scorer: GeometricRuleScorer) -> None:
    rng = np.random.default_rng(0)
    c = rng.uniform(-3, 3, size=(64, 3))
    s = rng.uniform(0.0, 1.5, size=(64, 3))
    s[:4] = 0.0  # degenerate boxes too
    subjects = np.concatenate([c - s / 2, c + s / 2], axis=1)
    anchors = subjects[::-1].copy()
    for phrase in ["left of", "on top of", "in", "near", "at the right back corner of", "under"]:
        p = scorer.score(phrase, subjects, anchors)
        assert p.shape == (64,)
        assert np.all(np.isfinite(p)) and np.all((p >= 0) & (p <= 1)), phrase


def test_scorer_check_phrase(scorer: GeometricRuleScorer) -> None:
    scorer.check_phrase("on the left side of")
    with pytest.raises(ValueError, match="'hovering'"):
        scorer.check_phrase("hovering")
    with pytest.raises(UnknownPhraseError):
        scorer.score("xyzzy of", ANCHOR, ANCHOR)


@pytest.mark.parametrize("kwargs", [{"temperature": 0.0}, {"proximity_scale": -1.0}])
def test_scorer_rejects_bad_settings(kwargs: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="must be positive"):
        GeometricRuleScorer(**kwargs)
