"""Every config of each task composes and instantiates; the wrong task's experiment, a misspelt field
and a dirty export into checkpoints/ fail at once, with a message that says what to do."""

from __future__ import annotations

import json
from dataclasses import fields
from pathlib import Path

import pytest
from hydra.errors import ConfigCompositionException, InstantiationException, MissingConfigException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from ovsg.models import MODELS
from train.optim import OptimConfig
from train.run import CONFIG_DIR, ROOT, arch_config, check_export_sha, compose, dataclass_from

TASKS = ("srp", "gnn")
EXPERIMENTS = [(t, p.stem) for t in TASKS for p in sorted((CONFIG_DIR / t / "experiment").glob("*.yaml"))]
DEBUGS = [(t, p.stem) for t in TASKS for p in sorted((CONFIG_DIR / t / "debug").glob("*.yaml"))]
BASE = {"srp": "srp_base_v2", "gnn": "gnn_base"}
#: CLIP runs need a local checkpoint; composing only needs the key to be set.
CLIP_OVERRIDES = ["encoder.pretrained=/nonexistent/ViT-B-32.pt"]


def compose_in(task: str, overrides: list[str], tmp_path: Path) -> DictConfig:
    return compose(task, [f"paths.output_dir={tmp_path}", *overrides])


def build(task: str, cfg: DictConfig) -> tuple[object, object]:
    """The LightningModule and (not yet set up) data module of a run config, as train/<task>.py builds them."""
    optim = dataclass_from(OptimConfig, cfg.optim, "optim")
    if task == "srp":
        from train.srp_module import SRPLitModule, SRPLoss

        module = SRPLitModule(arch_config(cfg, text_dim=16), optim, dataclass_from(SRPLoss, cfg.loss, "loss"))
        return module, instantiate(cfg.data, encoder={"name": "minilm"})
    from train.gnn_module import GNNScorerLitModule

    return GNNScorerLitModule(arch_config(cfg), optim), instantiate(cfg.data)


@pytest.mark.parametrize("task", TASKS)
def test_default_config_is_the_base_experiment(task: str, tmp_path: Path) -> None:
    default = compose_in(task, [], tmp_path)
    base = compose_in(task, [f"experiment={BASE[task]}"], tmp_path)
    assert default.name == base.name == BASE[task] and default.seed == base.seed == 0
    for group in ("data", "model", "trainer", "optim"):
        assert OmegaConf.to_container(default[group]) == OmegaConf.to_container(base[group]), group
    assert default.trainer.deterministic is True and default.trainer.accelerator == "cpu"
    assert default.export_path.endswith(f"checkpoints/{task}/{BASE[task]}.safetensors")
    assert list(default.logger) == ["wandb"] and default.logger.wandb.offline is True
    assert default.logger.wandb.project == f"ovsg-{task}"
    assert default.callbacks.model_checkpoint.monitor == default.monitor


@pytest.mark.parametrize(("task", "experiment"), EXPERIMENTS)
def test_experiments_compose_and_instantiate(task: str, experiment: str, tmp_path: Path) -> None:
    extra = CLIP_OVERRIDES if experiment == "srp_clip" else []
    cfg = compose_in(task, [f"experiment={experiment}", *extra], tmp_path)
    assert cfg.seed is not None and cfg.name == experiment and cfg.task == task
    module, data = build(task, cfg)
    assert module.model.arch == task  # type: ignore[attr-defined]
    json.dumps(dict(module.hparams))  # type: ignore[attr-defined]  # plain values only, no dataclass or module
    assert data.batch_size >= 1  # type: ignore[attr-defined]
    trainer = instantiate(cfg.trainer, logger=False, callbacks=[instantiate(c) for c in cfg.callbacks.values()])
    assert trainer.max_epochs == cfg.trainer.max_epochs


@pytest.mark.parametrize(("task", "wrong"), [("srp", "gnn_base"), ("gnn", "srp_base_v2")])
def test_another_tasks_experiment_fails_at_compose_time(task: str, wrong: str, tmp_path: Path) -> None:
    with pytest.raises(MissingConfigException, match=f"Could not find 'experiment/{wrong}'") as err:
        compose_in(task, [f"experiment={wrong}"], tmp_path)
    assert BASE[task] in str(err.value)  # the message lists the task's own experiments


