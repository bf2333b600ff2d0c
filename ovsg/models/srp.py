"""Spatial Relationship Predictor (SRP): the likelihood that a relation phrase describes a pose pair.

Reads top to bottom: the pose normalisation and the phrase features (the two functions that
training and inference share), the config, the model (the MLP block is in layers.py). A pose pair is two boxes,
subject and anchor, already expressed in the pair's reference frame (frames.py: x to
the speaker's right, y away from the speaker, z up, metres). The pose encoder (an MLP,
five layers as in the paper) and the projection of the phrase's text feature meet in a
predictor head; it is trained with binary cross-entropy on pairs labelled by the
geometric rules (``train/srp.py``, ``data_synth/pose_pairs.py``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import torch
import torch.nn.functional as F
from torch import Tensor, nn

from ovsg.models.factory import MODELS
from ovsg.models.layers import MLP

#: Centre, min and max of both boxes.
POSE_DIM = 18


def normalise_pose(subject: Tensor, anchor: Tensor, scale: float) -> Tensor:
    """The 18-number pose pair, relative to the anchor's centre and softly compressed.

    Every coordinate of both boxes (centre, min, max) is taken relative to the anchor's
    centre, then mapped through ``asinh(x / scale)``: linear within about ``scale`` metres
    of the anchor, logarithmic beyond, so a far object stays finite and ordered. Nothing is
    divided by a box size, so a zero-extent box (a point, a flat picture) is as safe as any
    other; and the metric scale that the rules' thresholds live in (the support tolerance,
    the "near" distance) is kept, which dividing by the anchor's size would lose.

    Shapes:
        subject: (M, 6), anchor: (M, 6) ``[xmin, ymin, zmin, xmax, ymax, zmax]`` -> (M, 18)
    """
    origin = (anchor[:, :3] + anchor[:, 3:]) / 2  # (M, 3)
    parts = []
    for box in (subject, anchor):
        lo, hi = box[:, :3] - origin, box[:, 3:] - origin  # (M, 3) each
        parts += [(lo + hi) / 2, lo, hi]
    return scale * torch.asinh(torch.cat(parts, dim=1) / scale)  # (M, 18), metres near the anchor


class PhraseEncoder(Protocol):
    """What the SRP needs of a text encoder (``ovsg.encoders.TextEncoder`` is one); models import no encoders."""

    dim: int

    def encode(self, texts: Sequence[str]) -> np.ndarray: ...


#: Where the phrase goes in a phrase template.
PHRASE_SLOT = "{phrase}"


def phrase_features(encoder: PhraseEncoder, phrases: Sequence[str], templates: Sequence[str]) -> Tensor:
    """Unit text features of relation phrases: the mean feature of each phrase set in every template.

    A sentence encoder places a bare fragment ("supported by", "just left of") by its surface
    words; set in sentences ("the cup is supported by the table.") it is placed by what the
    sentence means. Averaging a few differently built sentences (prompt ensembling, as CLIP
    does with "a photo of a {}") cancels what any one sentence adds; keeping the bare phrase
    among them keeps rare words ("leftward of") legible. The templates are part of the model's
    config, so a checkpoint is always read with the sentences it was trained on.

    Shapes: returns (len(phrases), encoder.dim) float32
    """
    phrases = list(phrases)
    total = np.zeros((len(phrases), encoder.dim), dtype=np.float64)
    for template in templates:
        sentences = [template.replace(PHRASE_SLOT, p) for p in phrases]
        total += np.asarray(encoder.encode(sentences), dtype=np.float64)
    norms = np.linalg.norm(total, axis=1, keepdims=True)
    return torch.from_numpy(total / np.maximum(norms, 1e-12)).float()


@dataclass(frozen=True)
class SRPConfig:
    #: D, the text encoder's feature size (MiniLM 384, CLIP ViT-B-32 512); must match the encoder.
    text_dim: int = 384
    #: Width of the pose encoder and of the text projection, and their output feature size H.
    hidden: int = 128
    #: Linear layers of the pose encoder MLP (the paper: 5).
    pose_layers: int = 5
    #: Linear layers of the projection of the phrase's text feature.
    text_layers: int = 2
    #: Width of the predictor head, where pose and phrase features are fused by a sum.
    head_hidden: int = 128
    #: Linear layers of the head after the fusion (the last one outputs the logit).
    head_layers: int = 1
    #: Dropout between hidden layers (training only).
    dropout: float = 0.0
    #: Metres: the knee of ``normalise_pose``'s asinh compression.
    pose_scale: float = 2.0
    #: Outputs of the auxiliary head that regresses the base relations' signed margins (metres) from the
    #: pose feature: a dense training signal for the pose encoder; 0 = no such head.
    margin_outputs: int = 10
    #: Sentences a phrase is set in before encoding (``phrase_features``), each with one ``{phrase}``;
    #: the default, the bare phrase, is how checkpoints without this field were trained.
    phrase_templates: tuple[str, ...] = (PHRASE_SLOT,)

    def __post_init__(self) -> None:
        templates = self.phrase_templates
        if isinstance(templates, str) or not templates:
            raise ValueError(f"SRPConfig.phrase_templates must be a non-empty list of strings, got {templates!r}")
        object.__setattr__(self, "phrase_templates", tuple(templates))  # a JSON card gives a list
        for template in self.phrase_templates:
            if not isinstance(template, str) or template.count(PHRASE_SLOT) != 1:
                raise ValueError(f"SRPConfig.phrase_templates: {template!r} must contain {PHRASE_SLOT} exactly once")
        if not (isinstance(self.margin_outputs, int) and self.margin_outputs >= 0):
            raise ValueError(f"SRPConfig.margin_outputs must be an integer >= 0, got {self.margin_outputs!r}")
        for name in ("text_dim", "hidden", "pose_layers", "text_layers", "head_hidden", "head_layers"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ValueError(f"SRPConfig.{name} must be a positive integer, got {getattr(self, name)!r}")
        if not 0.0 <= self.dropout < 1.0:
            raise ValueError(f"SRPConfig.dropout must be in [0, 1), got {self.dropout}")
        if not self.pose_scale > 0:
            raise ValueError(f"SRPConfig.pose_scale must be positive (metres), got {self.pose_scale}")


@MODELS.register("srp")
class SRPModel(nn.Module):
    """Pose encoder + text projection + predictor head -> one logit per (pose pair, phrase).

    The head sums the projected pose and phrase features and passes them through an MLP,
    so it is non-linear in both (a cosine would put "front" as far from "left front" as
    from "behind"). ``grid_logits`` scores every pose against every phrase, encoding each
    once; that is how training sees many phrases per pose and how one phrase is scored
    against a scene's pairs in one batch.
    """

    arch = "srp"
    config_class = SRPConfig

    def __init__(self, config: SRPConfig) -> None:
        super().__init__()
        self.config = config
        c = config
        self.pose_encoder = MLP(POSE_DIM, c.hidden, c.hidden, c.pose_layers, c.dropout)
        self.text_encoder = MLP(c.text_dim, c.hidden, c.hidden, c.text_layers, c.dropout)
        self.fuse_pose = nn.Linear(c.hidden, c.head_hidden)
        self.fuse_text = nn.Linear(c.hidden, c.head_hidden, bias=False)
        self.head = MLP(c.head_hidden, c.head_hidden, 1, c.head_layers, c.dropout)
        self.margin_head = nn.Linear(c.hidden, c.margin_outputs) if c.margin_outputs else None

    def pose_from_boxes(self, subject: Tensor, anchor: Tensor) -> Tensor:
        """``normalise_pose`` with this model's scale. Shapes: (M, 6), (M, 6) -> (M, 18)"""
        return normalise_pose(subject, anchor, self.config.pose_scale)

    def encode_pose(self, pose: Tensor) -> Tensor:
        """Shapes: pose: (B, 18) -> (B, head_hidden), ready to fuse."""
        return self.fuse_pose(F.gelu(self.pose_encoder(pose)))

    def margins(self, pose: Tensor) -> Tensor:
        """The auxiliary head: predicted signed margins (metres) of the base relations, in rules.BASE_RELATIONS order.

        Shapes: pose: (B, 18) -> (B, margin_outputs)
        """
        if self.margin_head is None:
            raise ValueError("this SRP has no margin head (margin_outputs=0)")
        return self.margin_head(self.pose_encoder(pose))

    def phrase_features(self, encoder: PhraseEncoder, phrases: Sequence[str]) -> Tensor:
        """``phrase_features`` with this model's templates. Shapes: returns (len(phrases), text_dim)"""
        return phrase_features(encoder, phrases, self.config.phrase_templates)

    def encode_text(self, text: Tensor) -> Tensor:
        """Shapes: text: (P, D) unit text features -> (P, head_hidden), ready to fuse."""
        return self.fuse_text(F.gelu(self.text_encoder(text)))

    def fuse(self, pose_feature: Tensor, text_feature: Tensor) -> Tensor:
        """Logits from encoded features that broadcast against each other.

        Shapes:
            pose_feature: (..., head_hidden), text_feature: (..., head_hidden) -> (...)
        """
        return self.head(F.gelu(pose_feature + text_feature)).squeeze(-1)

    def forward(self, pose: Tensor, text: Tensor) -> Tensor:
        """Logit that row b's phrase describes row b's pose pair.

        Shapes:
            pose: (B, 18) from ``normalise_pose``, text: (B, D) unit text features -> logits (B,)
        """
        return self.fuse(self.encode_pose(pose), self.encode_text(text))

    def grid_logits(self, pose: Tensor, text: Tensor) -> Tensor:
        """Logits of every pose pair against every phrase.

        Shapes:
            pose: (B, 18), text: (P, D) -> logits (B, P)
        """
        p = self.encode_pose(pose)  # (B, Hh)
        t = self.encode_text(text)  # (P, Hh)
        return self.fuse(p[:, None, :], t[None, :, :])  # (B, P)
