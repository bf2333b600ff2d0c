"""The trained Spatial Relationship Predictor behind the ``SpatialScorer`` interface.

``SRPScorer()`` loads the committed default checkpoint (``checkpoints/srp/srp_base_v2.safetensors``),
builds the text encoder its card names, and refuses a checkpoint whose encoder,
feature dimension or phrase table differ from what this installation has. A phrase
is encoded once and cached; a batch of pose pairs is one forward pass. torch is
imported only when a scorer is built, so registering it costs nothing.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.encoders.base import TextEncoder, create_encoder
from ovsg.quoting import excerpt
from ovsg.resources import PACKAGED_CHECKPOINTS
from ovsg.spatial.keywords import FILLER, RELATION_WORDS, UnknownPhraseError, phrase_words
from ovsg.spatial.phrases import TRAIN_TABLE, load_phrase_table
from ovsg.spatial.scorer import SPATIAL_SCORERS, SpatialScorer, is_comparative

log = logging.getLogger(__name__)

#: Log-likelihood below which comparative SRP scores are tied (p = 0.001): a clearly false pair.
LOG_FLOOR = float(np.log(1e-3))
#: The exported default SRP (srp_base_v2.safetensors + its card), committed with the repository: trained
#: on pose pairs labelled by the furniture-true rules (``rules.MARGINS``) and phrase table v2 ("against").
DEFAULT_CHECKPOINT = PACKAGED_CHECKPOINTS / "srp" / "srp_base_v2.safetensors"
#: The previous default, kept as it was exported: trained on the classic rules (``rules.CLASSIC_MARGINS``)
#: and phrase table v1; the ``furniture_relations`` ablation loads it.
CLASSIC_CHECKPOINT = PACKAGED_CHECKPOINTS / "srp" / "srp_base.safetensors"


def canonical_phrase(phrase: str) -> str:
    """Lower case, single spaces: the form the training phrases have."""
    return " ".join(phrase.lower().split())


@SPATIAL_SCORERS.register("srp")
class SRPScorer(SpatialScorer):
    """Likelihood that a free-form spatial phrase describes each pose pair, from a trained SRP."""

    name = "srp"

    def __init__(
        self,
        checkpoint: str | Path = DEFAULT_CHECKPOINT,
        encoder_options: dict[str, str] | None = None,
        threads: int | None = 1,
    ) -> None:
        """Load an exported SRP and the encoder its card names.

        Args:
            checkpoint: An export: ``<name>.safetensors`` (or its ``<name>.json`` card, or the path without suffix).
            encoder_options: Overrides of the card's encoder options, e.g. where a CLIP
                checkpoint lives on this machine; the encoder id must still match the card.
            threads: torch threads while scoring (restored afterwards); None keeps the process
                setting. The SRP's matrices are small: one thread scored a 2,080-pair batch as
                fast as two on an idle 2-core machine (14 ms) and 13x faster on a busy one.
        """
        from ovsg.models import checkpoint_files, load, read_card

        weights, _ = checkpoint_files(checkpoint)
        card = read_card(weights, "train one with `python train/srp.py` or pass checkpoint=<name>.safetensors")
        spec = card.get("text_encoder") or {}
        if "name" not in spec:
            raise ValueError(f"checkpoint {weights}: its card names no text_encoder")
        options = {**spec.get("options", {}), **(encoder_options or {})}
        model = load(weights)  # before the encoder: a broken weights file fails in a second, not after it loads
        encoder = create_encoder(spec["name"], **{k: str(v) for k, v in options.items()})
        check_card(card, encoder, weights)
        self._setup(model, encoder, card, weights, threads)

    @classmethod
    def create(cls, furniture: bool = True) -> SRPScorer:
        return cls(DEFAULT_CHECKPOINT if furniture else CLASSIC_CHECKPOINT)

    @classmethod
    def from_model(
        cls, model: Any, encoder: TextEncoder, card: dict[str, Any] | None = None, threads: int | None = None
    ) -> SRPScorer:
        """A scorer around an in-memory model (used at the end of training, before export)."""
        scorer = cls.__new__(cls)
        scorer._setup(model, encoder, card or {}, None, threads)
        return scorer

    def _setup(
        self, model: Any, encoder: TextEncoder, card: dict[str, Any], checkpoint: Path | None, threads: int | None
    ) -> None:
        if threads is not None and threads < 1:
            raise ValueError(f"threads must be >= 1 or None, got {threads}")
        self.model = model.eval()
        self.encoder = encoder
        self.card = card
        self.checkpoint = checkpoint
        self.threads = threads
        self._text_cache: dict[str, Any] = {}
        table = load_phrase_table((card.get("phrase_table") or {}).get("name", TRAIN_TABLE))
        #: the words of its training phrases and of the keyword tables: what ``check_phrase`` trusts
        self._trained_words = frozenset(w for p in table.texts() for w in phrase_words(p)) | RELATION_WORDS | FILLER

    @contextmanager
    def _torch(self) -> Iterator[Any]:
        """inference mode with this scorer's thread count, the process setting restored afterwards."""
        import torch

        previous = torch.get_num_threads()
        if self.threads is not None and self.threads != previous:
            torch.set_num_threads(self.threads)
        try:
            with torch.inference_mode():
                yield torch
        finally:
            if torch.get_num_threads() != previous:
                torch.set_num_threads(previous)

    # ------------------------------------------------------------------ SpatialScorer
    def check_phrase(self, phrase: str) -> None:
        """Refuse (``UnknownPhraseError``) a phrase the SRP cannot read, as the rule scorer does.

        Free wording is welcome, within what the model can know: the phrase must hold a relation
        word it was trained on (its phrase table's words and the keyword tables', fillers aside),
        and each other word must be whole in its text encoder's vocabulary ("suspended over": yes;
        "flibbers": no relation word, and pieced together from fragments).
        """
        if not canonical_phrase(phrase):
            raise ValueError("the SRP scorer needs a non-empty spatial phrase")
        words = phrase_words(phrase)
        unknown = [w for w in words if w not in self._trained_words and not self.encoder.knows_word(w)]
        if unknown or not any(w in self._trained_words and w not in FILLER for w in words):
            what = f"unknown word(s) {', '.join(map(repr, unknown))}" if unknown else "no relation word it knows"
            raise UnknownPhraseError(
                f"the SRP scorer cannot read the spatial phrase {excerpt(phrase)} ({what}); it reads wordings of "
                "left/right/front/behind, on/in/above/under and near, e.g. 'to the left of', 'on top of'"
            )

    def score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """Likelihood in [0, 1] that ``phrase`` describes each pair.

        Shapes:
            subject: (M, 6), anchor: (M, 6) boxes in the pair's frame -> (M,)
        """
        subject, anchor = _pairs(subject, anchor)
        if len(subject) == 0:
            return np.zeros(0)
        text = self._text_feature(phrase)  # (1, Hh)
        with self._torch() as torch:
            pose = self.model.pose_from_boxes(torch.from_numpy(subject), torch.from_numpy(anchor)).float()
            logits = self.model.fuse(self.model.encode_pose(pose), text)  # (M,)
            return torch.sigmoid(logits).double().numpy()

    def log_score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """``log(score)``; for a comparative phrase ("near", "left of") floored at ``LOG_FLOOR``.

        Trained on hard labels, the SRP is confident and right about whether a phrase holds,
        but how false a false pair is carries no order (a chair 2 m from a table scores "near"
        higher than one 0.6 m away). For comparative phrases the engine's pragmatic prior
        orders such pairs (the nearer, the straighter ahead), so the floor ties them and lets
        it; for "on", "in", "above" nothing else orders them, and the SRP's own order is kept.

        Shapes:
            subject: (M, 6), anchor: (M, 6) -> (M,) <= 0
        """
        log_p = super().log_score(phrase, subject, anchor)
        return np.maximum(log_p, LOG_FLOOR) if is_comparative(phrase) else log_p

    # ------------------------------------------------------------------ batches of phrases
    def score_grid(self, phrases: list[str], subject: np.ndarray, anchor: np.ndarray, batch: int = 4096) -> np.ndarray:
        """Likelihoods of every pair against every phrase, each pose encoded once.

        Shapes:
            subject: (M, 6), anchor: (M, 6) -> (M, len(phrases))
        """
        subject, anchor = _pairs(subject, anchor)
        self._cache_text_features(phrases)  # one encoder batch
        out = np.zeros((len(subject), len(phrases)))
        with self._torch() as torch:
            text = torch.cat([self._text_feature(p) for p in phrases])  # (P, Hh)
            for start in range(0, len(subject), batch):
                s = torch.from_numpy(subject[start : start + batch])
                a = torch.from_numpy(anchor[start : start + batch])
                pose = self.model.encode_pose(self.model.pose_from_boxes(s, a).float())  # (b, Hh)
                logits = self.model.fuse(pose[:, None, :], text[None, :, :])  # (b, P)
                out[start : start + batch] = torch.sigmoid(logits).double().numpy()
        return out

    def _text_feature(self, phrase: str) -> Any:
        """The phrase's projected text feature, cached. Shapes: returns (1, head_hidden)"""
        key = canonical_phrase(phrase)
        if not key:
            raise ValueError("the SRP scorer needs a non-empty spatial phrase")
        self._cache_text_features([key])
        return self._text_cache[key]

    def _cache_text_features(self, phrases: list[str]) -> None:
        """Encode (through the model's phrase templates) and project the phrases not yet cached, in one batch."""
        import torch

        new = sorted({canonical_phrase(p) for p in phrases} - set(self._text_cache) - {""})
        if not new:
            return
        with torch.inference_mode():
            projected = self.model.encode_text(self.model.phrase_features(self.encoder, new))  # (n, Hh)
        for key, row in zip(new, projected):
            self._text_cache[key] = row[None, :]


