"""``--workers N`` shards a benchmark over processes and gives the numbers, order and warnings of one process."""

from __future__ import annotations

import argparse
import json
import operator
from functools import partial

import numpy as np
import pytest

from ovsg.cli import main
from ovsg.encoders.base import TextEncoder
from ovsg.encoders.encoder_set import EncoderSet
from ovsg.evaluation import emulated
from ovsg.evaluation.shards import EncoderCheckpoint, map_shards
from ovsg.scenes import default_data_root

DATA = default_data_root()
NR3D_DEV = DATA / "referit3d" / "nr3d_train_sample1000.csv"
needs_data = pytest.mark.skipif(
    not (DATA / "scannet" / "objects.jsonl.gz").is_file() or not NR3D_DEV.is_file(),
    reason=f"ScanNet ground truth or the Nr3D development sample not found under {DATA}",
)
#: What differs between two runs of the same benchmark however many workers: the clock and the count.
RUN_KEYS = {"seconds", "workers", "command"}


class CountingEncoder(TextEncoder):
    """A stub encoder that records every batch it is asked to encode."""

    encoder_id = "stub:counting"
    dim = 2

    def __init__(self) -> None:
        super().__init__()
        self.batches: list[list[str]] = []

    def _encode_batch(self, texts: list[str]) -> np.ndarray:
        self.batches.append(list(texts))
        return np.tile([1.0, 0.0], (len(texts), 1))


def test_forget_since_drops_only_what_came_after_the_mark():
    encoder = CountingEncoder()
    encoder.encode(["chair", "table"])
    mark = encoder.cache_mark()
    encoder.encode(["lamp", "chair"])
    encoder.forget_since(mark)
    encoder.encode(["chair", "lamp"])  # chair is still cached; lamp was forgotten and is encoded again
    assert encoder.batches == [["chair", "table"], ["lamp"], ["lamp"]]


def test_a_checkpoint_starts_every_shard_from_the_same_caches():
    objects, words = CountingEncoder(), CountingEncoder()
    objects.encode(["from an earlier run"])
    start = EncoderCheckpoint(EncoderSet(object=objects, name=objects, words=words), clear=True)
    for shard in (["sofa"], ["sofa"]):
        start.restore()
        objects.encode(shard)
    assert objects.batches[1:] == [["sofa"], ["sofa"]]  # the earlier run's string is gone, each shard encodes alike
    assert objects.cache_mark() == 1


class BatchSensitiveEncoder(TextEncoder):
    """Like a real encoder, only more so: a vector's last bits depend on how many strings shared its batch."""

    encoder_id = "stub:batch-sensitive"
    dim = 2

    def _encode_batch(self, texts: list[str]) -> np.ndarray:
        return np.tile([1.0, 1e-6 * len(texts)], (len(texts), 1))


class VectorWorker:
    """What a benchmark worker does with its encoders: start each shard from its checkpoint, encode the shard."""

    def __init__(self, restore: bool = True) -> None:
        self.encoder = BatchSensitiveEncoder()
        self.start = EncoderCheckpoint(EncoderSet(self.encoder, self.encoder, self.encoder), clear=True)
        self.restore = restore

    def __call__(self, shard: list[str]) -> bytes:
        if self.restore:
            self.start.restore()
        return self.encoder.encode(shard).tobytes()


SHARDS = [["chair", "table"], ["chair"], ["lamp", "chair", "sofa"], ["sofa"], ["table", "lamp"]]


def test_a_shard_computes_the_same_bits_in_any_process():
    without = VectorWorker(restore=False)
    assert without(SHARDS[0]) and without(SHARDS[1]) != VectorWorker(restore=False)(SHARDS[1])  # history shows
    one = list(map_shards(VectorWorker, SHARDS, workers=1))
    assert list(map_shards(VectorWorker, SHARDS, workers=2)) == one
    assert one == [VectorWorker()(shard) for shard in SHARDS]  # each shard as if it were the first


def test_shards_come_back_in_order_from_spawned_processes():
    factory = partial(partial, operator.mul, 3)  # picklable: each process builds ``3 * shard``
    assert list(map_shards(factory, [1, 2, 3, 4, 5], workers=2)) == [3, 6, 9, 12, 15]
    assert list(map_shards(factory, [1, 2], workers=1)) == [3, 6]
    with pytest.raises(ValueError, match="--workers must be >= 1, got 0"):
        list(map_shards(factory, [1], workers=0))


def _without_run_keys(report: dict) -> dict:
    return {k: v for k, v in report.items() if k not in RUN_KEYS}


@needs_data
def test_referit3d_with_two_workers_matches_one(tmp_path, capsys):
    """A stratified sample of the Nr3D development set: the same report and, line for line, the same predictions."""
    reports, lines = [], []
    for workers in (1, 2):
        out = tmp_path / f"predictions_{workers}.jsonl"
        argv = ["eval", "referit3d", "--utterances", str(NR3D_DEV), "--standard", "--sample", "8", "--seed", "5"]
        assert main([*argv, "--workers", str(workers), "--json", "--predictions", str(out)]) == 0
        reports.append(json.loads(capsys.readouterr().out))
        lines.append(out.read_text().splitlines())
    assert reports[0]["workers"] == 1 and reports[1]["workers"] == 2
    assert _without_run_keys(reports[0]) == _without_run_keys(reports[1])
    assert lines[0] == lines[1] and len(lines[0]) == 8
    assert len({json.loads(line)["scan_id"] for line in lines[0]}) > 2  # several scenes, so both workers had some


@needs_data
@pytest.mark.usefixtures("log_levels_restored")
def test_emulated_with_two_workers_matches_one(tmp_path, capsys):
    parser = argparse.ArgumentParser()
    emulated.add_arguments(parser)
    tables, queries = [], []
    for workers in (1, 2):
        out = tmp_path / str(workers)
        argv = ["--buildings", "3", "--queries", "2", "--parser", "oracle", "--methods", "semantic", "likelihood"]
        assert emulated.run(parser.parse_args([*argv, "--out", str(out), "--workers", str(workers)])) == 0
        capsys.readouterr()
        tables.append(_without_run_keys(json.loads((out / "table.json").read_text())))
        queries.append((out / "queries.jsonl").read_text())
    assert tables[0] == tables[1]
    assert queries[0] == queries[1]
