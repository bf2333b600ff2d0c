"""SRPScorer: the committed default checkpoint on hand-built pose pairs, card checks, engine integration."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ovsg.graph.box import box_from_center_size
from ovsg.spatial.phrases import load_phrase_table
from ovsg.spatial.scorer import SPATIAL_SCORERS
from ovsg.spatial.srp_scorer import DEFAULT_CHECKPOINT, SRPScorer


def box(center: tuple[float, float, float], size: tuple[float, float, float]) -> np.ndarray:
    return box_from_center_size(center, size)[None, :]


TABLE = box((0.0, 0.0, 0.375), (1.6, 1.0, 0.75))  # top at z = 0.75
CUP_ON_TABLE = box((0.2, 0.1, 0.80), (0.1, 0.1, 0.1))
LAMP_OVER_TABLE = box((0.0, 0.0, 2.0), (0.3, 0.3, 0.2))
CHAIR_LEFT = box((-1.6, 0.0, 0.45), (0.5, 0.5, 0.9))  # 0.55 m left of the table's left edge
CHAIR_FRONT = box((0.0, -1.1, 0.45), (0.5, 0.5, 0.9))  # 0.35 m in front of its front edge

needs_checkpoint = pytest.mark.skipif(
    not DEFAULT_CHECKPOINT.with_suffix(".json").is_file(),
    reason=f"no committed SRP checkpoint at {DEFAULT_CHECKPOINT} (train one: python train/srp.py)",
)


@pytest.fixture(scope="module")
def srp() -> SRPScorer:
    return SRPScorer()


def s(scorer: SRPScorer, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> float:
    out = scorer.score(phrase, subject, anchor)
    assert out.shape == (len(subject),)
    return float(out[0])


def test_registered() -> None:
    assert SPATIAL_SCORERS.get("srp") is SRPScorer
    assert SPATIAL_SCORERS.get("SRP") is SRPScorer


@needs_checkpoint
def test_scores_are_probabilities(srp: SRPScorer) -> None:
    rng = np.random.default_rng(0)
    lo = rng.uniform(-3, 3, (2, 200, 3))
    sub, anc = (np.concatenate([lo[i], lo[i] + rng.uniform(0, 1, (200, 3))], axis=1) for i in range(2))
    p = srp.score("at the left front corner of", sub, anc)
    assert p.shape == (200,) and np.all((p >= 0) & (p <= 1))
    assert srp.score("left of", np.zeros((0, 6)), np.zeros((0, 6))).shape == (0,)


@needs_checkpoint
def test_cup_on_table(srp: SRPScorer) -> None:
    assert s(srp, "on top of", CUP_ON_TABLE, TABLE) > 0.5
    assert s(srp, "on top of", CUP_ON_TABLE, TABLE) > s(srp, "under", CUP_ON_TABLE, TABLE)
    assert s(srp, "under", CUP_ON_TABLE, TABLE) < 0.5
    # the table is under the cup, not on it
    assert s(srp, "beneath", TABLE, CUP_ON_TABLE) > s(srp, "on top of", TABLE, CUP_ON_TABLE)


@needs_checkpoint
def test_free_wording_and_composition(srp: SRPScorer) -> None:
    assert s(srp, "hanging above", LAMP_OVER_TABLE, TABLE) > 0.5
    assert s(srp, "on top of", LAMP_OVER_TABLE, TABLE) < 0.5  # above, but not resting on it
    assert s(srp, "to the left of", CHAIR_LEFT, TABLE) > 0.5 > s(srp, "to the right of", CHAIR_LEFT, TABLE)
    assert s(srp, "in front of", CHAIR_FRONT, TABLE) > 0.5 > s(srp, "behind", CHAIR_FRONT, TABLE)
    # left front needs both: the chair straight left of the table is not at its left front corner
    left_front = box((-1.6, -1.1, 0.45), (0.5, 0.5, 0.9))
    assert s(srp, "at the left front corner of", left_front, TABLE) > 0.5
    assert s(srp, "at the left front corner of", CHAIR_LEFT, TABLE) < 0.5
    # new wording, not in the training table
    assert "off to the left of" not in load_phrase_table().phrases
    assert s(srp, "Off to the LEFT of", CHAIR_LEFT, TABLE) > 0.5


@needs_checkpoint
def test_degenerate_boxes_score_finitely(srp: SRPScorer) -> None:
    point = np.array([[0.2, 0.1, 0.75, 0.2, 0.1, 0.75]])
    flat = np.array([[-0.8, -0.5, 0.75, 0.8, 0.5, 0.75]])
    assert np.isfinite(srp.score("on", point, flat)).all()
    with pytest.raises(ValueError, match="NaN"):
        srp.score("on", np.full((1, 6), np.nan), TABLE)


@needs_checkpoint
def test_check_phrase_accepts_free_wording(srp: SRPScorer) -> None:
    srp.check_phrase("somewhere towards the back left of")
    with pytest.raises(ValueError, match="non-empty"):
        srp.check_phrase("   ")


@needs_checkpoint
def test_card_records_what_it_was_trained_with() -> None:
    card = json.loads(DEFAULT_CHECKPOINT.with_suffix(".json").read_text())
    assert card["arch"] == "srp" and card["text_encoder"]["name"] == "minilm" and card["text_encoder"]["dim"] == 384
    assert card["phrase_table"]["hash"] == load_phrase_table().hash
    assert card["metrics"]["heldout/acc"] > 90 and card["git_sha"] and not card["git_sha"].endswith("-dirty")
    assert DEFAULT_CHECKPOINT.stat().st_size < 5_000_000


# --------------------------------------------------------------------------- card mismatches
@pytest.fixture
def tiny_checkpoint(tmp_path: Path, encoders) -> Path:
    """An untrained SRP exported with a valid card for the packaged MiniLM."""
    from ovsg.models import create_model, export

    table = load_phrase_table()
    model = create_model("srp_base", hidden=16, head_hidden=8, pose_layers=2)
    card = {
        "text_encoder": {"name": "minilm", "options": {}, "id": encoders.object.encoder_id, "dim": 384},
        "phrase_table": {"name": table.name, "hash": table.hash},
    }
    return export(model, tmp_path / "tiny", card)


def _edit_card(ckpt: Path, **changes: object) -> None:
    card = json.loads(ckpt.with_suffix(".json").read_text())
    for key, value in changes.items():
        section, field = key.split("__")
        card[section][field] = value
    ckpt.with_suffix(".json").write_text(json.dumps(card))


def test_tiny_checkpoint_loads(tiny_checkpoint: Path) -> None:
    scorer = SRPScorer(tiny_checkpoint)
    assert scorer.score("near", TABLE, CUP_ON_TABLE).shape == (1,)


def test_scoring_reads_phrases_through_the_models_templates(tiny_checkpoint: Path, encoders) -> None:
    """Inference computes the text feature training computed: the phrase set in the card's templates."""
    import torch

    scorer = SRPScorer(tiny_checkpoint)
    model = scorer.model
    assert len(model.config.phrase_templates) > 1  # the preset's, recorded in the card
    with torch.no_grad():
        text = model.encode_text(model.phrase_features(encoders.object, ["just left of"]))
        pose = model.pose_from_boxes(torch.from_numpy(CHAIR_LEFT), torch.from_numpy(TABLE)).float()
        want = torch.sigmoid(model.fuse(model.encode_pose(pose), text)).numpy()
    np.testing.assert_allclose(scorer.score("Just  LEFT of", CHAIR_LEFT, TABLE), want, rtol=1e-5)
    grid = scorer.score_grid(["just left of", "near"], CHAIR_LEFT, TABLE)
    np.testing.assert_allclose(grid[:, 0], want, rtol=1e-5)


