"""Spatial scorers: the likelihood that a relation phrase describes a pose pair.

The grounding engine expresses every (subject, anchor) pair in its reference frame
and asks a ``SpatialScorer`` for one batch of likelihoods; the trained SRP and the
geometric-rule baseline are interchangeable behind this interface.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from scipy.special import log_expit

from ovsg.registry import Registry
from ovsg.spatial.keywords import UnknownPhraseError, base_relations_of
from ovsg.spatial.rules import DIRECTIONAL, lateral_margin, margin, proximity

#: Relations for which, of two anchors that both satisfy it, the nearer one is meant.
PROXIMAL = (*DIRECTIONAL, "near")


class SpatialScorer(ABC):
    """Scores "subject <phrase> anchor" for a batch of pose pairs given in one frame each."""

    name: str
    #: Whether ``log_score`` already includes ``pragmatic_log_prior``; where it does not (a scorer
    #: that only says whether a phrase holds, as the SRP), the engine adds the prior itself.
    pragmatic: bool = False

    @abstractmethod
    def score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """Likelihood in [0, 1] that ``phrase`` describes each pair.

        Shapes:
            subject: (M, 6), anchor: (M, 6) boxes in the pair's frame -> (M,)
        """

    def log_score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """``log(score)``, the form the matcher uses: it keeps far-off pairs ranked instead of tied at 0.

        Shapes:
            subject: (M, 6), anchor: (M, 6) -> (M,) <= 0
        """
        return np.log(np.maximum(self.score(phrase, subject, anchor), np.finfo(np.float64).tiny))

    def check_phrase(self, phrase: str) -> None:
        """Raise ``ValueError`` early when the scorer cannot read ``phrase`` at all."""

    @classmethod
    def create(cls, furniture: bool = True) -> SpatialScorer:
        """The scorer as the engine builds it: with its furniture-true readings of the directions,
        "under", "on" and "against" (``rules.MARGINS``), or, for the ``furniture_relations`` ablation,
        without them (``rules.CLASSIC_MARGINS``, or a model trained on those). A scorer with no such
        readings (one registered by a user) is built the same either way."""
        return cls()


SPATIAL_SCORERS: Registry[type[SpatialScorer]] = Registry("spatial scorer")
SPATIAL_SCORERS.add_lazy("srp", "ovsg.spatial.srp_scorer")  # the trained SRP; torch loads only when it is built
SPATIAL_SCORERS.add_lazy("srp-rules", "ovsg.spatial.srp_scorer")  # the SRP and the rules together


def pragmatic_log_prior(
    phrase: str,
    subject: np.ndarray,
    anchor: np.ndarray,
    lateral_temperature: float = 0.2,
    proximity_scale: float = 3.0,
) -> np.ndarray:
    """What a speaker means beyond the phrase being true, as a log-prior over pose pairs.

    A lone direction ("in front of") points straight out from the anchor, not diagonally; of two
    anchors that both satisfy a directional or "near" phrase, the nearer one is meant (the cup
    left of the machine is the one next to it). These preferences hold whatever decides truth,
    so the engine applies them to any scorer; phrases the keyword reading cannot place get 0.

    Shapes:
        subject: (M, 6), anchor: (M, 6) in one frame -> (M,) <= 0
    """
    try:
        relations = base_relations_of(phrase)
    except UnknownPhraseError:
        return np.zeros(len(subject))
    log_p = np.zeros(len(subject))
    if len(relations) == 1 and relations[0] in DIRECTIONAL:
        log_p += log_expit(lateral_margin(relations[0], subject, anchor) / lateral_temperature)
    if any(rel in PROXIMAL for rel in relations):
        log_p -= proximity(subject, anchor) / proximity_scale
    return log_p


def is_comparative(phrase: str) -> bool:
    """Whether a phrase ranks candidates against each other: "near", "left of" (not "on", "above", "in").

    "The mirror near the curtain" is the mirror nearer to it than the other mirrors, while "the cup
    on the table" is true or false of each cup by itself. Phrases the keyword reading cannot
    place are treated as absolute.
    """
    try:
        relations = base_relations_of(phrase)
    except UnknownPhraseError:
        return False
    return all(rel in PROXIMAL for rel in relations)


@SPATIAL_SCORERS.register("rules")
class GeometricRuleScorer(SpatialScorer):
    """The geometric-rule baseline: keyword reading of the phrase, soft margins of the base rules.

    Each asserted base relation contributes ``sigmoid(margin / temperature)``, times
    ``pragmatic_log_prior``'s preferences (the anchor's strip over its diagonals for a lone
    direction; the nearer of two anchors for a directional or "near" phrase). ``furniture=False``
    reads the classic margins (``rules.CLASSIC_MARGINS``), for the ablation.
    """

    name = "rules"
    pragmatic = True

    def __init__(
        self,
        temperature: float = 0.05,
        proximity_scale: float = 3.0,
        lateral_temperature: float = 0.2,
        furniture: bool = True,
    ) -> None:
        if min(temperature, proximity_scale, lateral_temperature) <= 0:
            raise ValueError("temperature, proximity_scale and lateral_temperature must be positive")
        self.furniture = furniture
        self.temperature = temperature
        self.lateral_temperature = lateral_temperature
        self.proximity_scale = proximity_scale

    @classmethod
    def create(cls, furniture: bool = True) -> GeometricRuleScorer:
        return cls(furniture=furniture)

    def check_phrase(self, phrase: str) -> None:
        base_relations_of(phrase)

    def score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        return np.exp(self.log_score(phrase, subject, anchor))

    def log_score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        prior = pragmatic_log_prior(phrase, subject, anchor, self.lateral_temperature, self.proximity_scale)
        return self.truth_log_score(phrase, subject, anchor) + prior

    def truth_log_score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """Log-likelihood that the phrase holds, without the pragmatic prior: the soft margins alone.

        Shapes:
            subject: (M, 6), anchor: (M, 6) -> (M,) <= 0
        """
        log_p = np.zeros(len(subject))
        for rel in base_relations_of(phrase):
            log_p += log_expit(margin(rel, subject, anchor, self.furniture) / self.temperature)
        return log_p
