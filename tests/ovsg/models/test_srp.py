"""SRPModel: shapes, the pose normalisation's invariances, export -> load round trips, strict loading, cards."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pytest
import torch

from ovsg.models import (
    MODELS,
    SRPConfig,
    SRPModel,
    add_model_config,
    checkpoint_files,
    create_model,
    export,
    list_models,
    load,
    model_config,
    normalise_pose,
    read_card,
    verify_card,
)
from ovsg.models.srp import PHRASE_SLOT, POSE_DIM, phrase_features


def boxes(*rows: tuple[float, ...]) -> torch.Tensor:
    return torch.tensor(rows, dtype=torch.float64)


TABLE = boxes((-0.8, -0.5, 0.0, 0.8, 0.5, 0.75))
CUP = boxes((0.15, 0.05, 0.75, 0.25, 0.15, 0.85))
TINY = SRPConfig(text_dim=8, hidden=16, pose_layers=3, text_layers=1, head_hidden=8, head_layers=2)


def test_forward_and_grid_shapes() -> None:
    model = SRPModel(TINY)
    pose = torch.randn(5, POSE_DIM)
    text = torch.randn(5, 8)
    assert model(pose, text).shape == (5,)
    assert model.grid_logits(pose, torch.randn(3, 8)).shape == (5, 3)


def test_grid_equals_rowwise_forward() -> None:
    torch.manual_seed(0)
    model = SRPModel(TINY).eval()
    pose, text = torch.randn(4, POSE_DIM), torch.randn(3, 8)
    grid = model.grid_logits(pose, text)
    for j in range(3):
        torch.testing.assert_close(grid[:, j], model(pose, text[j].expand(4, 8)))


def test_normalise_pose_layout_and_anchor_at_origin() -> None:
    pose = normalise_pose(CUP, TABLE, scale=1.0)
    assert pose.shape == (1, 18)
    torch.testing.assert_close(pose[0, 9:12], torch.zeros(3, dtype=torch.float64))  # anchor centre
    # subject centre, min, max relative to the table's centre (0, 0, 0.375), through asinh
    expected_min = torch.asinh(torch.tensor([0.15, 0.05, 0.375], dtype=torch.float64))
    torch.testing.assert_close(pose[0, 3:6], expected_min)


def test_normalise_pose_is_translation_invariant() -> None:
    shift = torch.tensor([3.0, -7.5, 1.2, 3.0, -7.5, 1.2], dtype=torch.float64)
    torch.testing.assert_close(normalise_pose(CUP + shift, TABLE + shift, 1.0), normalise_pose(CUP, TABLE, 1.0))


def test_normalise_pose_is_monotone_and_bounded_for_far_boxes() -> None:
    far = [boxes((d, 0.0, 0.0, d + 1.0, 1.0, 1.0)) for d in (1.0, 10.0, 100.0, 1e4)]
    xs = [float(normalise_pose(b, TABLE, 1.0)[0, 0]) for b in far]
    assert xs == sorted(xs) and xs[-1] < 15


@pytest.mark.parametrize(
    "subject,anchor",
    [
        (boxes((0.5,) * 6), boxes((0.5,) * 6)),  # two points at one spot
        (boxes((0.0, 0.0, 0.0, 1.0, 1.0, 0.0)), boxes((0.2,) * 6)),  # flat box, point anchor
        (CUP, boxes((0.0, 0.0, 0.0, 0.0, 0.0, 0.0))),
    ],
)
def test_zero_extent_boxes_are_safe(subject: torch.Tensor, anchor: torch.Tensor) -> None:
    pose = normalise_pose(subject, anchor, 1.0)
    assert torch.isfinite(pose).all()
    model = SRPModel(TINY)
    assert torch.isfinite(model(model.pose_from_boxes(subject, anchor).float(), torch.randn(1, 8))).all()


def test_config_validation() -> None:
    with pytest.raises(ValueError, match="pose_scale must be positive"):
        SRPConfig(pose_scale=0.0)
    with pytest.raises(ValueError, match="hidden must be a positive integer"):
        SRPConfig(hidden=0)


def test_phrase_template_validation() -> None:
    for bad in ([], "the cup is {phrase} the table.", ["no slot here"], ["{phrase} and {phrase}"]):
        with pytest.raises(ValueError, match="phrase_templates"):
            SRPConfig(phrase_templates=bad)  # type: ignore[arg-type]
    assert SRPConfig(phrase_templates=["a {phrase} b"]).phrase_templates == ("a {phrase} b",)


class WordEncoder:
    """A deterministic stand-in: a sentence's feature is the normalised sum of fixed per-word vectors."""

    encoder_id, dim = "words", 16

    def encode(self, texts: list[str]) -> np.ndarray:
        out = np.zeros((len(texts), self.dim))
        for i, text in enumerate(texts):
            for word in text.split():
                out[i] += np.random.default_rng(sum(map(ord, word))).normal(size=self.dim)
        return out / np.linalg.norm(out, axis=1, keepdims=True)


