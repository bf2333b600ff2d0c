"""Synthetic SRP pose pairs: balance, determinism, agreement with the rules, frames, degenerate boxes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from data_synth.box_stats import builtin_box_stats, load_box_stats
from data_synth.phrases import AugmentConfig, PhraseFeatures, drop_variants
from data_synth.pose_pairs import FRAMES, SOURCES, PosePairConfig, generate, read_back, write
from ovsg.graph.box import centers
from ovsg.scenes.scannet import default_data_root
from ovsg.spatial.frames import to_frame
from ovsg.spatial.phrases import HELDOUT_TABLE, load_phrase_table
from ovsg.spatial.rules import BASE_RELATIONS, holds, margin

HAVE_SCANNET = (default_data_root() / "scannet" / "objects.jsonl.gz").is_file()
N = 20_000


@pytest.fixture(scope="module")
def stats():
    """ScanNet TRAIN statistics when the shared data is there, else the builtin table."""
    return load_box_stats(split="train") if HAVE_SCANNET else builtin_box_stats()


@pytest.fixture(scope="module")
def pairs(stats):
    return generate(PosePairConfig(n_pairs=N), np.random.default_rng(0), stats)


def test_every_base_relation_is_well_represented(pairs) -> None:
    rate = dict(zip(BASE_RELATIONS, pairs.relations().mean(axis=0)))
    for rel in ("left", "right", "front", "behind"):
        assert 0.2 < rate[rel] < 0.45, (rel, rate[rel])
    for rel in ("in", "on", "above", "under"):  # the reference code had vertical relations under 1%
        assert rate[rel] > 0.05, (rel, rate[rel])
    assert 0.2 < rate["near"] < 0.5, rate["near"]  # not true of most pairs


def test_every_phrase_combination_has_positives_and_negatives(pairs) -> None:
    rel = pairs.relations()
    table = load_phrase_table()
    for combo in table.combinations():
        cols = [BASE_RELATIONS.index(r) for r in combo]
        rate = rel[:, cols].all(axis=1).mean()
        assert 0.02 < rate < 0.6, (combo, rate)


def test_frames_and_sources_are_mixed(pairs) -> None:
    for i, name in enumerate(FRAMES):
        assert (pairs.frame == i).mean() > 0.2, name
    assert (pairs.source == SOURCES.index("constructed")).mean() > 0.5
    assert 0.25 < pairs.hard.mean() / (pairs.source == 0).mean() < 0.45


def test_hard_negatives_sit_close_to_the_boundary(pairs) -> None:
    """Hard "left front vs left back" style negatives: the violated margin is small."""
    subject, anchor = pairs.framed()
    near_margin = margin("near", subject[pairs.hard], anchor[pairs.hard])
    # some hard negatives are "just beyond near": gap between the threshold and 0.25 m past it
    just_far = (near_margin < 0) & (near_margin > -0.26)
    assert just_far.mean() > 0.05


def test_some_boxes_are_degenerate_and_everything_is_finite(pairs) -> None:
    assert np.isfinite(pairs.subject).all() and np.isfinite(pairs.anchor).all()
    flat = (pairs.subject[:, 3:] - pairs.subject[:, :3] <= 0).any(axis=1) | (
        pairs.anchor[:, 3:] - pairs.anchor[:, :3] <= 0
    ).any(axis=1)
    assert 0.01 < flat.mean() < 0.15
    assert np.isfinite(np.stack([margin(r, *pairs.framed()) for r in BASE_RELATIONS])).all()


def test_deterministic_for_a_seed(stats) -> None:
    cfg = PosePairConfig(n_pairs=500)
    a = generate(cfg, np.random.default_rng(7), stats)
    b = generate(cfg, np.random.default_rng(7), stats)
    c = generate(cfg, np.random.default_rng(8), stats)
    np.testing.assert_array_equal(a.subject, b.subject)
    np.testing.assert_array_equal(a.look, b.look)
    assert not np.array_equal(a.subject, c.subject)


def test_labels_are_the_rules_in_the_pairs_frame(pairs) -> None:
    """relations() is exactly rules.holds on the boxes expressed with frames.to_frame about the anchor."""
    sub = pairs.take(np.arange(300))
    origin = centers(sub.anchor)[:, :2]
    s, a = to_frame(sub.subject, sub.look, origin), to_frame(sub.anchor, sub.look, origin)
    rel = sub.relations()
    for j, name in enumerate(BASE_RELATIONS):
        np.testing.assert_array_equal(rel[:, j], holds((name,), s, a))


def test_world_frame_pairs_are_in_world_axes(pairs) -> None:
    world = pairs.frame == FRAMES.index("world")
    np.testing.assert_allclose(pairs.look[world], np.tile([0.0, 1.0], (int(world.sum()), 1)))


def test_config_rejects_bad_values() -> None:
    with pytest.raises(ValueError, match="n_pairs"):
        PosePairConfig(n_pairs=0)
    with pytest.raises(ValueError, match="hard_negative_rate"):
        PosePairConfig(hard_negative_rate=2.0)


def test_builtin_stats_work_without_data() -> None:
    pairs = generate(PosePairConfig(n_pairs=300, box_stats="builtin"), np.random.default_rng(0), builtin_box_stats())
    assert len(pairs) == 300 and (pairs.source != SOURCES.index("real")).all()


def test_missing_data_root_is_a_clear_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="data.box_stats=builtin"):
        load_box_stats(tmp_path, "train")


def test_write_and_read_back_with_manifest(tmp_path: Path, stats) -> None:
    cfg = PosePairConfig(n_pairs=200)
    pairs = generate(cfg, np.random.default_rng(3), stats)
    folder = write(pairs, tmp_path / "set", cfg, seed=3)
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["generator"] == "data_synth.pose_pairs" and manifest["seed"] == 3
    assert manifest["counts"]["pairs"] == 200 and set(manifest["counts"]["frames"]) == set(FRAMES)
    back = read_back(folder / "pairs.safetensors")
    np.testing.assert_allclose(back.subject, pairs.subject, atol=1e-5)


def test_packaged_eval_set_matches_its_manifest() -> None:
    folder = Path(__file__).resolve().parents[2] / "ovsg" / "data" / "srp_eval_v2"
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["config"]["split"] == "val"  # ScanNet VAL statistics, never the training scenes
    back = read_back(folder / "pairs.safetensors")
    assert manifest["counts"]["relation_positives"] == {
        r: int(v) for r, v in zip(BASE_RELATIONS, back.relations().sum(axis=0))
    }


# --------------------------------------------------------------------------- phrase augmentation
def test_word_drop_keeps_relation_words() -> None:
    variants = drop_variants("just to the left of")
    assert "just the left of" in variants and "just to the left" in variants
    assert all("just" in v and "left" in v for v in variants)
    assert drop_variants("under") == []


def test_no_training_variant_is_a_heldout_phrasing() -> None:
    heldout = frozenset(load_phrase_table(HELDOUT_TABLE).texts())
    assert "just left of" in drop_variants("just to the left of")  # it would leak without exclude
    train = load_phrase_table()
    for phrase in train.texts():
        assert not set(drop_variants(phrase, 2, heldout)) & heldout


class _StubEncoder:
    encoder_id, dim = "stub", 4

    def encode(self, texts):
        rng = np.random.default_rng(0)
        x = rng.normal(size=(len(texts), 4)).astype(np.float32)
        return x / np.linalg.norm(x, axis=1, keepdims=True)


def test_phrase_features_sample_one_phrasing_per_combination() -> None:
    import torch

    table = load_phrase_table()
    feats = PhraseFeatures(table, _StubEncoder(), AugmentConfig(word_drop=0.5, noise_std=0.05))  # type: ignore[arg-type]
    g1, g2 = torch.Generator().manual_seed(0), torch.Generator().manual_seed(0)
    text, masks = feats.sample(g1)
    assert text.shape == (len(table.combinations()), 4) and masks.shape == (len(text), len(BASE_RELATIONS))
    assert {tuple(m.tolist()) for m in masks} == {tuple(r in c for r in BASE_RELATIONS) for c in table.combinations()}
    torch.testing.assert_close(text.norm(dim=1), torch.ones(len(text)))
    torch.testing.assert_close(text, feats.sample(g2)[0])  # seeded
