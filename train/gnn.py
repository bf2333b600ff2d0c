"""Train the learned graph scorer: ``python train/gnn.py [overrides]`` (configs/gnn/train.yaml).

``train(cfg)`` does the work and returns its metrics; ``main`` is the thin Hydra shell
(``train.run.launch``). With no arguments this precomputes MatchTables of emulated queries on
ScanNet TRAIN scans (``train/gnn_data.py``; cached under ``outputs/gnn/cache``), fits ``gnn_base``
listwise on 1 CPU thread, and exports ``checkpoints/gnn/gnn_base.safetensors`` and its
``gnn_base.json`` card, which ``ovsg`` loads as ``--method gnn``. Lightning's ``.ckpt`` files stay in
the Hydra run folder. ``python -m train.gnn`` from the repository root is the same command.

Examples:
    python train/gnn.py                                    # the default checkpoint
    python train/gnn.py logger=csv trainer.max_epochs=2    # CSV logs instead of wandb
    python train/gnn.py debug=fdr                          # one batch end to end
    python train/gnn.py name=gnn_no_edge "model.drop_inputs=[edge_dist]"   # an ablation
"""

from __future__ import annotations

import time
from dataclasses import asdict
from functools import partial
from typing import TYPE_CHECKING, Any

from omegaconf import DictConfig

if TYPE_CHECKING:
    from train.run import Job


def train(cfg: DictConfig) -> dict[str, Any]:
    """Precompute tables, fit, export; returns the metrics (also in the card)."""
    from train.run import fit_and_export

    return fit_and_export(cfg, prepare)


def prepare(cfg: DictConfig) -> Job:
    """The match tables (precomputed before the model is built), then the GNN scorer from its preset."""
    from hydra.utils import instantiate

    from train.gnn_module import GNNScorerLitModule
    from train.optim import OptimConfig
    from train.run import Job, arch_config, dataclass_from, seed_model_init

    optim = dataclass_from(OptimConfig, cfg.optim, "optim")
    started = time.perf_counter()
    datamodule = instantiate(cfg.data)
    datamodule.setup("fit")
    data_s = time.perf_counter() - started
    seed_model_init(cfg.seed)
    module = GNNScorerLitModule(arch_config(cfg), optim)
    objective = "listwise softmax cross-entropy over each query's candidates"
    training = {"objective": objective, "data_seconds": round(data_s, 1)}
    return Job(module, datamodule, finish=partial(_sections, datamodule), training=training)


def _sections(datamodule: Any, model: Any) -> tuple[dict[str, Any], dict[str, float]]:
    """The card's GNN sections: the features and the settings that shaped the training tables."""
    from ovsg.benchmarks.emulated import GENERATOR, GENERATOR_VERSION
    from ovsg.scorers.gnn_scorer import FEATURE_VERSION
    from train.gnn_data import grounding_config, tables_fingerprint

    sections = {
        "features": {
            "version": FEATURE_VERSION,
            "function": "ovsg.scorers.gnn_features.featurize(MatchTable)",
            "spatial_scorer": datamodule.config.spatial_scorer,
            "note": "node/edge distances of the Grounder's MatchTable, as OVSG-L reads them; no target ids",
            "tables_fingerprint": tables_fingerprint(datamodule.config),
        },
        # the settings that shaped the training tables; the scorer warns when it is used with others
        "grounding": asdict(grounding_config(datamodule.config)),
        "data": {
            "generator": GENERATOR,
            "generator_version": GENERATOR_VERSION,
            "split": "train",
            **asdict(datamodule.config),
            "stats": datamodule.stats,
        },
    }
    return sections, {}


def main() -> None:
    from train.run import launch

    launch("gnn", train)


if __name__ == "__main__":
    if __spec__ is None:  # `python train/gnn.py`: train/ is first on sys.path, so its sibling run.py imports
        from run import relaunch_as_module

        relaunch_as_module("train.gnn")
    main()