def test_phrase_features_average_the_templates() -> None:
    encoder = WordEncoder()
    bare = phrase_features(encoder, ["left of", "on"], [PHRASE_SLOT])
    torch.testing.assert_close(bare, torch.from_numpy(encoder.encode(["left of", "on"])).float())
    templates = ["the cup is {phrase} the table.", "an object {phrase} another object."]
    got = phrase_features(encoder, ["left of", "on"], templates)
    sentences = [encoder.encode([t.replace(PHRASE_SLOT, p) for t in templates]).sum(0) for p in ("left of", "on")]
    want = torch.from_numpy(np.stack([v / np.linalg.norm(v) for v in sentences])).float()
    torch.testing.assert_close(got, want)
    model = SRPModel(SRPConfig(text_dim=16, hidden=8, head_hidden=8, phrase_templates=tuple(templates)))
    torch.testing.assert_close(model.phrase_features(encoder, ["left of", "on"]), want)


def test_registry_and_presets() -> None:
    assert MODELS.get("srp") is SRPModel
    assert "srp_base" in list_models()
    assert model_config("SRP-Base")["arch"] == "srp"
    with pytest.raises(ValueError, match="unknown model 'nope'.*srp_base"):
        create_model("nope")
    with pytest.raises(ValueError, match="unknown config field.*widht"):
        create_model("srp_base", widht=3)


def test_add_model_config(tmp_path: Path) -> None:
    path = tmp_path / "srp_test_tiny.json"
    path.write_text(json.dumps({"arch": "srp", **asdict(TINY)}))
    assert add_model_config(path) == "srp_test_tiny"
    assert create_model("srp_test_tiny").config == TINY
    bad = tmp_path / "no_arch.json"
    bad.write_text(json.dumps({"hidden": 3}))
    with pytest.raises(ValueError, match="missing the 'arch' key"):
        add_model_config(bad)


@pytest.mark.parametrize("name", [n for n in list_models() if model_config(n)["arch"] == "srp"])
def test_export_load_round_trip(name: str, tmp_path: Path) -> None:
    torch.manual_seed(0)
    model = create_model(name).eval()
    ckpt = export(model, tmp_path / name, {"experiment": "test", "metrics": {"accuracy": 1.0}})
    assert ckpt.is_file()
    card = read_card(ckpt)
    assert card["arch"] == "srp" and card["format_version"] == 1
    assert card["model"] == json.loads(json.dumps(asdict(model.config)))
    loaded = load(ckpt)
    assert loaded.config == model.config  # the phrase templates come back as a tuple
    pose = torch.randn(7, POSE_DIM)
    text = torch.nn.functional.normalize(torch.randn(3, model.config.text_dim), dim=1)
    with torch.no_grad():
        torch.testing.assert_close(loaded.grid_logits(pose, text), model.grid_logits(pose, text), rtol=0, atol=1e-6)


