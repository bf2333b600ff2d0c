"""Every SRP config composes with Hydra's compose API, and its data, model, trainer and loggers instantiate."""

from __future__ import annotations

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.hydra_config import HydraConfig
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = ROOT / "configs"
#: configs/ is shared with other trainers (gnn_*): the SRP's experiments are srp_*.
EXPERIMENTS = sorted(p.stem for p in (CONFIG_DIR / "experiment").glob("srp_*.yaml"))
#: The SRP's debug configs (configs/debug/ also holds other trainers' gnn_* ones).
DEBUGS = ["default", "fdr", "limit"]
#: CLIP runs need a local checkpoint; composing only needs the key to be set.
CLIP_OVERRIDES = ["encoder.pretrained=/nonexistent/ViT-B-32.pt"]


def compose_srp(overrides: list[str], tmp_path: Path) -> DictConfig:
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3"):
        cfg = compose("srp", overrides=[f"paths.output_dir={tmp_path}", *overrides], return_hydra_config=True)
    HydraConfig().set_config(cfg)
    return cfg


def test_default_config_is_the_srp_base_experiment(tmp_path: Path) -> None:
    default = compose_srp([], tmp_path)
    base = compose_srp(["experiment=srp_base"], tmp_path)
    assert default.name == base.name == "srp_base"
    assert default.seed == base.seed == 0
    for group in ("data", "model", "trainer", "encoder"):
        assert OmegaConf.to_container(default[group]) == OmegaConf.to_container(base[group]), group
    assert default.trainer.deterministic is True and default.trainer.accelerator == "cpu"
    assert default.export_path.endswith("checkpoints/srp/srp_base.safetensors")
    assert list(default.logger) == ["wandb"] and default.logger.wandb.offline is True


@pytest.mark.parametrize("experiment", EXPERIMENTS)
def test_experiments_compose_and_instantiate(experiment: str, tmp_path: Path) -> None:
    extra = CLIP_OVERRIDES if experiment == "srp_clip" else []
    cfg = compose_srp([f"experiment={experiment}", "data.n_train=64", "data.n_val=32", *extra], tmp_path)
    assert cfg.seed is not None and cfg.name == experiment
    data = instantiate(cfg.data, encoder={"name": "minilm"})
    assert data.train_config.n_pairs == 64
    module = instantiate(cfg.model, text_dim=16)
    assert module.model.config.text_dim == 16
    trainer = instantiate(cfg.trainer, logger=False, callbacks=[instantiate(c) for c in cfg.callbacks.values()])
    assert trainer.max_epochs == cfg.trainer.max_epochs


@pytest.mark.parametrize("debug", DEBUGS)
def test_debug_configs(debug: str, tmp_path: Path) -> None:
    cfg = compose_srp([f"debug={debug}"], tmp_path)
    assert cfg.logger is None
    assert str(tmp_path) in cfg.export_path  # debug runs never write to checkpoints/
    assert cfg.data.n_train <= 4096
    instantiate(cfg.trainer, logger=False)


@pytest.mark.parametrize("logger", ["wandb", "csv"])
def test_loggers_instantiate(logger: str, tmp_path: Path) -> None:
    cfg = compose_srp([f"logger={logger}"], tmp_path)
    (name,) = cfg.logger
    assert instantiate(cfg.logger[name]) is not None


def test_clip_experiment_requires_a_checkpoint(tmp_path: Path) -> None:
    from train.srp import _encoder_spec

    cfg = compose_srp(["experiment=srp_clip"], tmp_path)
    with pytest.raises(ValueError, match="encoder.pretrained=<path>"):
        _encoder_spec(cfg)
    spec = _encoder_spec(compose_srp(["experiment=srp_clip", *CLIP_OVERRIDES], tmp_path))
    assert spec["name"] == "clip" and spec["pretrained"].endswith("ViT-B-32.pt")


def test_unknown_generator_field_fails_at_once(tmp_path: Path) -> None:
    cfg = compose_srp(["+data.generator.colour=3"], tmp_path)
    with pytest.raises(InstantiationException, match="unexpected keyword argument 'colour'"):
        instantiate(cfg.data, encoder={"name": "minilm"})


def test_unknown_architecture_override_fails_at_once(tmp_path: Path) -> None:
    cfg = compose_srp(["model.preset=srp_base", "+model.widht=3"], tmp_path)
    with pytest.raises(InstantiationException, match="widht"):
        instantiate(cfg.model, text_dim=16)
