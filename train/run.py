"""What every training entry point does the same way: configs, seeding, fitting, the card and the export.

A task (``srp``, ``gnn``) trains the ovsg architecture of its name. Its configs are
``configs/<task>/train.yaml`` with the task's own groups (an experiment of another task does not
compose), plus the groups every task shares in ``configs/`` (trainer, paths, logger, callbacks,
hydra). Its entry point ``train/<task>.py`` prepares a ``Job``: the LightningModule and data, and
what to add to the card once fitted; ``fit_and_export`` does the rest and writes a card that holds
the whole recipe, from which ``training_config_from_card`` rebuilds the run's config.

Hydra configs reach the code once, here, as frozen dataclasses: ``arch_config`` (the
architecture: a preset plus the fields the config sets) and ``dataclass_from`` (optimiser, loss).
"""

from __future__ import annotations

import json
import logging
import os
import platform
import subprocess
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import MISSING, asdict, dataclass, field, fields, make_dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, TypeVar

from omegaconf import DictConfig, OmegaConf

if TYPE_CHECKING:
    import lightning as L

ROOT = Path(__file__).resolve().parents[1]
CONFIG_DIR = ROOT / "configs"
#: The configs find the shared groups (their search path) and the output folders through it.
os.environ.setdefault("OVSG_REPO_ROOT", str(ROOT))
os.environ.setdefault("HF_HUB_OFFLINE", "1")
# Before torch loads OpenMP: idle threads sleep instead of spinning, which on a shared 2-core
# machine made every 2-thread step several times slower than a 1-thread one.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

log = logging.getLogger(__name__)

T = TypeVar("T")


def relaunch_as_module(module: str) -> NoReturn:
    """Run ``python -m <module>`` with the same arguments, the repository root importable.

    ``python train/srp.py`` puts ``train/``, not the root, on ``sys.path``, so neither ``train.*`` nor
    ``data_synth`` would import; as a module they import the one way they do everywhere (tests too).
    """
    path = os.pathsep.join(p for p in (str(ROOT), os.environ.get("PYTHONPATH", "")) if p)
    os.execve(sys.executable, [sys.executable, "-m", module, *sys.argv[1:]], {**os.environ, "PYTHONPATH": path})


# --------------------------------------------------------------------------- configs
def register_model_fields(task: str) -> None:
    """Store the ``model/<task>_fields`` schema: ``preset`` and every field of the architecture's config, None.

    ``configs/<task>/model/*.yaml`` extend it, so the dataclass is the one declaration of the fields:
    ``model.hidden=64`` overrides the preset's value and a misspelt field fails at compose time.
    """
    from hydra.core.config_store import ConfigStore

    from ovsg.models import MODELS

    config_class = MODELS.get(task).config_class  # type: ignore[attr-defined]
    node = make_dataclass(
        f"{config_class.__name__}Fields", [("preset", str), *[(f.name, Any, None) for f in fields(config_class)]]
    )
    ConfigStore.instance().store(group="model", name=f"{task}_fields", node=node)


def compose(task: str, overrides: Sequence[str] = ()) -> DictConfig:
    """The run config of ``task`` as ``python train/<task>.py <overrides>`` composes it (Hydra's compose API).

    The Hydra node is kept and set as the current one, so ``${hydra:...}`` resolves as in a run.
    """
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.hydra_config import HydraConfig

    register_model_fields(task)
    with initialize_config_dir(config_dir=str(CONFIG_DIR / task), version_base="1.3"):
        cfg = hydra_compose("train", overrides=list(overrides), return_hydra_config=True)
    HydraConfig().set_config(cfg)
    return cfg


def launch(task: str, train: Callable[[DictConfig], dict[str, Any]]) -> None:
    """The command line of ``train/<task>.py``: Hydra composes ``configs/<task>/train.yaml`` and calls ``train``."""
    import hydra

    register_model_fields(task)

    @hydra.main(version_base="1.3", config_path=str(CONFIG_DIR / task), config_name="train")
    def main(cfg: DictConfig) -> float | None:
        metrics = train(cfg)
        value = metrics.get(cfg.get("optimized_metric") or "")
        return None if value is None else float(value)  # what a sweeper maximises

    main()


def arch_config(cfg: DictConfig, **fixed: Any) -> Any:
    """The architecture's config dataclass: preset ``cfg.model.preset`` with the fields ``cfg.model`` sets.

    ``fixed`` are fields the run determines (the SRP's ``text_dim`` is its encoder's); setting one to
    another value is an error.
    """
    from ovsg.models.factory import build_config, model_config

    values = OmegaConf.to_container(cfg.model, resolve=True)
    assert isinstance(values, dict)
    preset = str(values.pop("preset"))
    doc = model_config(preset)
    arch = doc.pop("arch")
    if arch != cfg.task:
        raise ValueError(f"model.preset={preset} is a {arch!r} model; the {cfg.task} task trains {cfg.task!r} presets")
    chosen = {k: v for k, v in values.items() if v is not None}
    for key, value in fixed.items():
        if chosen.get(key, value) != value:
            raise ValueError(f"model.{key}={chosen[key]!r}, but this run needs {value!r}; leave model.{key} unset")
    return build_config(arch, {**doc, **chosen, **fixed})


