"""Hydra launchers for sweeps: joblib runs the jobs of a multirun in parallel processes here; the SLURM
config (submitit, the ``cluster`` extra) composes with one task per device."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from train.run import compose


def test_a_joblib_sweep_runs_every_seed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``python train/srp.py -m hydra/launcher=joblib seed=0,1 debug=fdr``, on the small builtin box table."""
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    from train.srp import main

    argv = ["-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "seed=0,1", "debug=fdr", "eval.limit=64"]
    argv += ["data.box_stats=builtin", f"hydra.sweep.dir={tmp_path}"]
    monkeypatch.setattr(sys, "argv", ["srp.py", *argv])
    main()
    cards = [json.loads(p.read_text()) for p in sorted(tmp_path.glob("*/srp_base_v2.json"))]
    assert [c["seed"] for c in cards] == [0, 1]  # each job exported inside its own folder
    assert [c["recipe"]["overrides"][0] for c in cards] == ["seed=0", "seed=1"]


@pytest.mark.parametrize(("trainer", "tasks"), [("cpu", 1), ("ddp", 2)])
def test_the_slurm_launcher_config_composes(trainer: str, tasks: int, tmp_path: Path) -> None:
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    cfg = compose("srp", [f"paths.output_dir={tmp_path}", "hydra/launcher=slurm", f"trainer={trainer}"])
    launcher = cfg.hydra.launcher
    assert launcher._target_.endswith("SlurmLauncher")
    assert launcher.tasks_per_node == tasks and launcher.timeout_min == 60
