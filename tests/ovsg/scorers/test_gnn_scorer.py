"""The "gnn" graph scorer with the committed checkpoint (checkpoints/gnn/gnn_base.safetensors) on the demo scene."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.query.dsl import parse_dsl
from ovsg.scorers import SCORERS
from ovsg.scorers.gnn_scorer import DEFAULT_CHECKPOINT, load_gnn

needs_checkpoint = pytest.mark.skipif(
    not DEFAULT_CHECKPOINT.is_file(),
    reason=f"no committed GNN checkpoint at {DEFAULT_CHECKPOINT} (train one: python train/gnn.py)",
)

# (query, id of the demo-scene cup it names), as in tests/ovsg/grounding/test_demo_grounding.py
QUERIES = [
    ("target @ cup; zoro {agent} -- likes [abstract] -- cup", 3),
    ("target @ cup; zoro {agent} -- dislikes [abstract] -- cup", 4),
    ("target @ cup; cup -- right of -- espresso machine", 3),
]


def test_gnn_is_registered() -> None:
    assert "gnn" in SCORERS


@needs_checkpoint
def test_scores_have_one_entry_per_candidate(demo_graph) -> None:
    grounder = Grounder(demo_graph, GroundingConfig(method="gnn"))
    table = grounder.match_table(parse_dsl(QUERIES[0][0]).star())
    scored = SCORERS.get("gnn")(table, grounder.config.scoring)
    assert scored.scores.shape == (len(table.candidates),)
    assert len(scored.best_pair) == len(table.edges)
    assert np.isfinite(scored.scores).all() and scored.scores.max() == pytest.approx(1.0)


@needs_checkpoint
@pytest.mark.parametrize("query,expected", QUERIES)
def test_gnn_picks_the_cup_the_context_names(demo_graph, query: str, expected: int) -> None:
    results = Grounder(demo_graph, GroundingConfig(method="gnn")).ground(query)
    assert results[0].node.id == expected
    assert results[0].score >= results[1].score
    assert results[0].explanation["edges"][0]["matched"] is not None


def test_missing_checkpoint_fails_clearly(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="train/gnn.py"):
        load_gnn(tmp_path / "nowhere")


def test_mismatched_checkpoint_fails_clearly(tmp_path: Path) -> None:
    from ovsg.models import create_model, export

    export(create_model("gnn_base"), tmp_path / "old", {"features": {"version": 0}})
    with pytest.raises(ValueError, match="features.version"):
        load_gnn(tmp_path / "old")
