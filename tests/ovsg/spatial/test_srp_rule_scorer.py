"""SRPRuleScorer: the SRP and the geometric rules as one scorer (the mean of their log-likelihoods)."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.graph.box import box_from_center_size
from ovsg.grounding.config import GroundingConfig
from ovsg.spatial.scorer import SPATIAL_SCORERS, GeometricRuleScorer
from ovsg.spatial.srp_scorer import CLASSIC_CHECKPOINT, LOG_FLOOR, SRPRuleScorer, SRPScorer

TABLE = box_from_center_size((0.0, 0.0, 0.375), (1.6, 1.0, 0.75))[None, :]
CUP_ON_TABLE = box_from_center_size((0.2, 0.1, 0.80), (0.1, 0.1, 0.1))[None, :]
CHAIR_LEFT = box_from_center_size((-1.6, 0.0, 0.45), (0.5, 0.5, 0.9))[None, :]
CHAIR_FAR_RIGHT = box_from_center_size((6.0, 0.0, 0.45), (0.5, 0.5, 0.9))[None, :]


@pytest.fixture(scope="module")
def scorers() -> tuple[SRPRuleScorer, SRPScorer, GeometricRuleScorer]:
    return SRPRuleScorer(), SRPScorer(), GeometricRuleScorer()


def test_registered_and_the_default() -> None:
    assert SPATIAL_SCORERS.get("srp-rules") is SRPRuleScorer
    assert GroundingConfig().spatial_scorer == "srp-rules"
    assert isinstance(GroundingConfig().create_spatial_scorer(), SRPRuleScorer)


@pytest.mark.parametrize(
    ("phrase", "subject", "anchor"),
    [("on", CUP_ON_TABLE, TABLE), ("above", CUP_ON_TABLE, TABLE), ("left of", CHAIR_LEFT, TABLE)],
)
def test_log_likelihood_is_the_mean_of_the_two(scorers, phrase, subject, anchor) -> None:
    blend, srp, rules = scorers
    both = np.concatenate([subject, CHAIR_FAR_RIGHT]), np.concatenate([anchor, TABLE])
    expected = 0.5 * srp.log_score(phrase, *both) + 0.5 * rules.truth_log_score(phrase, *both)
    got = blend.log_score(phrase, *both)
    np.testing.assert_allclose(got[0], expected[0], atol=1e-9)  # a true pair: no floor reached
    assert got[0] > np.log(0.5)
    np.testing.assert_allclose(blend.score(phrase, *both), np.exp(got))


def test_clearly_false_comparative_pairs_are_tied_at_the_floor(scorers) -> None:
    blend, _, _ = scorers
    far = box_from_center_size((9.0, 0.0, 0.45), (0.5, 0.5, 0.9))[None, :]
    got = blend.log_score("left of", np.concatenate([CHAIR_FAR_RIGHT, far]), np.concatenate([TABLE, TABLE]))
    np.testing.assert_allclose(got, [LOG_FLOOR, LOG_FLOOR])  # the engine's pragmatic prior orders them
    assert blend.log_score("on", CHAIR_FAR_RIGHT, TABLE)[0] < LOG_FLOOR  # "on" is not comparative


def test_wording_the_rules_cannot_read_is_the_srps_alone(scorers) -> None:
    blend, srp, rules = scorers
    phrase = "suspended over"  # a free wording: the SRP reads it, the keyword rules do not
    with pytest.raises(ValueError):
        rules.check_phrase(phrase)
    blend.check_phrase(phrase)
    np.testing.assert_allclose(blend.log_score(phrase, CUP_ON_TABLE, TABLE), srp.log_score(phrase, CUP_ON_TABLE, TABLE))


def test_the_pragmatic_prior_is_left_to_the_engine(scorers) -> None:
    assert not scorers[0].pragmatic  # the engine adds it once, as for the SRP alone


def test_ablating_furniture_relations_builds_both_parts_classic() -> None:
    blend = GroundingConfig(ablate=("furniture_relations",)).create_spatial_scorer()
    assert isinstance(blend, SRPRuleScorer)
    assert blend.srp.checkpoint == CLASSIC_CHECKPOINT and not blend.rules.furniture


def test_a_weight_outside_zero_to_one_is_refused() -> None:
    with pytest.raises(ValueError, match="rules_weight"):
        SRPRuleScorer(rules_weight=1.5)
