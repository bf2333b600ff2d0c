"""Train the learned graph scorer: ``python train/gnn.py [overrides]`` (configs/gnn.yaml).

``train(cfg)`` does the work and returns its metrics; ``main`` is the thin Hydra shell.
With no arguments this precomputes MatchTables of emulated queries on ScanNet TRAIN scans
(``train/gnn_data.py``; cached under ``outputs/gnn/cache``), fits ``gnn_base`` listwise on
1 CPU thread, and exports ``checkpoints/gnn/gnn_base.safetensors`` and its ``gnn_base.json`` card, which
``ovsg`` loads as ``--method gnn``. Lightning's ``.ckpt`` files stay in the Hydra run folder.

Examples:
    python train/gnn.py                                    # the default checkpoint
    python train/gnn.py logger=csv trainer.max_epochs=2    # CSV logs instead of wandb
    python train/gnn.py debug=gnn_fdr                       # one batch end to end
    python train/gnn.py experiment=gnn_base name=gnn_no_edge model.drop_inputs=[edge_dist]   # an ablation
"""

from __future__ import annotations

import logging
import os
import platform
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # train/ is a folder of the repository, not an installed package
    sys.path.insert(0, str(ROOT))
os.environ.setdefault("OVSG_REPO_ROOT", str(ROOT))
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import hydra  # noqa: E402
from omegaconf import DictConfig, OmegaConf  # noqa: E402

log = logging.getLogger("train.gnn")


def train(cfg: DictConfig) -> dict[str, Any]:
    """Precompute tables, fit, export; returns the metrics (also in the card)."""
    import lightning as L
    import torch
    from hydra.utils import instantiate

    import ovsg
    from ovsg.benchmarks.emulated import GENERATOR, GENERATOR_VERSION
    from ovsg.models import export
    from ovsg.scorers.gnn_scorer import FEATURE_VERSION
    from train.gnn_data import grounding_config, tables_fingerprint
    from train.run import export_path, git_sha, start_run

    started = time.perf_counter()
    start_run(cfg)

    datamodule = instantiate(cfg.data)
    datamodule.setup("fit")
    data_s = time.perf_counter() - started
    module = instantiate(cfg.model)
    callbacks = [instantiate(c) for c in (cfg.get("callbacks") or {}).values() if c is not None]
    loggers = [instantiate(c) for c in (cfg.get("logger") or {}).values() if c is not None]
    trainer = instantiate(cfg.trainer, callbacks=callbacks, logger=loggers or False)
    for lg in loggers:
        lg.log_hyperparams(OmegaConf.to_container(cfg, resolve=True))
    trainer.fit(module, datamodule=datamodule)
    metrics: dict[str, Any] = {k: round(float(v), 4) for k, v in trainer.callback_metrics.items()}
    for lg in loggers:
        lg.finalize("success")
    total_s = time.perf_counter() - started

    model = module.model.eval()
    card: dict[str, Any] = {
        "experiment": cfg.name,
        "tags": list(cfg.get("tags") or []),
        "seed": int(cfg.seed),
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
        "training": {
            "loss": "listwise softmax cross-entropy over each query's candidates",
            "epochs": trainer.current_epoch,
            "steps": trainer.global_step,
            "batch_size": datamodule.batch_size,
            "threads": torch.get_num_threads(),
            "data_seconds": round(data_s, 1),
            "total_seconds": round(total_s, 1),
        },
        "versions": {
            "ovsg": ovsg.__version__,
            "torch": torch.__version__,
            "lightning": L.__version__,
            "python": platform.python_version(),
        },
        "git_sha": git_sha(),
        "metrics": metrics,
    }
    if cfg.export:
        log.info("exported to %s", export(model, export_path(cfg), card))
    log.info("val (train-split buildings held out): %s; %.0f s", metrics, total_s)
    metrics["total_seconds"] = round(total_s, 1)
    return metrics


@hydra.main(version_base="1.3", config_path=str(ROOT / "configs"), config_name="gnn")
def main(cfg: DictConfig) -> float | None:
    metrics = train(cfg)
    value = metrics.get(cfg.get("optimized_metric") or "")
    return None if value is None else float(value)


if __name__ == "__main__":
    main()