@SPATIAL_SCORERS.register("srp-rules")
class SRPRuleScorer(SpatialScorer):
    """The SRP and the geometric rules together: the mean of their log-likelihoods (a geometric mean).

    The two are wrong in different places: the SRP reads free wording ("suspended over") but is
    over-sure near the edges of its training labels; the rules read only keyword relations but
    degrade smoothly with the margin. Where the rules can read the phrase, each counts half; where
    they cannot, the SRP decides alone. Like the SRP it leaves the pragmatic prior to the engine, and
    for a comparative phrase each half is floored at ``LOG_FLOOR``. On the development sets (commit
    65722af, offline parser, OVSG-L) the blend reads Nr3D 71.46 and ScanRefer 69.0, against 71.35 / 67.4
    for the SRP alone and 70.05 / 68.1 for the rules alone; weights 0.3 and 0.7 on the rules gave
    71.46 / 68.3 and 71.35 / 68.8.
    """

    name = "srp-rules"

    def __init__(
        self,
        checkpoint: str | Path = DEFAULT_CHECKPOINT,
        rules_weight: float = 0.5,
        furniture: bool = True,
        encoder_options: dict[str, str] | None = None,
        threads: int | None = 1,
    ) -> None:
        from ovsg.spatial.scorer import GeometricRuleScorer

        if not 0.0 <= rules_weight <= 1.0:
            raise ValueError(f"rules_weight must lie in [0, 1], got {rules_weight}")
        self.srp = SRPScorer(checkpoint, encoder_options, threads)
        self.rules = GeometricRuleScorer(furniture=furniture)
        self.rules_weight = rules_weight

    @classmethod
    def create(cls, furniture: bool = True) -> SRPRuleScorer:
        return cls(DEFAULT_CHECKPOINT if furniture else CLASSIC_CHECKPOINT, furniture=furniture)

    def check_phrase(self, phrase: str) -> None:
        """The SRP's check: what it can read, the blend can (the rules' half drops out where they cannot)."""
        self.srp.check_phrase(phrase)

    def score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        return np.exp(self.log_score(phrase, subject, anchor))

    def log_score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        srp = self.srp.log_score(phrase, subject, anchor)  # floored for a comparative phrase
        try:
            rules = self.rules.truth_log_score(phrase, subject, anchor)
        except UnknownPhraseError:
            return srp
        if is_comparative(phrase):  # the rules' clearly false pairs tied too, as the SRP's are
            rules = np.maximum(rules, LOG_FLOOR)
        return (1.0 - self.rules_weight) * srp + self.rules_weight * rules


