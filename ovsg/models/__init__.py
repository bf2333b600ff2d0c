"""Trained architectures (one file each), their registry, presets and export format.

Importing this package imports torch; ``import ovsg`` alone does not.
"""

from __future__ import annotations

from ovsg.models.factory import (
    MODELS,
    add_model_config,
    checkpoint_files,
    create_model,
    export,
    list_models,
    load,
    model_config,
    read_card,
    verify_card,
)
from ovsg.models.gnn import GNNScorerConfig, GNNScorerModel
from ovsg.models.srp import SRPConfig, SRPModel, normalise_pose

__all__ = [
    "MODELS",
    "GNNScorerConfig",
    "GNNScorerModel",
    "SRPConfig",
    "SRPModel",
    "add_model_config",
    "checkpoint_files",
    "create_model",
    "export",
    "list_models",
    "load",
    "model_config",
    "normalise_pose",
    "read_card",
    "verify_card",
]
