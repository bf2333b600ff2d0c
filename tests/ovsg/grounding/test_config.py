"""GroundingConfig: ablations are named parts, checked when the config is made."""

from __future__ import annotations

import argparse

import pytest

from ovsg.grounding.config import ABLATABLE_PARTS, GroundingConfig, add_ablate_argument


def test_ablate_is_a_sorted_set_of_known_parts():
    config = GroundingConfig(ablate=("trees", "negation", "trees"))
    assert config.ablate == ("negation", "trees")
    assert not config.uses("trees") and config.uses("attributes")


def test_unknown_part_is_refused_with_the_choices():
    with pytest.raises(ValueError, match="unknown part.*'colours'.*choose from: trees"):
        GroundingConfig(ablate=("colours",))
    with pytest.raises(ValueError, match="unknown grounding part"):
        GroundingConfig().uses("colours")


def test_ablate_argument_repeats_and_checks_choices(capsys):
    parser = argparse.ArgumentParser()
    add_ablate_argument(parser)
    assert parser.parse_args(["--ablate", "trees", "--ablate", "polarity"]).ablate == ["trees", "polarity"]
    assert parser.parse_args([]).ablate == []
    with pytest.raises(SystemExit):
        parser.parse_args(["--ablate", "everything"])
    assert set(ABLATABLE_PARTS) <= set(capsys.readouterr().err.replace(",", " ").replace("'", " ").split())
