"""What every training entry point here does the same way: seeding, threads, export path, git SHA."""

from __future__ import annotations

import subprocess
from pathlib import Path

from omegaconf import DictConfig

ROOT = Path(__file__).resolve().parents[1]


def start_run(cfg: DictConfig) -> None:
    """Refuse a run without a seed, then seed everything and fix the torch thread count."""
    import lightning as L
    import torch

    if cfg.seed is None:
        raise ValueError("seed must be set (an integer): runs are reproducible by design")
    L.seed_everything(cfg.seed, workers=True)
    torch.set_num_threads(int(cfg.threads))


def export_path(cfg: DictConfig) -> Path:
    """``export_path`` (``<name>.safetensors``, the card beside it); in a multirun each job exports inside
    its own run folder, never over a shared one."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    if HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN:
        return Path(cfg.paths.output_dir) / f"{cfg.name}.safetensors"
    return Path(cfg.export_path)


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
