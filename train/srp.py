"""Train the Spatial Relationship Predictor: ``python train/srp.py [overrides]`` (configs/srp/train.yaml).

``train(cfg)`` does the work and returns its metrics; ``main`` is the thin Hydra shell
(``train.run.launch``). With no arguments this trains the default ``srp_base_v2`` on one CPU thread,
evaluates it on the packaged held-out pose pairs with the held-out phrasings, and exports
``checkpoints/srp/srp_base_v2.safetensors`` and its card ``srp_base_v2.json``. Lightning's resumable
``.ckpt`` files stay in the Hydra run folder (``outputs/``). ``python -m train.srp`` from the
repository root is the same command.

Examples:
    python train/srp.py                                   # the default checkpoint
    python train/srp.py logger=csv trainer.max_epochs=2   # CSV logs instead of wandb
    python train/srp.py debug=fdr                         # one batch end to end, exports under outputs/
    python train/srp.py -m experiment=srp_base_v2 model.hidden=64,128 debug=fdr   # a Hydra sweep
    python train/srp.py experiment=srp_clip encoder.pretrained=/path/to/clip.pt
"""

from __future__ import annotations

from dataclasses import asdict
from functools import partial
from typing import TYPE_CHECKING, Any

from omegaconf import DictConfig, OmegaConf

if TYPE_CHECKING:
    from train.run import Job


def train(cfg: DictConfig) -> dict[str, Any]:
    """Fit, evaluate on held-out pairs and phrasings, export; returns the metrics (also in the card)."""
    from train.run import fit_and_export

    return fit_and_export(cfg, prepare)


def prepare(cfg: DictConfig) -> Job:
    """The encoder, the SRP (its config from the preset and the run's fields) and the pose-pair data."""
    from hydra.utils import instantiate

    from ovsg.encoders.base import create_encoder
    from train.optim import OptimConfig
    from train.run import Job, arch_config, dataclass_from, seed_model_init
    from train.srp_module import SRPLitModule, SRPLoss

    optim = dataclass_from(OptimConfig, cfg.optim, "optim")
    loss = dataclass_from(SRPLoss, cfg.loss, "loss")
    encoder_spec = _encoder_spec(cfg)
    encoder = create_encoder(encoder_spec["name"], **{k: v for k, v in encoder_spec.items() if k != "name"})
    config = arch_config(cfg, text_dim=encoder.dim)
    seed_model_init(cfg.seed)
    module = SRPLitModule(config, optim, loss)
    # the phrase templates are the model's (its card): the data module encodes the phrases with them
    datamodule = instantiate(cfg.data, encoder=encoder_spec, phrase_templates=list(config.phrase_templates))
    return Job(module, datamodule, finish=partial(_evaluate, cfg, encoder, encoder_spec, datamodule))


def _evaluate(
    cfg: DictConfig, encoder: Any, encoder_spec: dict[str, str], datamodule: Any, model: Any
) -> tuple[dict[str, Any], dict[str, float]]:
    """The card's SRP sections, then the held-out evaluation of the fitted model through the scorer it exports as."""
    from data_synth import DATA_SYNTH_VERSION
    from data_synth.pose_pairs import GENERATOR
    from ovsg.evaluation.srp_report import DEFAULT_PAIRS, evaluate_scorer, load_eval_pairs
    from ovsg.spatial.srp_scorer import SRPScorer

    table, heldout = datamodule.table, datamodule.heldout
    sections: dict[str, Any] = {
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
        "phrase_table": _table_entry(table),
        "heldout_table": _table_entry(heldout),
        "data_synth": {
            "generator": GENERATOR,
            "version": DATA_SYNTH_VERSION,
            "train": asdict(datamodule.train_config),
            "n_val": datamodule.val_config.n_pairs,
            "augment": asdict(datamodule.augment_config),
        },
    }
    scorer = SRPScorer.from_model(model, encoder, sections)
    report = evaluate_scorer(scorer, load_eval_pairs(cfg.eval.pairs or DEFAULT_PAIRS, cfg.eval.limit), heldout)
    doc = report.to_dict()
    sections["evaluation"] = {
        "pairs": report.pairs,
        "heldout": {k: doc[k] for k in ("accuracy", "balanced_accuracy", "auroc", "per_relation", "per_frame")},
        "train_phrases": report.train_phrases,
    }
    metrics = {
        "heldout/acc": report.accuracy,
        "heldout/balanced_acc": report.balanced_accuracy,
        "heldout/auroc": report.auroc,
        "train_phrases/acc": report.train_phrases["accuracy"],
        "train_phrases/auroc": report.train_phrases["auroc"],
    }
    return sections, metrics


def _table_entry(table: Any) -> dict[str, Any]:
    return {"name": table.name, "version": table.version, "hash": table.hash, "phrases": len(table)}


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


def main() -> None:
    from train.run import launch

    launch("srp", train)


if __name__ == "__main__":
    if __spec__ is None:  # `python train/srp.py`: train/ is first on sys.path, so its sibling run.py imports
        from run import relaunch_as_module

        relaunch_as_module("train.srp")
    main()