def check_card(card: dict[str, Any], encoder: TextEncoder, where: str | Path) -> None:
    """Refuse a checkpoint whose encoder id, feature dimension or phrase table differ from this setup."""
    from ovsg.models import verify_card

    verify_card(card, {"text_encoder.id": encoder.encoder_id, "text_encoder.dim": encoder.dim}, where)
    verify_card(card, {"model.text_dim": encoder.dim}, where)
    table_spec = card.get("phrase_table") or {}
    if "name" not in table_spec:
        raise ValueError(f"checkpoint {where}: its card names no phrase_table")
    try:
        table = load_phrase_table(table_spec["name"])
    except FileNotFoundError as err:
        raise ValueError(
            f"checkpoint {where} was trained on phrase table {table_spec['name']!r}, which this ovsg does not ship"
        ) from err
    verify_card(card, {"phrase_table.hash": table.hash}, where)


def _pairs(subject: np.ndarray, anchor: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    subject = np.ascontiguousarray(np.atleast_2d(subject), dtype=np.float64)
    anchor = np.ascontiguousarray(np.atleast_2d(anchor), dtype=np.float64)
    if subject.shape != anchor.shape or subject.shape[-1] != 6:
        raise ValueError(f"subject and anchor must both be (M, 6) boxes, got {subject.shape} and {anchor.shape}")
    if not (np.all(np.isfinite(subject)) and np.all(np.isfinite(anchor))):
        raise ValueError("pose pairs contain a NaN or infinite coordinate")
    return subject, anchor