def dataclass_from(cls: type[T], node: Any, where: str) -> T:
    """``cls`` from a config node (the one conversion); an unknown or missing field is one ValueError."""
    values = OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else dict(node)
    assert isinstance(values, dict)
    names = [f.name for f in fields(cls)]  # type: ignore[arg-type]
    required = [f.name for f in fields(cls) if f.default is MISSING and f.default_factory is MISSING]  # type: ignore[arg-type]
    unknown = sorted(set(values) - set(names))
    missing = [n for n in required if n not in values]
    if unknown or missing:
        problems = [f"unknown {', '.join(unknown)}"] if unknown else []
        problems += [f"missing {', '.join(missing)}"] if missing else []
        raise ValueError(f"{where}: {'; '.join(problems)}; its fields are {', '.join(names)}")
    return cls(**values)


def primitive(config: Any) -> dict[str, Any]:
    """A config dataclass as plain JSON values (tuples become lists): what ``save_hyperparameters`` stores."""
    return json.loads(json.dumps(asdict(config)))


def export_path(cfg: DictConfig) -> Path:
    """``export_path`` (``<name>.safetensors``, the card beside it); in a multirun each job exports inside
    its own run folder, never over a shared one."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    if HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN:
        return Path(cfg.paths.output_dir) / f"{cfg.name}.safetensors"
    return Path(cfg.export_path)


# --------------------------------------------------------------------------- git
def git_sha() -> str:
    """HEAD's SHA, with ``-dirty`` when the tree has changes; ``unknown`` outside a checkout."""
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=ROOT, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if sha.returncode != 0:
        return "unknown"
    return sha.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def check_export_sha(path: Path, sha: str) -> None:
    """Refuse to export into the repository's ``checkpoints/`` from a tree that is not one clean commit.

    A committed checkpoint's card must name the code that trained it; anywhere else a dirty tree is
    only warned about (the card's ``git_sha`` ends in ``-dirty``).
    """
    if not sha.endswith("-dirty") and sha != "unknown":
        return
    if path.resolve().is_relative_to((ROOT / "checkpoints").resolve()):
        raise ValueError(
            f"git_sha is {sha}: a checkpoint under checkpoints/ must carry a clean git SHA; commit first "
            "(train from a clean checkout, e.g. `git worktree add`), or export elsewhere with export_path=<file>"
        )
    log.warning("the working tree is not one clean commit: the card's git_sha is %s", sha)


# --------------------------------------------------------------------------- the run
@dataclass
class Job:
    """What a task hands to ``fit_and_export``."""

    #: holds the ovsg model as ``.model``, its hyperparameters as ``hparams`` (model, optim, ...)
    module: L.LightningModule
    datamodule: L.LightningDataModule
    #: called with the fitted ovsg model: (card sections of the task, metrics measured after fitting)
    finish: Callable[[Any], tuple[dict[str, Any], dict[str, float]]]
    #: facts of the training beyond its hyperparameters and the trainer's counts (the objective, seconds)
    training: dict[str, Any] = field(default_factory=dict)


def start_run(cfg: DictConfig) -> str:
    """Refuse a run without a seed or one that would export a dirty checkpoint, then seed everything and fix
    the torch thread count; returns the git SHA for the card (checked before training, not after)."""
    import lightning as L
    import torch

    if cfg.seed is None:
        raise ValueError("seed must be set (an integer): runs are reproducible by design")
    sha = git_sha()
    if cfg.export:
        check_export_sha(export_path(cfg), sha)
    L.seed_everything(cfg.seed, workers=True)
    torch.set_num_threads(int(cfg.threads))
    return sha


def seed_model_init(seed: int) -> None:
    """Seed torch just before the model is built, so its initial weights follow from ``seed`` alone.

    Loading an encoder or a checkpoint builds modules (initialised, then overwritten) and so draws from
    the global generator, but only in the process that loads it first: without this, a run started in
    a fresh process and the same run after another one in the same process (a test session, a sweep's
    worker) began from different weights.
    """
    import torch

    torch.manual_seed(seed)


class _NoTips(logging.Filter):
    """Drops Lightning's advertisements ("💡 Tip: ... try installing litlogger")."""

    def filter(self, record: logging.LogRecord) -> bool:
        return not str(record.msg).startswith("💡 Tip")


def quiet_lightning() -> None:
    """One copy of each Lightning log line, no tips: its own console handlers go (Hydra's root handler prints).

    Lightning adds a console handler to its loggers when it is imported before logging is set up,
    so every INFO line came twice, once through it and once through Hydra's.
    """
    for name in ("lightning", "lightning.pytorch", "lightning.fabric"):
        logger = logging.getLogger(name)
        for handler in [h for h in logger.handlers if type(h) is logging.StreamHandler]:
            logger.removeHandler(handler)
        logger.propagate = True
        logging.getLogger(f"{name}.utilities.rank_zero").addFilter(_NoTips())
    warnings.filterwarnings("ignore", message=r"`isinstance\(treespec, LeafSpec\)` is deprecated")