@pytest.mark.parametrize("task", TASKS)
def test_model_fields_are_the_dataclass_fields(task: str, tmp_path: Path) -> None:
    """The architecture's fields are declared once, by its config dataclass; the config only names a preset."""
    cfg = compose_in(task, [], tmp_path)
    config_class = MODELS.get(task).config_class  # type: ignore[attr-defined]
    assert list(cfg.model) == ["preset", *(f.name for f in fields(config_class))]
    assert all(v is None for k, v in cfg.model.items() if k != "preset")


def test_a_model_override_reaches_the_dataclass(tmp_path: Path) -> None:
    cfg = compose_in("srp", ["model.hidden=64", 'model.phrase_templates=["{phrase}"]'], tmp_path)
    config = arch_config(cfg, text_dim=384)
    assert config.hidden == 64 and config.phrase_templates == ("{phrase}",)
    assert config.pose_layers == 5  # the preset's
    with pytest.raises(ValueError, match="model.text_dim=16, but this run needs 384"):
        arch_config(compose_in("srp", ["model.text_dim=16"], tmp_path), text_dim=384)
    with pytest.raises(ValueError, match="is a 'gnn' model; the srp task trains 'srp' presets"):
        arch_config(compose_in("srp", ["model.preset=gnn_base"], tmp_path), text_dim=384)


def test_a_misspelt_field_fails_at_once(tmp_path: Path) -> None:
    with pytest.raises(ConfigCompositionException, match="model.widht"):
        compose_in("srp", ["model.widht=3"], tmp_path)
    with pytest.raises(ValueError, match="unknown config field.*widht"):
        arch_config(compose_in("srp", ["+model.widht=3"], tmp_path), text_dim=384)
    with pytest.raises(ValueError, match="optim: unknown betas; its fields are lr, weight_decay"):
        dataclass_from(OptimConfig, {"lr": 1, "weight_decay": 0, "warmup": 0, "min_lr_ratio": 0, "betas": 1}, "optim")
    with pytest.raises(ValueError, match="optim: missing warmup, min_lr_ratio"):
        dataclass_from(OptimConfig, {"lr": 1, "weight_decay": 0}, "optim")
    with pytest.raises(InstantiationException, match="unexpected keyword argument 'colour'"):
        instantiate(compose_in("srp", ["+data.generator.colour=3"], tmp_path).data, encoder={"name": "minilm"})


@pytest.mark.parametrize(("task", "debug"), DEBUGS)
def test_debug_configs(task: str, debug: str, tmp_path: Path) -> None:
    cfg = compose_in(task, [f"debug={debug}"], tmp_path)
    assert cfg.logger is None
    assert str(tmp_path) in cfg.export_path  # debug runs never write to checkpoints/
    instantiate(cfg.trainer, logger=False)


@pytest.mark.parametrize("logger", ["wandb", "csv"])
def test_loggers_instantiate(logger: str, tmp_path: Path) -> None:
    cfg = compose_in("srp", [f"logger={logger}"], tmp_path)
    (name,) = cfg.logger
    assert instantiate(cfg.logger[name]) is not None


def test_clip_experiment_requires_a_checkpoint(tmp_path: Path) -> None:
    from train.srp import _encoder_spec

    cfg = compose_in("srp", ["experiment=srp_clip"], tmp_path)
    with pytest.raises(ValueError, match="encoder.pretrained=<path>"):
        _encoder_spec(cfg)
    spec = _encoder_spec(compose_in("srp", ["experiment=srp_clip", *CLIP_OVERRIDES], tmp_path))
    assert spec["name"] == "clip" and spec["pretrained"].endswith("ViT-B-32.pt")


def test_a_dirty_tree_never_exports_into_checkpoints(tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    committed = ROOT / "checkpoints" / "srp" / "srp_base.safetensors"
    with pytest.raises(ValueError, match="must carry a clean git SHA; commit first"):
        check_export_sha(committed, "0123abc-dirty")
    check_export_sha(committed, "0123abc")
    check_export_sha(tmp_path / "x.safetensors", "0123abc-dirty")  # elsewhere: a warning
    assert "0123abc-dirty" in caplog.text
