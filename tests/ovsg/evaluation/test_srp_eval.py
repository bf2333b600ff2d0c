"""`ovsg eval srp` pieces: rule labels, AUROC, the packaged evaluation pairs (srp_report), the JSON document."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from ovsg.evaluation import srp_eval
from ovsg.evaluation.srp_report import binary_auroc, binary_metrics, load_eval_pairs, phrase_labels
from ovsg.graph.box import box_from_center_size
from ovsg.spatial.phrases import load_phrase_table
from ovsg.spatial.srp_scorer import DEFAULT_CHECKPOINT


def test_auroc() -> None:
    assert binary_auroc(np.array([0.1, 0.4, 0.35, 0.8]), np.array([0, 0, 1, 1])) == pytest.approx(0.75)
    assert binary_auroc(np.array([0.5, 0.5]), np.array([0, 1])) == pytest.approx(0.5)  # ties count half
    assert np.isnan(binary_auroc(np.array([0.1, 0.2]), np.array([1, 1])))
    m = binary_metrics(np.array([0.9, 0.2, 0.6, 0.1]), np.array([1, 0, 0, 0]))
    assert m["accuracy"] == 75.0 and m["balanced_accuracy"] == pytest.approx(100 * (1 + 2 / 3) / 2, abs=1e-3)


def test_phrase_labels_follow_the_rules() -> None:
    table = load_phrase_table()
    anchor = box_from_center_size((0, 0, 0.375), (1.6, 1.0, 0.75))[None]
    cup = box_from_center_size((0.2, 0.1, 0.8), (0.1, 0.1, 0.1))[None]
    labels = dict(zip(table.texts(), phrase_labels(table, cup, anchor)[0]))
    assert labels["on top of"] and labels["above"] and labels["near"]
    assert not labels["under"] and not labels["left of"] and not labels["just below"]


def test_packaged_eval_pairs() -> None:
    pairs = load_eval_pairs()
    assert len(pairs) >= 10_000
    assert pairs.manifest["config"]["split"] == "val" and pairs.manifest["generator"] == "data_synth.pose_pairs"
    assert set(np.unique(pairs.frame)) == {0, 1, 2}
    s, a = pairs.framed()
    assert s.shape == a.shape == (len(pairs), 6) and np.isfinite(s).all()
    assert len(load_eval_pairs(limit=100)) == 100


def test_missing_pairs_file(tmp_path) -> None:
    with pytest.raises(FileNotFoundError, match="data_synth.pose_pairs"):
        load_eval_pairs(tmp_path)


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.with_suffix(".json").is_file(), reason="no committed SRP checkpoint")
def test_run_json(capsys) -> None:
    parser = argparse.ArgumentParser()
    srp_eval.add_arguments(parser)
    assert srp_eval.run(parser.parse_args(["--json", "--limit", "300"])) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {"accuracy", "auroc", "per_relation", "per_frame", "train_phrases"} <= set(doc)
    assert 0 <= doc["accuracy"] <= 100 and 0 <= doc["auroc"] <= 1
    assert set(doc["per_frame"]) == {"world", "anchor", "viewer"}
    assert {"left", "on", "under", "near"} <= set(doc["per_relation"])
    assert {"accuracy", "auroc"} <= set(doc["train_phrases"])
    assert srp_eval.run(parser.parse_args(["--limit", "300"])) == 0
    assert "held-out phrasings" in capsys.readouterr().out


@pytest.mark.skipif(not DEFAULT_CHECKPOINT.with_suffix(".json").is_file(), reason="no committed SRP checkpoint")
def test_time_srp_batch() -> None:
    out = srp_eval.time_srp_batch(256, repeats=3)
    assert out["pairs"] == 256 and out["p50_ms"] > 0
