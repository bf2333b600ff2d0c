"""Issue 14, one test per bad input: a one-line error naming the problem, or a documented warning; never a
traceback, an overflow or a confident answer that should have been a warning."""

from __future__ import annotations

import json
import logging
import shutil
import stat
from pathlib import Path

import numpy as np
import pytest

from ovsg.cli import main
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.models import create_model, export, load
from ovsg.parsing import MAX_QUERY_LENGTH, parse_query
from ovsg.query.dsl import DSLError, parse_dsl
from ovsg.quoting import QUOTE_LIMIT, excerpt
from ovsg.resources import PACKAGED_CHECKPOINTS
from ovsg.scenes import DEMO_SCENE, ScanNetScenes, SceneFileError, load_scene_file
from ovsg.scenes.scene_file import MAX_COORDINATE, MAX_DEPTH, MAX_TEXT_LENGTH, nesting_depth
from ovsg.spatial.keywords import UnknownPhraseError
from ovsg.spatial.phrases import HELDOUT_TABLE, TRAIN_TABLE, load_phrase_table


def _scene(tmp_path: Path, **changes: object) -> Path:
    """A copy of the demo scene with its first object changed."""
    doc = json.loads(DEMO_SCENE.read_text())
    doc["objects"][0].update(changes)
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(doc))
    return path