@needs_checkpoint
def test_comparative_phrases_are_floored_and_others_are_not(srp: SRPScorer) -> None:
    """Below p = 0.001 a "near" score carries no order, so the engine's prior decides; "on" keeps its own."""
    from ovsg.spatial.srp_scorer import LOG_FLOOR

    rng = np.random.default_rng(0)
    centres = rng.uniform(-5, 5, size=(64, 3))
    subjects = np.concatenate([centres - 0.2, centres + 0.2], axis=1)
    anchors = np.repeat(TABLE, 64, axis=0)
    for phrase, floored in (("near", True), ("on", False)):
        raw = np.log(np.maximum(srp.score(phrase, subjects, anchors), np.finfo(float).tiny))
        assert np.any(raw < LOG_FLOOR)  # far-off boxes: clearly false
        want = np.maximum(raw, LOG_FLOOR) if floored else raw
        np.testing.assert_allclose(srp.log_score(phrase, subjects, anchors), want)


@pytest.mark.parametrize(
    "changes,message",
    [
        ({"text_encoder__dim": 512}, r"text_encoder.dim is 512 in its card but 384 here"),
        (
            {"text_encoder__id": "clip:ViT-B-32:x.pt"},
            r"text_encoder.id is 'clip:ViT-B-32:x.pt' in its card but 'minilm",
        ),
        ({"phrase_table__hash": "0" * 64}, r"phrase_table.hash is '0000.*' in its card but '[0-9a-f]{64}' here"),
        ({"phrase_table__name": "srp_phrases_v9"}, r"phrase table 'srp_phrases_v9', which this ovsg does not ship"),
        # the weights are read against the card before the encoder loads: their shapes say 384
        ({"model__text_dim": 512}, r"shapes do not match its card: \S+ is \[16, 384\] in the file, \[16, 512\]"),
    ],
)
def test_mismatched_card_is_a_clear_error(tiny_checkpoint: Path, changes: dict, message: str) -> None:
    _edit_card(tiny_checkpoint, **changes)
    with pytest.raises(ValueError, match=message):
        SRPScorer(tiny_checkpoint)


def test_missing_checkpoint(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="python train/srp.py"):
        SRPScorer(tmp_path / "nothing")


def test_corrupt_weights_are_a_clear_error(tiny_checkpoint: Path, tmp_path: Path) -> None:
    other = tmp_path / "other.safetensors"
    shutil.copy(tiny_checkpoint, other)
    shutil.copy(tiny_checkpoint.with_suffix(".json"), other.with_suffix(".json"))
    _edit_card(other, model__hidden=32)
    with pytest.raises(ValueError, match="shapes do not match its card: .* for the srp model the card describes"):
        SRPScorer(other)


# --------------------------------------------------------------------------- engine and imports
@needs_checkpoint
@pytest.mark.parametrize(
    "query,expected",
    [("target @ cup; cup -- on top of -- coffee table", 8), ("target @ cup; cup -- on -- shelf", 6)],
)
def test_grounding_with_the_srp(demo_graph, srp: SRPScorer, query: str, expected: int) -> None:
    from ovsg.grounding.config import GroundingConfig
    from ovsg.grounding.engine import Grounder

    results = Grounder(demo_graph, GroundingConfig(spatial_scorer="srp"), spatial_scorer=srp).ground(query)
    assert results[0].node.id == expected


def test_registering_the_scorer_imports_no_torch() -> None:
    code = "import sys, ovsg.spatial.srp_scorer, ovsg.evaluation.srp_eval; print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "False", out.stderr
