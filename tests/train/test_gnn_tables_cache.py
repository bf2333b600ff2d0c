"""The GNN's training-table cache is plain arrays read without pickle, and gives back what was saved."""

from __future__ import annotations

import numpy as np

from train.gnn_data import ARRAYS, load_tables, save_tables


def _item(rng: np.random.Generator, rows: int, kind: str) -> dict:
    item = {a: rng.normal(size=(rows, 3)).astype(np.float32) for a in ARRAYS}
    item["pair_group"] = np.arange(rows, dtype=np.int64)  # an integer array keeps its dtype
    return {**item, "label": int(rng.integers(rows or 1)), "kind": kind}


def test_tables_round_trip_without_pickle(tmp_path):
    rng = np.random.default_rng(0)
    train = [_item(rng, 4, "whole"), _item(rng, 0, "object-only"), _item(rng, 2, "chain")]
    val = [_item(rng, 3, "negation")]
    stats = {"train": {"queries": 3}, "val": {"queries": 1}, "seconds": 1.5}
    path = tmp_path / "tables.npz"
    save_tables(path, train, val, stats)
    np.load(path, allow_pickle=False).close()  # every entry is a plain array
    got_train, got_val, got_stats = load_tables(path)
    assert got_stats == stats
    for saved, loaded in zip([*train, *val], [*got_train, *got_val]):
        assert loaded["label"] == saved["label"] and loaded["kind"] == saved["kind"]
        for a in ARRAYS:
            np.testing.assert_array_equal(loaded[a], saved[a])
            assert loaded[a].dtype == saved[a].dtype
    assert len(got_train) == 3 and len(got_val) == 1
