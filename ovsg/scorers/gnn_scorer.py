"""The learned graph scorer ``gnn``: a torch-geometric model over the ``MatchTable`` (``ovsg.models.gnn``).

Registered in ``SCORERS`` as "gnn", so ``GroundingConfig(method="gnn")`` selects it. The
committed export ``checkpoints/gnn/gnn_base.safetensors`` is loaded lazily, once per process (torch
is imported only then); ``$OVSG_GNN_CHECKPOINT`` points at another export. The card must
name the arch ``gnn`` and this feature version, else loading fails with what to do.
"""

from __future__ import annotations

import logging
import os
import threading
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.resources import PACKAGED_CHECKPOINTS
from ovsg.scorers.gnn_features import CAND_DIM, GROUP_DIM, PAIR_DIM, featurize
from ovsg.scorers.graph_scorers import SCORERS, ScoredCandidates, ScorerParams
from ovsg.scorers.match_table import MatchTable, segment_argmax

DEFAULT_CHECKPOINT = PACKAGED_CHECKPOINTS / "gnn" / "gnn_base.safetensors"
#: Bumped whenever ``gnn_features.featurize`` changes meaning; the card must carry the same.
FEATURE_VERSION = 2

log = logging.getLogger(__name__)
_LOCK = threading.Lock()
_MODELS: dict[str, Any] = {}
_WARNED: set[tuple[str, str]] = set()


def checkpoint_path() -> Path:
    return Path(os.environ.get("OVSG_GNN_CHECKPOINT") or DEFAULT_CHECKPOINT)


def load_gnn(path: str | Path | None = None) -> Any:
    """The exported GNN scorer (cached per checkpoint); clear errors for a missing or mismatched export."""
    from ovsg.models import checkpoint_files, load, read_card, verify_card

    weights, _ = checkpoint_files(path if path is not None else checkpoint_path())
    key = str(weights.resolve())
    with _LOCK:
        if key in _MODELS:
            return _MODELS[key]
        card = read_card(weights, "train one with `python train/gnn.py` or set OVSG_GNN_CHECKPOINT=<name>.safetensors")
        if card["arch"] != "gnn":
            raise ValueError(f"checkpoint {weights}: arch {card['arch']!r}, the gnn scorer needs arch 'gnn'")
        verify_card(
            card,
            {
                "features.version": FEATURE_VERSION,
                "model.pair_dim": PAIR_DIM,
                "model.group_dim": GROUP_DIM,
                "model.cand_dim": CAND_DIM,
            },
            weights,
        )
        model = load(weights)
        model.grounding = dict(card.get("grounding") or {})  # type: ignore[attr-defined]
        _MODELS[key] = model
        return model


def _check_settings(model: Any, table: MatchTable) -> None:
    """Warn once per setting when a table is built differently from the training tables."""
    trained = getattr(model, "grounding", {})
    now = table.settings
    for name in sorted(now):
        if name in trained and trained[name] != now[name] and (name, str(now[name])) not in _WARNED:
            _WARNED.add((name, str(now[name])))
            log.warning(
                "the gnn scorer was trained on tables with %s=%r, here %s=%r: its scores may be off "
                "(retrain with python train/gnn.py data.spatial_scorer=... for another spatial scorer)",
                name,
                trained[name],
                name,
                now[name],
            )


def score_table(model: Any, table: MatchTable) -> tuple[np.ndarray, np.ndarray, Any]:
    """Scores (C,) and pair attention logits (P,) of one table, with its features."""
    import torch

    f = featurize(table)
    with torch.no_grad():
        scores, attention = model(
            torch.from_numpy(f.pair_x),
            torch.from_numpy(f.pair_group),
            torch.from_numpy(f.group_x),
            torch.from_numpy(f.group_cand),
            torch.from_numpy(f.cand_x),
            torch.from_numpy(f.prior),
        )
    return scores.numpy().astype(np.float64), attention.numpy().astype(np.float64), f


@SCORERS.register("gnn")
def gnn(table: MatchTable, params: ScorerParams) -> ScoredCandidates:
    """Learned tau (``ovsg.models.gnn``); the explanation names each relation's highest-attention pair.

    ``params`` are unused: the network learnt its own temperatures (its prior uses OVSG-L's defaults).
    """
    model = load_gnn()
    _check_settings(model, table)
    scores, attention, _ = score_table(model, table)
    c = len(table.candidates)
    best_pair = []
    offset = 0
    for edge in table.edges:
        p = len(edge.owner)
        _, position = segment_argmax(np.asarray(edge.owner), attention[offset : offset + p], c)
        best_pair.append(position)
        offset += p
    # a probability-like score in (0, 1] for the explanation: relative to the query's best
    return ScoredCandidates(np.exp(scores - scores.max()) if c else scores, best_pair)
