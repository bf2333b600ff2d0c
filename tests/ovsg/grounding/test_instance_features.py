"""CLIP-aligned instance features end to end: a tiny open_clip checkpoint loaded by ``ovsg ground`` and a Session.

The features are the tiny model's own text features of chosen phrases, so the expected object
must win whatever the random weights: an object whose feature is the query's own phrase fits
it at cosine 1, better than anything can fit its label; one whose feature is its label fits
the query's phrase worse than its label (distinct phrases have distinct features).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ovsg.cli import main
from ovsg.encoders import ClipTextEncoder
from ovsg.encoders.encoder_set import EncoderConfig, EncoderSet
from ovsg.graph.scene_graph import InstanceFeatures
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.grounding.instance_features import instance_distances
from ovsg.scenes import load_scene_file
from ovsg.session import GroundOptions, Session

RULES = ["--spatial-scorer", "rules", "--json"]


def _features(tiny_clip, texts: list[str]) -> list[list[float]]:
    import open_clip
    import torch

    with torch.no_grad():
        x = tiny_clip.model.encode_text(open_clip.get_tokenizer(tiny_clip.name)(texts), normalize=True)
    return x.numpy().astype(float).tolist()


def _object(i: int, label: str, feature: list[float] | None = None, color: list[int] | None = None) -> dict:
    entry = {"id": i, "label": label, "box": {"center": [2.0 * i, 0.0, 0.3], "size": [0.4, 0.4, 0.6]}}
    if feature is not None:
        entry["feature"] = feature
    if color is not None:
        entry["color"] = color
    return entry


def _write(folder: Path, name: str, objects: list[dict]) -> Path:
    path = folder / f"{name}.json"
    path.write_text(json.dumps({"name": name, "objects": objects}))
    return path


@pytest.fixture(scope="module")
def scenes(tiny_clip, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """'things': two things, one of which looks like a guitar; 'mugs': two mugs, the blue-coloured one looks
    like a red mug, and a cup without a feature; 'rare': a thing that looks like a theremin, and a thing."""
    guitar, thing, red_mug, mug, theremin = _features(tiny_clip, ["guitar", "thing", "red mug", "mug", "theremin"])
    folder = tmp_path_factory.mktemp("scenes")
    mugs = [
        _object(3, "mug", red_mug, color=[40, 60, 200]),  # its mean point colour says blue; the image says red
        _object(4, "mug", mug, color=[200, 30, 30]),
        _object(5, "cup"),
    ]
    things = [_object(1, "thing", guitar), _object(2, "thing", thing), _object(5, "cup")]
    rare = [_object(1, "thing", theremin), _object(2, "thing", thing)]  # MiniLM does not know "theremin" whole
    return {
        "things": _write(folder, "things", things),
        "mugs": _write(folder, "mugs", mugs),
        "rare": _write(folder, "rare", rare),
    }


def _ground(capsys, *args: str) -> list[dict]:
    assert main(["ground", *args, *RULES]) == 0
    return json.loads(capsys.readouterr().out)["results"]


def test_the_feature_names_what_the_label_does_not(capsys, caplog, encoders, tiny_clip, scenes) -> None:
    by_label = _ground(capsys, str(scenes["things"]), "target @ guitar")
    assert {r["id"] for r in by_label[:2]} == {1, 2} and by_label[0]["tied"] == 1  # two things, told apart by nothing
    assert "matches 'guitar' well" in caplog.text
    caplog.clear()
    by_feature = _ground(capsys, str(scenes["things"]), "target @ guitar", *tiny_clip.flags())
    assert by_feature[0]["id"] == 1 and by_feature[0]["tied"] == 0
    assert by_feature[0]["explanation"]["target"]["node_distance"] < 0.01
    assert all(r["score"] < by_feature[0]["score"] for r in by_feature[1:])
    assert "well" not in caplog.text  # the feature is a good match, not a guess


def test_a_word_only_clip_reads_is_no_weak_match(capsys, caplog, encoders, tiny_clip, scenes) -> None:
    by_label = _ground(capsys, str(scenes["rare"]), "target @ theremin")
    assert by_label[0]["tied"] == 1 and "matches 'theremin' well" in caplog.text
    caplog.clear()
    by_feature = _ground(capsys, str(scenes["rare"]), "target @ theremin", *tiny_clip.flags())
    assert by_feature[0]["id"] == 1 and "well" not in caplog.text  # the feature matched, whatever MiniLM knows


def test_colour_words_are_read_from_the_feature_not_the_colour_table(capsys, encoders, tiny_clip, scenes):
    by_table = _ground(capsys, str(scenes["mugs"]), "target @ mug (red)")
    assert by_table[0]["id"] == 4  # without CLIP: the red mean colour
    by_feature = _ground(capsys, str(scenes["mugs"]), "target @ mug (red)", *tiny_clip.flags())
    assert by_feature[0]["id"] == 3 and by_feature[0]["score"] > by_feature[1]["score"]


def test_objects_without_a_feature_keep_the_label_path(encoders, tiny_clip, scenes) -> None:
    with_clip = EncoderSet(encoders.object, encoders.name, encoders.words, ClipTextEncoder(**tiny_clip.options()))
    config = GroundingConfig(candidate_margin=10.0, spatial_scorer="rules", ablate=("scene_names",))

    def distances(graph_encoders: EncoderSet) -> dict[int, float]:
        graph = load_scene_file(scenes["mugs"]).build(graph_encoders)
        return {
            r.node.id: r.explanation["target"]["node_distance"] for r in Grounder(graph, config).ground("target @ bowl")
        }

    by_label, by_feature = distances(encoders), distances(with_clip)
    assert by_label[5] == by_feature[5] > 0.0  # the cup, read by its label both times
    assert by_label[3] == by_label[4] and by_feature[3] != by_feature[4]  # the mugs, read from their features


def test_a_session_grounds_english_with_clip(encoders, tiny_clip, scenes) -> None:
    config = EncoderConfig(feature="clip", feature_options=tiny_clip.options())
    session = Session(encoders=EncoderSet.from_config(config))
    session.load(str(scenes["mugs"]), name="clip")
    answer = session.answer("clip", "the red mug", GroundOptions(spatial_scorer="rules"))
    assert answer.graph.target.attributes == ("red",) and answer.results[0].node.id == 3


def test_a_feature_of_another_model_is_a_one_line_error(capsys, encoders, tiny_clip, tmp_path: Path) -> None:
    path = tmp_path / "wide.json"
    path.write_text(json.dumps({"objects": [_object(1, "mug", [0.1] * 8)]}))
    assert main(["ground", str(path), "target @ mug", *tiny_clip.flags()]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "feature has 8 numbers" in err and "16-d" in err and "--clip-model" in err


@pytest.mark.parametrize(
    "flags,message",
    [
        (["--clip-checkpoint", "weights.pt"], "--clip-checkpoint is read only with --encoder clip"),
        (["--encoder", "clip"], "--encoder clip needs --clip-checkpoint"),
        (["--encoder", "clip", "--clip-checkpoint", "/no/such/weights.pt"], "does not exist"),
    ],
)
def test_clip_flags_fail_before_anything_loads(capsys, flags: list[str], message: str) -> None:
    assert main(["ground", "demo", "target @ cup", *flags]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("command", [["view", "demo", "target @ cup"], ["serve"]])
def test_view_and_serve_take_the_clip_flags(capsys, command: list[str]) -> None:
    assert main([*command, "--encoder", "clip"]) == 2
    assert "--encoder clip needs --clip-checkpoint" in capsys.readouterr().err


def test_a_text_only_encoder_cannot_read_features() -> None:
    with pytest.raises(ValueError, match="text-only encoder"):
        EncoderConfig(feature="minilm")


def test_clip_logits_map_to_the_name_scale() -> None:
    """A 0.05 cosine gap below the label, at CLIP's logit scale 100, is the weak-match distance 0.5."""
    features = np.eye(2, dtype=np.float32)
    instance = InstanceFeatures(np.arange(2), features, np.array([0.30, 0.30]), 100.0, "clip:test")
    query = np.array([0.25, 0.35], dtype=np.float32)  # cosine 0.25 with the first, 0.35 with the second
    np.testing.assert_allclose(instance_distances(instance, query), [0.5, 0.0], atol=1e-6)