def fit_and_export(cfg: DictConfig, prepare: Callable[[DictConfig], Job]) -> dict[str, Any]:
    """Seed, prepare the task's job, fit, finish, write the card and export; returns the metrics (also in the card)."""
    import lightning as L
    import torch
    from hydra.utils import instantiate

    import ovsg
    from ovsg.models import export

    started = time.perf_counter()
    quiet_lightning()
    sha = start_run(cfg)
    job = prepare(cfg)
    callbacks = [instantiate(c) for c in (cfg.get("callbacks") or {}).values() if c is not None]
    loggers = [instantiate(c) for c in (cfg.get("logger") or {}).values() if c is not None]
    trainer = instantiate(cfg.trainer, callbacks=callbacks, logger=loggers or False)
    for lg in loggers:
        lg.log_hyperparams(OmegaConf.to_container(cfg, resolve=True))
    fit_started = time.perf_counter()
    trainer.fit(job.module, datamodule=job.datamodule)  # with the data set-up Lightning runs (the SRP's)
    fit_s = time.perf_counter() - fit_started
    metrics: dict[str, Any] = {k: round(float(v), 5) for k, v in trainer.callback_metrics.items()}
    if not trainer.is_global_zero:  # DDP: every process holds the same weights; the first evaluates and exports
        return metrics

    model = job.module.model.eval()
    sections, after = job.finish(model)
    metrics.update(after)
    for lg in loggers:
        if after:
            lg.log_metrics(after)
        lg.finalize("success")
    total_s = time.perf_counter() - started
    card: dict[str, Any] = {
        "experiment": cfg.name,
        "tags": list(cfg.get("tags") or []),
        "seed": int(cfg.seed),
        **sections,
        "training": {
            **{k: v for k, v in job.module.hparams.items() if k != "model"},  # optimiser, loss
            **job.training,
            "epochs": trainer.current_epoch,
            "steps": trainer.global_step,
            "batch_size": job.datamodule.batch_size,  # the effective batch, shared by the processes
            "processes": trainer.world_size,
            "threads": torch.get_num_threads(),
            "fit_seconds": round(fit_s, 1),
            "total_seconds": round(total_s, 1),
        },
        "recipe": recipe(cfg),
        "versions": {
            "ovsg": ovsg.__version__,
            "torch": torch.__version__,
            "lightning": L.__version__,
            "python": platform.python_version(),
        },
        "git_sha": sha,
        "metrics": metrics,
    }
    if cfg.export:
        log.info("exported to %s", export(model, export_path(cfg), card))
    log.info("%s: %s; %.0f s", cfg.name, metrics, total_s)
    return {**metrics, "total_seconds": round(total_s, 1)}


# --------------------------------------------------------------------------- recipes
def recipe(cfg: DictConfig) -> dict[str, Any]:
    """What rebuilds a run's config: its task, its command-line overrides and the config as composed.

    The config is kept unresolved (``${seed}``, ``${paths.root_dir}``), so it names no folder of the machine
    that trained; the resolved hyperparameters are in the card's other sections.
    """
    from hydra.core.hydra_config import HydraConfig

    overrides = list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else []
    return {"task": str(cfg.task), "overrides": overrides, "config": _recipe_config(cfg)}


def _recipe_config(cfg: DictConfig) -> dict[str, Any]:
    doc = OmegaConf.to_container(cfg, resolve=False)
    assert isinstance(doc, dict)
    return {k: v for k, v in doc.items() if k != "hydra"}  # Hydra's own node: where the run's files went


def training_config_from_card(card: dict[str, Any]) -> DictConfig:
    """The run config a card's model was trained with: its task's configs composed with its overrides.

    Refused (ValueError naming the keys) when the configs have changed since: then they would train
    something else, and the card's ``git_sha`` is the code that rebuilds it.
    """
    spec = card.get("recipe")
    if not isinstance(spec, dict) or not {"task", "overrides", "config"} <= set(spec):
        raise ValueError("this card has no recipe (task, overrides, config): it was exported before cards held one")
    cfg = compose(spec["task"], spec["overrides"])
    differ = _differing_keys(spec["config"], _recipe_config(cfg))
    if differ:
        raise ValueError(
            f"the {spec['task']} configs have changed since this card was written ({', '.join(differ[:5])}); "
            f"its git_sha {card.get('git_sha')} has the configs that rebuild it"
        )
    return cfg


def _differing_keys(a: Any, b: Any, prefix: str = "") -> list[str]:
    """Dotted keys whose values differ between two nested dicts (a key missing on one side differs)."""
    if isinstance(a, dict) and isinstance(b, dict):
        keys = sorted(set(a) | set(b))
        return [k for key in keys for k in _differing_keys(a.get(key, MISSING), b.get(key, MISSING), f"{prefix}{key}.")]
    return [] if a == b else [prefix.rstrip(".")]
