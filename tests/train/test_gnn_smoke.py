"""fast_dev_run of the GNN scorer's training end to end (a few train-split buildings) and its card."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from ovsg.scenes.scannet import default_data_root
from train.run import CONFIG_DIR, compose, training_config_from_card

EXPERIMENTS = sorted(p.stem for p in (CONFIG_DIR / "gnn" / "experiment").glob("*.yaml"))
HAVE_SCANNET = (default_data_root() / "scannet" / "objects.jsonl.gz").is_file()


@pytest.mark.skipif(not HAVE_SCANNET, reason="the GNN trains on emulated ScanNet train-split queries")
@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_fast_dev_run(experiment: str, tmp_path: Path) -> None:
    from ovsg.scorers.gnn_scorer import load_gnn
    from train.gnn import train

    where = [f"paths.output_dir={tmp_path}", f"data.cache_dir={tmp_path / 'cache'}"]
    cfg = compose("gnn", [*where, f"experiment={experiment}", "debug=fdr"])
    metrics = train(cfg)
    assert "val/whole/top1" in metrics and 0 <= metrics["val/whole/top1"] <= 100
    export = Path(cfg.export_path)
    assert export.is_relative_to(tmp_path)
    card = json.loads(export.with_suffix(".json").read_text())
    assert card["experiment"] == experiment and card["seed"] == 0 and card["data"]["split"] == "train"
    assert {"features", "data", "training", "recipe", "versions", "git_sha", "metrics"} <= set(card)
    assert card["training"]["optim"] == OmegaConf.to_container(cfg.optim)
    assert load_gnn(export).arch == "gnn"  # the export loads back, card checks included
    assert OmegaConf.to_container(training_config_from_card(card)) == OmegaConf.to_container(cfg)
