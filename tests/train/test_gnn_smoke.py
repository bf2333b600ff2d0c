"""fast_dev_run of the GNN scorer's training end to end (a few train-split buildings), and its configs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.hydra_config import HydraConfig
from hydra.utils import instantiate
from omegaconf import DictConfig

from ovsg.scenes.scannet import default_data_root

ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = ROOT / "configs"
GNN_EXPERIMENTS = sorted(p.stem for p in (CONFIG_DIR / "experiment").glob("gnn*.yaml"))
HAVE_SCANNET = (default_data_root() / "scannet" / "objects.jsonl.gz").is_file()
needs_scannet = pytest.mark.skipif(not HAVE_SCANNET, reason="the GNN trains on emulated ScanNet train-split queries")


def compose_gnn(overrides: list[str], tmp_path: Path) -> DictConfig:
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose(
            "gnn",
            overrides=[f"paths.output_dir={tmp_path}", f"data.cache_dir={tmp_path / 'cache'}", *overrides],
            return_hydra_config=True,
        )
    HydraConfig().set_config(cfg)
    return cfg


@pytest.mark.parametrize("experiment", GNN_EXPERIMENTS)
def test_configs_instantiate(experiment: str, tmp_path: Path) -> None:
    cfg = compose_gnn([f"experiment={experiment}"], tmp_path)
    assert cfg.export_path.endswith(f"checkpoints/gnn/{cfg.name}.safetensors")
    module = instantiate(cfg.model)
    assert module.model.arch == "gnn"
    instantiate(cfg.trainer, logger=False)
    assert instantiate(cfg.data).config.buildings >= 1


@needs_scannet
@pytest.mark.parametrize("experiment", GNN_EXPERIMENTS)
def test_fast_dev_run(experiment: str, tmp_path: Path) -> None:
    from ovsg.scorers.gnn_scorer import load_gnn
    from train.gnn import train

    cfg = compose_gnn([f"experiment={experiment}", "debug=gnn_fdr"], tmp_path)
    metrics = train(cfg)
    assert "val/whole/top1" in metrics and 0 <= metrics["val/whole/top1"] <= 100
    export = Path(cfg.export_path)
    assert export.is_relative_to(tmp_path)
    card = json.loads(export.with_suffix(".json").read_text())
    assert card["experiment"] == experiment and card["seed"] == 0 and card["data"]["split"] == "train"
    assert {"features", "data", "training", "versions", "git_sha", "metrics"} <= set(card)
    assert load_gnn(export).arch == "gnn"  # the export loads back, card checks included