def test_a_checkpoint_is_named_by_either_file_or_its_stem(tmp_path: Path) -> None:
    weights = export(SRPModel(TINY), tmp_path / "sub" / "tiny", {})
    assert weights == tmp_path / "sub" / "tiny.safetensors" and weights.with_suffix(".json").is_file()
    assert checkpoint_files(tmp_path / "sub" / "tiny.json") == (weights, weights.with_suffix(".json"))
    for name in (weights, weights.with_suffix(".json"), tmp_path / "sub" / "tiny"):
        assert load(name).config == TINY
    with pytest.raises(ValueError, match="is a folder; an ovsg checkpoint is a <name>.safetensors"):
        load(tmp_path / "sub")
    weights.with_suffix(".json").unlink()
    with pytest.raises(FileNotFoundError, match="needs tiny.safetensors and its card tiny.json side by side"):
        load(weights)


def test_a_malformed_card_is_a_clear_error(tmp_path: Path) -> None:
    ckpt = export(SRPModel(TINY), tmp_path / "m", {})
    for text, message in (("{not json", "m.json: not a JSON card"), ("[1, 2]", "a card is a JSON object, got list")):
        ckpt.with_suffix(".json").write_text(text)
        with pytest.raises(ValueError, match=message):
            load(ckpt)


def test_load_is_strict(tmp_path: Path) -> None:
    ckpt = export(SRPModel(TINY), tmp_path / "m", {})
    card = json.loads(ckpt.with_suffix(".json").read_text())
    card["model"]["pose_layers"] = 4  # the card now describes a model with more layers than the weights
    ckpt.with_suffix(".json").write_text(json.dumps(card))
    with pytest.raises(ValueError, match=r"(?s)does not match the srp model.*Missing key.*pose_encoder"):
        load(ckpt)


def test_load_reports_unexpected_keys(tmp_path: Path) -> None:
    from safetensors.torch import load_file, save_file

    ckpt = export(SRPModel(TINY), tmp_path / "m", {})
    weights = load_file(str(ckpt))
    weights["extra.weight"] = torch.zeros(2)
    save_file(weights, str(ckpt))
    with pytest.raises(ValueError, match=r"(?s)Unexpected key.*extra.weight"):
        load(ckpt)


def test_load_rejects_unknown_arch_and_format(tmp_path: Path) -> None:
    ckpt = export(SRPModel(TINY), tmp_path / "m", {})
    card = json.loads(ckpt.with_suffix(".json").read_text())
    ckpt.with_suffix(".json").write_text(json.dumps({**card, "arch": "no_such_arch"}))
    with pytest.raises(ValueError, match="unknown arch 'no_such_arch'"):
        load(ckpt)
    ckpt.with_suffix(".json").write_text(json.dumps({**card, "format_version": 99}))
    with pytest.raises(ValueError, match="format_version 99"):
        load(ckpt)
    with pytest.raises(FileNotFoundError, match="not an ovsg checkpoint"):
        load(tmp_path / "missing")


def test_export_refuses_to_overwrite_reserved_card_keys(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="may not set arch"):
        export(SRPModel(TINY), tmp_path / "m", {"arch": "other"})


def test_verify_card_names_both_values() -> None:
    card = {"text_encoder": {"id": "minilm:all-MiniLM-L6-v2", "dim": 384}}
    verify_card(card, {"text_encoder.dim": 384}, "ckpt")
    with pytest.raises(ValueError, match=r"text_encoder.dim is 384 in its card but 512 here"):
        verify_card(card, {"text_encoder.dim": 512}, "ckpt")
    with pytest.raises(ValueError, match=r"text_encoder.id is 'minilm:all-MiniLM-L6-v2' in its card but 'clip:x'"):
        verify_card(card, {"text_encoder.id": "clip:x"}, "ckpt")
