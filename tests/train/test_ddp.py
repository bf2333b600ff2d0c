"""``trainer=ddp``: two gloo processes train the model one process trains, each taking half of every batch."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from torch.utils.data import RandomSampler

from train.batches import ShardedBatchSampler
from train.run import ROOT, compose

#: A few steps of tiny data, the same in both runs; seed explicit. data.batch_size is the effective batch.
#: The small builtin box table: the ScanNet statistics would be read again by each process.
RUN = [
    "debug=limit",
    "trainer.max_epochs=1",
    "trainer.limit_train_batches=4",
    "data.n_train=512",
    "data.n_val=128",
    "data.batch_size=64",
    "eval.limit=64",
    "seed=3",
    "threads=1",
    "data.box_stats=builtin",
]
#: Two processes sum the halves of each gradient in another order than one process sums the whole:
#: after four AdamW steps the weights differed by at most 1.1e-6 (measured); ten times that is allowed.
ATOL = 1e-5


def _batches(world_size: int, rank: int, n: int = 10, batch_size: int = 4, drop_last: bool = False) -> list:
    order = RandomSampler(range(n), generator=torch.Generator().manual_seed(0))
    return list(ShardedBatchSampler(order, batch_size, drop_last, world_size, rank))


def test_the_shares_of_two_processes_make_the_batches_of_one():
    one = _batches(1, 0)
    halves = [_batches(2, r) for r in (0, 1)]
    assert len(halves[0]) == len(halves[1]) == 3  # the last batch (2 of 10) splits into 1 + 1
    for whole, a, b in zip(one, *halves):
        assert sorted(a + b) == sorted(whole) and len(a) == len(b) == len(whole) // 2
    assert len(ShardedBatchSampler(range(10), 4, False, 2, 0)) == 3
    assert len(_batches(2, 0, n=9)) == len(ShardedBatchSampler(range(9), 4, False, 2, 0)) == 2  # 1 left: dropped
    with pytest.raises(ValueError, match="data.batch_size=5 does not split over 2 processes"):
        ShardedBatchSampler(range(10), 5, False, 2, 0)


def test_the_ddp_trainer_config_instantiates(tmp_path: Path) -> None:
    from hydra.utils import instantiate
    from lightning.pytorch.strategies import DDPStrategy

    cfg = compose("srp", [f"paths.output_dir={tmp_path}", "trainer=ddp"])
    trainer = instantiate(cfg.trainer, logger=False)
    assert isinstance(trainer.strategy, DDPStrategy) and trainer.num_devices == 2
    assert cfg.trainer.accelerator == "cpu" and cfg.trainer.use_distributed_sampler is False


def test_two_gloo_processes_train_what_one_process_trains(tmp_path: Path) -> None:
    """The command line with trainer=ddp (Lightning launches the second process) against one process."""
    from ovsg.models import load
    from train.srp import train

    env = {**os.environ, "HF_HUB_OFFLINE": "1", "WANDB_MODE": "offline", "OMP_NUM_THREADS": "1"}
    command = [sys.executable, str(ROOT / "train" / "srp.py"), "trainer=ddp", *RUN, f"hydra.run.dir={tmp_path / 'ddp'}"]
    out = subprocess.run(command, capture_output=True, text=True, timeout=600, env=env, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    assert (tmp_path / "ddp" / "train_ddp_process_1.log").is_file()  # the second process ran
    card = json.loads((tmp_path / "ddp" / "srp_base_v2.json").read_text())
    single = compose("srp", [f"paths.output_dir={tmp_path / 'one'}", *RUN])
    metrics = train(single)
    assert card["training"]["processes"] == 2 and card["training"]["steps"] == 4 and card["seed"] == 3
    ddp, one = load(tmp_path / "ddp" / "srp_base_v2.safetensors").state_dict(), load(single.export_path).state_dict()
    assert ddp.keys() == one.keys()
    worst = max(float((ddp[k] - one[k]).abs().max()) for k in one)
    assert worst <= ATOL, f"DDP and one-process weights differ by {worst:.2e}"
    assert card["metrics"]["val/loss"] == pytest.approx(metrics["val/loss"], abs=1e-4)