# --------------------------------------------------------------------------- scene files
def test_deep_nesting_is_refused_before_decoding(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(SceneFileError, match=f"nested 100,000 levels deep; a scene file nests at most {MAX_DEPTH}"):
        load_scene_file(deep)


def test_nesting_depth_skips_brackets_inside_strings():
    assert nesting_depth('{"a": [1, {"b": "[[[{{{"}]}') == 3
    assert nesting_depth('{"label": "a \\" [[[ quote"}') == 1


def test_a_folder_is_named_as_a_folder(tmp_path):
    with pytest.raises(SceneFileError, match="is a folder; pass a scene JSON file"):
        load_scene_file(tmp_path)


@pytest.mark.parametrize(
    "box",
    [
        {"min": [0, 0, 0], "max": [1e308, 1, 1]},
        {"min": [0, 0, 0], "max": [MAX_COORDINATE * 1.01, 1, 1]},
        {"min": [-2 * MAX_COORDINATE, 0, 0], "max": [1, 1, 1]},
    ],
)
def test_coordinates_beyond_the_bound_are_refused(tmp_path, box):
    with pytest.raises(SceneFileError, match=r"objects\[0\]: box has a coordinate beyond 100000 m"):
        load_scene_file(_scene(tmp_path, box=box))


def test_coordinates_at_the_bound_load(tmp_path):
    spec = load_scene_file(_scene(tmp_path, box={"min": [-MAX_COORDINATE, 0, 0], "max": [MAX_COORDINATE, 1, 1]}))
    assert spec.nodes[0].box[3] == MAX_COORDINATE


def test_a_huge_center_size_box_is_refused(tmp_path):
    with pytest.raises(SceneFileError, match="beyond 100000 m"):
        load_scene_file(_scene(tmp_path, box={"center": [0, 0, 0], "size": [1e300, 1, 1]}))


def test_an_overlong_label_is_refused_and_quoted_short(tmp_path):
    with pytest.raises(SceneFileError, match=f"longer than {MAX_TEXT_LENGTH} characters") as err:
        load_scene_file(_scene(tmp_path, label="mug " * 10_000))
    assert len(str(err.value)) < 250 and "40,000 characters" in str(err.value)


# --------------------------------------------------------------------------- data roots
@pytest.fixture
def not_scannet(tmp_path) -> Path:
    path = tmp_path / "passwd"
    path.write_text("root:x:0:0:root:/root:/bin/bash\n")
    return path


def test_a_data_root_that_is_some_other_file_is_named(not_scannet):
    with pytest.raises(ValueError, match="passwd is not a ScanNet objects file") as err:
        ScanNetScenes(not_scannet)
    assert "\n" not in str(err.value) and "scannet/objects.jsonl.gz" in str(err.value)


def test_ovsg_data_root_pointing_at_some_other_file_is_named(not_scannet, monkeypatch, capsys):
    monkeypatch.setenv("OVSG_DATA_ROOT", str(not_scannet))
    assert main(["show", "scannet:scene0000_00"]) == 2
    assert "passwd is not a ScanNet objects file" in capsys.readouterr().err


def test_eval_scenes_pointing_at_some_other_file_is_named(not_scannet, tmp_path, capsys):
    csv = tmp_path / "u.csv"
    csv.write_text("scan_id,target_id,utterance\nscene0000_00,1,the chair near the door\n")
    assert main(["eval", "referit3d", "--utterances", str(csv), "--scenes", str(not_scannet)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "passwd is not a ScanNet objects file" in err


# --------------------------------------------------------------------------- checkpoints
@pytest.fixture
def card_beside(tmp_path) -> Path:
    """``x.json``: a copy of the packaged SRP's card; the test writes ``x.safetensors``."""
    shutil.copy(PACKAGED_CHECKPOINTS / "srp" / "srp_base.json", tmp_path / "x.json")
    return tmp_path / "x.safetensors"


def test_random_bytes_beside_a_valid_card_are_not_a_safetensors_file(card_beside):
    card_beside.write_bytes(np.random.default_rng(0).bytes(5000))
    with pytest.raises(ValueError, match="is not a safetensors file"):
        load(card_beside)


def test_weights_of_other_shapes_name_the_first_tensor_that_differs(card_beside):
    from safetensors.torch import save_model

    save_model(create_model("srp_base", hidden=8, head_hidden=8), str(card_beside))
    with pytest.raises(ValueError, match=r"shapes do not match its card: \S+ is \[8, "):
        load(card_beside)


def test_a_broken_srp_checkpoint_fails_before_the_encoder_loads(card_beside, monkeypatch):
    import ovsg.spatial.srp_scorer as srp_scorer

    def no_encoder(*args, **kwargs):
        raise AssertionError("the encoder was built before the weights were checked")

    monkeypatch.setattr(srp_scorer, "create_encoder", no_encoder)
    card_beside.write_bytes(b"\x08" + bytes(100))
    with pytest.raises(ValueError, match="not a safetensors file"):
        srp_scorer.SRPScorer(card_beside)


def test_exported_weights_have_their_cards_file_mode(tmp_path):
    weights = export(create_model("srp_base", hidden=8, head_hidden=8), tmp_path / "m")
    assert stat.S_IMODE(weights.stat().st_mode) == stat.S_IMODE(weights.with_suffix(".json").stat().st_mode)


# --------------------------------------------------------------------------- the SRP reads what it can
@pytest.fixture(scope="module")
def srp():
    from ovsg.spatial.srp_scorer import SRPScorer

    return SRPScorer()


@pytest.mark.parametrize("phrase", ["flibbers", "banana", "zorbles next to"])
def test_the_srp_refuses_phrases_it_cannot_read(srp, phrase):
    with pytest.raises(UnknownPhraseError, match="the SRP scorer cannot read the spatial phrase"):
        srp.check_phrase(phrase)


def test_the_srp_reads_every_phrase_it_was_trained_or_evaluated_on(srp):
    for table in (TRAIN_TABLE, HELDOUT_TABLE):
        for phrase in load_phrase_table(table).texts():
            srp.check_phrase(phrase)


def test_an_unreadable_relation_under_the_default_srp_is_reported_and_ignored(demo_graph, srp, caplog):
    grounder = Grounder(demo_graph, GroundingConfig(), srp)
    with caplog.at_level(logging.WARNING, logger="ovsg"):
        best = grounder.ground("target @ cup; cup -- flibbers [spatial] -- table", top_k=1)[0]
    assert "the SRP scorer cannot read the spatial phrase 'flibbers'" in caplog.text
    assert best.explanation["edges"] == [] and "flibbers" in best.explanation["ignored"][0]


# --------------------------------------------------------------------------- weak target matches
@pytest.mark.parametrize(
    "query,why",
    [
        ("'; DROP TABLE objects; --'", "'drop' and 'kitchen' name different kinds"),
        ("die Tasse neben dem Sofa", "the encoder does not know 'tasse', 'neben'"),
        ("target @ xqzzvk", "nothing in the scene resembles it"),
    ],
)
def test_a_weak_target_match_warns(demo_graph, srp, caplog, query, why):
    with caplog.at_level(logging.WARNING, logger="ovsg.grounding"):
        Grounder(demo_graph, GroundingConfig(), srp).ground(query, top_k=1)
    assert "matches" in caplog.text and why in caplog.text and "the results are guesses" in caplog.text


@pytest.mark.parametrize("query", ["the mug Zoro likes", "the couch", "the coffee mug on the kitchen table"])
def test_a_good_target_match_does_not_warn(demo_graph, srp, caplog, query):
    with caplog.at_level(logging.WARNING, logger="ovsg.grounding"):
        Grounder(demo_graph, GroundingConfig(), srp).ground(query, top_k=1)
    assert "the results are guesses" not in caplog.text


# --------------------------------------------------------------------------- quoting
def test_excerpt_keeps_short_input_and_cuts_long_input():
    assert excerpt("cup") == "'cup'"
    cut = excerpt("x" * 20_000)
    assert len(cut) < QUOTE_LIMIT + 30 and cut.endswith("(20,000 characters)")


def test_a_dsl_error_quotes_at_most_80_characters_of_the_line():
    with pytest.raises(DSLError) as err:
        parse_dsl("target @ cup; cup -- " + "x" * 1500)
    assert len(str(err.value)) < 300 and "1,507 characters" in str(err.value)


def test_a_query_longer_than_the_limit_is_refused_with_a_short_message():
    with pytest.raises(ValueError, match=f"at most {MAX_QUERY_LENGTH:,} are read") as err:
        parse_query("the cup near the " + "very " * 4000 + "big table")
    assert len(str(err.value)) < 200


def test_an_unknown_registry_name_is_quoted_short(capsys):
    assert main(["ground", "demo", "target @ cup", "--ablate", "trees", "--top-k", "1", "--frame", "world"]) == 0
    from ovsg.scorers import SCORERS

    with pytest.raises(ValueError) as err:
        SCORERS.get("y" * 5000)
    assert len(str(err.value)) < 250


# --------------------------------------------------------------------------- ground checks before loading
def test_query_and_flag_errors_come_before_any_encoder_or_checkpoint(monkeypatch, capsys):
    import ovsg

    def slow(*args, **kwargs):
        raise AssertionError("an encoder or checkpoint was loaded before the error")

    monkeypatch.setattr(ovsg.EncoderSet, "from_config", slow)
    monkeypatch.setattr(ovsg.SPATIAL_SCORERS, "get", slow)
    for argv in (
        ["ground", "demo", "target @ cup; cup -- on"],
        ["ground", "demo", "target @ cup", "--top-k", "0"],
        ["ground", "demo", "x" * 3000],
        ["ground", "no/such/scene.json", "target @ cup"],
    ):
        assert main(argv) == 2
    assert capsys.readouterr().err.count("ovsg: error:") == 4
