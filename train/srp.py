"""Train the Spatial Relationship Predictor: ``python train/srp.py [overrides]`` (configs/srp.yaml).

``train(cfg)`` does the work and returns its metrics; ``main`` is the thin Hydra shell.
With no arguments this trains the default ``srp_base`` on 2 CPU threads, evaluates it on
the packaged held-out pose pairs with the held-out phrasings, and exports
``checkpoints/srp/srp_base.safetensors`` and its card ``srp_base.json``. Lightning's resumable
``.ckpt`` files stay in the Hydra run folder (``outputs/``).

Examples:
    python train/srp.py                                   # the default checkpoint
    python train/srp.py logger=csv trainer.max_epochs=2   # CSV logs instead of wandb
    python train/srp.py debug=fdr                         # one batch end to end, exports under outputs/
    python train/srp.py -m experiment=srp_base model.hidden=64,128 debug=fdr   # a Hydra sweep
    python train/srp.py experiment=srp_clip encoder.pretrained=/path/to/clip.pt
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
if str(ROOT) not in sys.path:  # train/ and data_synth/ are folders of the repository, not installed packages
    sys.path.insert(0, str(ROOT))
os.environ.setdefault("OVSG_REPO_ROOT", str(ROOT))
os.environ.setdefault("HF_HUB_OFFLINE", "1")
# Before torch loads OpenMP: idle threads sleep instead of spinning, which on a shared 2-core
# machine made every 2-thread step several times slower than a 1-thread one.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import hydra  # noqa: E402
from omegaconf import DictConfig, OmegaConf  # noqa: E402

log = logging.getLogger("train.srp")


def train(cfg: DictConfig) -> dict[str, Any]:
    """Fit, evaluate on held-out pairs and phrasings, export; returns the metrics (also in the card)."""
    import lightning as L
    import torch
    from hydra.utils import instantiate

    import ovsg
    from data_synth import DATA_SYNTH_VERSION
    from data_synth.pose_pairs import GENERATOR
    from ovsg.encoders.base import create_encoder
    from ovsg.evaluation.srp_report import DEFAULT_PAIRS, evaluate_scorer, load_eval_pairs
    from ovsg.models import export
    from ovsg.spatial.srp_scorer import SRPScorer
    from train.run import export_path, git_sha, start_run

    started = time.perf_counter()
    start_run(cfg)
    encoder_spec = _encoder_spec(cfg)

    encoder = create_encoder(encoder_spec["name"], **{k: v for k, v in encoder_spec.items() if k != "name"})
    module = instantiate(cfg.model, text_dim=encoder.dim)
    # the phrase templates are the model's (its card), the data module encodes the phrases with them
    datamodule = instantiate(
        cfg.data, encoder=encoder_spec, phrase_templates=list(module.model.config.phrase_templates)
    )
    callbacks = [instantiate(c) for c in (cfg.get("callbacks") or {}).values() if c is not None]
    loggers = [instantiate(c) for c in (cfg.get("logger") or {}).values() if c is not None]
    trainer = instantiate(cfg.trainer, callbacks=callbacks, logger=loggers or False)
    for lg in loggers:
        lg.log_hyperparams(OmegaConf.to_container(cfg, resolve=True))

    trainer.fit(module, datamodule=datamodule)
    fit_s = time.perf_counter() - started
    metrics: dict[str, Any] = {k: round(float(v), 5) for k, v in trainer.callback_metrics.items()}

    model = module.model.eval()
    table, heldout = datamodule.table, datamodule.heldout
    card: dict[str, Any] = {
        "experiment": cfg.name,
        "tags": list(cfg.get("tags") or []),
        "seed": int(cfg.seed),
        "preprocessing": {
            "pose": "ovsg.models.srp.normalise_pose: boxes in the pair's frame (frames.to_frame about the "
            "anchor's centre), every coordinate relative to the anchor's centre, "
            "then pose_scale * asinh(x / pose_scale)",
            "pose_scale": model.config.pose_scale,
            "text": "ovsg.models.srp.phrase_features: the unit mean of the text encoder's features of the phrase "
            "set in each of model.phrase_templates",
        },
        "text_encoder": {
            "name": encoder_spec["name"],
            "options": {k: v for k, v in encoder_spec.items() if k != "name"},
            "id": encoder.encoder_id,
            "dim": encoder.dim,
        },
        "phrase_table": {"name": table.name, "version": table.version, "hash": table.hash, "phrases": len(table)},
        "heldout_table": {
            "name": heldout.name,
            "version": heldout.version,
            "hash": heldout.hash,
            "phrases": len(heldout),
        },
        "data_synth": {
            "generator": GENERATOR,
            "version": DATA_SYNTH_VERSION,
            "train": asdict(datamodule.train_config),
            "n_val": datamodule.val_config.n_pairs,
            "augment": asdict(datamodule.augment_config),
        },
    }
    scorer = SRPScorer.from_model(model, encoder, card)
    pairs = load_eval_pairs(cfg.eval.pairs or DEFAULT_PAIRS, cfg.eval.limit)
    doc = evaluate_scorer(scorer, pairs, heldout).to_dict()
    metrics.update(
        {
            "heldout/acc": doc["accuracy"],
            "heldout/balanced_acc": doc["balanced_accuracy"],
            "heldout/auroc": doc["auroc"],
            "train_phrases/acc": doc["train_phrases"]["accuracy"],
            "train_phrases/auroc": doc["train_phrases"]["auroc"],
        }
    )
    for lg in loggers:
        lg.log_metrics({k: v for k, v in metrics.items() if k.startswith(("heldout/", "train_phrases/"))})
        lg.finalize("success")
    total_s = time.perf_counter() - started
    card.update(
        eval_pairs=doc["pairs"],
        training={
            "epochs": trainer.current_epoch,
            "steps": trainer.global_step,
            "batch_size": datamodule.batch_size,
            "threads": torch.get_num_threads(),
            "fit_seconds": round(fit_s, 1),
            "total_seconds": round(total_s, 1),
        },
        versions={
            "ovsg": ovsg.__version__,
            "torch": torch.__version__,
            "lightning": L.__version__,
            "python": platform.python_version(),
        },
        git_sha=git_sha(),
        metrics={
            **metrics,
            "heldout": {k: doc[k] for k in ("accuracy", "balanced_accuracy", "auroc", "per_relation", "per_frame")},
            "train_phrases": doc["train_phrases"],
        },
    )
    if cfg.export:
        log.info("exported to %s", export(model, export_path(cfg), card))
    log.info(
        "held-out phrasings: accuracy %.2f%% AUROC %.4f; training phrasings: accuracy %.2f%%; %.0f s",
        doc["accuracy"],
        doc["auroc"],
        doc["train_phrases"]["accuracy"],
        total_s,
    )
    metrics["total_seconds"] = round(total_s, 1)
    return metrics


def _encoder_spec(cfg: DictConfig) -> dict[str, str]:
    """The encoder group as plain strings; a CLIP run must name its local checkpoint."""
    if OmegaConf.is_missing(cfg.encoder, "pretrained"):
        raise ValueError(
            f"encoder {cfg.encoder.name!r} needs a local checkpoint: add encoder.pretrained=<path> "
            "(e.g. python train/srp.py experiment=srp_clip encoder.pretrained=/models/ViT-B-32.pt); "
            "no CLIP weights ship with ovsg and the hub is unreachable offline"
        )
    spec = OmegaConf.to_container(cfg.encoder, resolve=True)
    assert isinstance(spec, dict)
    return {str(k): "" if v is None else str(v) for k, v in spec.items()}


@hydra.main(version_base="1.3", config_path=str(ROOT / "configs"), config_name="srp")
def main(cfg: DictConfig) -> float | None:
    metrics = train(cfg)
    value = metrics.get(cfg.get("optimized_metric") or "")
    return None if value is None else float(value)


if __name__ == "__main__":
    main()
