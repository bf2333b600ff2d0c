"""Trained architectures (one file each), their registry, presets and export format.

Importing this package imports torch; ``import ovsg`` alone does not. Each architecture's
module (and what it needs, e.g. torch_geometric for the GNN) is imported only when it is
first used: through ``MODELS`` (``create_model``, ``load``) or by name from this package.
"""

from __future__ import annotations

import importlib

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

#: Public names of the architecture modules, imported on first access.
_ARCHITECTURE_NAMES = {
    "GNNScorerConfig": "ovsg.models.gnn",
    "GNNScorerModel": "ovsg.models.gnn",
    "SRPConfig": "ovsg.models.srp",
    "SRPModel": "ovsg.models.srp",
    "normalise_pose": "ovsg.models.srp",
}

__all__ = [
    "MODELS",
    "add_model_config",
    "checkpoint_files",
    "create_model",
    "export",
    "list_models",
    "load",
    "model_config",
    "read_card",
    "verify_card",
    *_ARCHITECTURE_NAMES,
]


def __getattr__(name: str) -> object:
    if name in _ARCHITECTURE_NAMES:
        return getattr(importlib.import_module(_ARCHITECTURE_NAMES[name]), name)
    raise AttributeError(f"module 'ovsg.models' has no attribute {name!r}")
