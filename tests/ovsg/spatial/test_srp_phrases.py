"""SRP phrase tables: sizes, combinations, validation, a stable hash, and held-out phrasings kept apart."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ovsg.spatial.phrases import HELDOUT_TABLE, TRAIN_TABLE, load_phrase_table, parse_phrase_table
from ovsg.spatial.rules import BASE_RELATIONS


def test_training_table() -> None:
    table = load_phrase_table(TRAIN_TABLE)
    assert table.version == 2 and table.note
    assert len(table) == 97
    combos = table.combinations()
    assert len(combos) >= 20
    for single in BASE_RELATIONS:
        assert (single,) in combos
    for pair in (("front", "left"), ("behind", "left"), ("front", "right"), ("behind", "right")):
        assert pair in combos
    assert all(set(c) <= set(BASE_RELATIONS) for c in combos)


def test_heldout_table_is_new_wording_of_known_combinations() -> None:
    train, held = load_phrase_table(TRAIN_TABLE), load_phrase_table(HELDOUT_TABLE)
    assert len(held) >= 30
    assert not set(train.phrases) & set(held.phrases)
    assert set(held.combinations()) <= set(train.combinations())


def test_hash_is_stable_and_ignores_the_note() -> None:
    table = load_phrase_table(TRAIN_TABLE)
    doc = {"name": table.name, "version": table.version, "note": "another note", "phrases": dict(table.phrases)}
    assert parse_phrase_table(doc).hash == table.hash
    doc["phrases"] = {**doc["phrases"], "left of": ["left", "near"]}
    assert parse_phrase_table(doc).hash != table.hash
    assert len(table.hash) == 64


@pytest.mark.parametrize(
    "phrases,message",
    [
        ({"left of": ["sideways"]}, "non-empty subset"),
        ({"left of": []}, "non-empty subset"),
        ({"left front of": ["left", "front"]}, "sorted"),
        ({"Left of": ["left"]}, "lower case"),
    ],
)
def test_bad_tables_are_refused(phrases: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse_phrase_table({"name": "t", "version": 1, "note": "", "phrases": phrases})


def test_table_by_path_and_unknown_name(tmp_path: Path) -> None:
    path = tmp_path / "mine.json"
    path.write_text(json.dumps({"name": "mine", "version": 1, "note": "", "phrases": {"near": ["near"]}}))
    assert len(load_phrase_table(path)) == 1
    with pytest.raises(FileNotFoundError, match="srp_phrases_v1"):
        load_phrase_table("srp_phrases_v7")
