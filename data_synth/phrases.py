"""Phrase augmentation for SRP training: random word drop and feature noise, as in the paper, seeded.

Word drop removes words that carry no relation ("the", "of", "side", ...), never a word
that changes what the phrase asserts ("just" makes "just to the left of" near, so it
stays). Filler insertion puts a verb that carries no relation in front ("located",
"situated": the rule scorer's ``keywords.FILLER``), so the model learns to ignore such
words. Every variant is encoded once, up front; per batch each phrase is served as its
original or one of its variants, optionally mixed with another phrasing of the same
combination of base relations, plus Gaussian noise on the unit feature (renormalised).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations

import torch

from ovsg.encoders.base import TextEncoder
from ovsg.models.srp import PHRASE_SLOT, phrase_features
from ovsg.spatial.phrases import PhraseTable

#: Words whose removal keeps the meaning of every phrase in the tables.
DROPPABLE = frozenset({"the", "of", "to", "at", "a", "an", "side", "part", "corner", "and", "up", "hand"})
#: Verbs from ``ovsg.spatial.keywords.FILLER`` (words with no relation of their own) put in front of a phrase.
FILLER_PREFIXES = ("located", "situated", "positioned", "placed", "found", "kept", "standing", "lying")


def filler_variants(phrase: str, exclude: frozenset[str] = frozenset()) -> list[str]:
    """The phrase behind each filler verb ("located in front of"); never one of ``exclude``."""
    words = phrase.split()
    return [f"{w} {phrase}" for w in FILLER_PREFIXES if w not in words and f"{w} {phrase}" not in exclude]


def drop_variants(phrase: str, max_drops: int = 2, exclude: frozenset[str] = frozenset()) -> list[str]:
    """Distinct phrasings with 1..max_drops droppable words removed.

    Never empty, never the phrase itself, never one of ``exclude`` (pass the held-out
    phrasings: "just to the left of" minus "to the" is the held-out "just left of").
    """
    words = phrase.split()
    positions = [i for i, w in enumerate(words) if w in DROPPABLE]
    out: list[str] = []
    for k in range(1, max_drops + 1):
        for drop in combinations(positions, k):
            kept = " ".join(w for i, w in enumerate(words) if i not in drop)
            if kept and kept != phrase and kept not in out and kept not in exclude:
                out.append(kept)
    return out


@dataclass(frozen=True)
class AugmentConfig:
    #: Probability that a phrase is served as one of its variants (word drop, or a filler verb in front).
    word_drop: float = 0.3
    #: Standard deviation of the Gaussian noise added to each feature dimension before renormalising.
    noise_std: float = 0.02
    #: Most words dropped from one phrase.
    max_drops: int = 2
    #: Also serve filler-prefixed variants ("situated behind") among the variants.
    fillers: bool = True
    #: Probability that a phrase's feature is mixed (random convex weight) with another phrasing of its combination.
    mix: float = 0.3
    #: Phrasings per combination of base relations in each training batch (drawn at random); 0 = every phrase.
    #: One per combination keeps every combination in every batch at a quarter of the cost of all 90.
    per_combination: int = 1

    def __post_init__(self) -> None:
        if not (0 <= self.word_drop <= 1 and 0 <= self.mix <= 1) or self.noise_std < 0:
            raise ValueError("need 0 <= word_drop <= 1, 0 <= mix <= 1 and noise_std >= 0")
        if self.max_drops < 0 or self.per_combination < 0:
            raise ValueError("need max_drops >= 0 and per_combination >= 0")


class PhraseFeatures:
    """Text features of a phrase table and of its word-drop variants, encoded once.

    Shapes:
        clean(): (P, D) and masks (P, R); sample(generator): (P', D) augmented features and
        their masks (P', R), P' = per_combination * combinations (or P).
    """

    def __init__(
        self,
        table: PhraseTable,
        encoder: TextEncoder,
        config: AugmentConfig | None = None,
        exclude: frozenset[str] = frozenset(),
        templates: Sequence[str] = (PHRASE_SLOT,),
    ) -> None:
        """``templates``: the SRP's ``phrase_templates``, so that training sees the features inference computes."""
        self.table = table
        self.config = config or AugmentConfig()
        phrases = table.texts()
        variants = [drop_variants(p, self.config.max_drops, exclude) for p in phrases]
        if self.config.fillers:
            variants = [vs + filler_variants(p, exclude) for p, vs in zip(phrases, variants)]
        #: every string the model is trained on: the phrases, then their variants
        self.texts = phrases + [v for vs in variants for v in vs]
        texts = self.texts
        self.features = phrase_features(encoder, texts, templates)  # (P + V, D)
        self.n_phrases = len(phrases)
        self.n_variants = len(texts) - len(phrases)
        # variant rows of phrase p: offsets[p] .. offsets[p] + counts[p]
        counts = torch.tensor([len(vs) for vs in variants], dtype=torch.long)
        self.counts = counts
        self.offsets = len(phrases) + torch.cumsum(counts, 0) - counts
        self.masks = torch.tensor(table.masks(), dtype=torch.bool)  # (P, R)
        combos = table.combinations()
        of_combo = [combos.index(r) for r in table.phrases.values()]
        self.combo_phrases = [torch.tensor([p for p, c in enumerate(of_combo) if c == k]) for k in range(len(combos))]
        self.of_combo = torch.tensor(of_combo)

    def clean(self) -> torch.Tensor:
        return self.features[: self.n_phrases]

    def sample(self, generator: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        """Phrases for one batch, each as its original or (with ``word_drop``) a random variant, plus noise."""
        k = self.config.per_combination
        if k == 0:
            phrase = torch.arange(self.n_phrases)
        else:
            phrase = torch.cat([ids[torch.randint(len(ids), (k,), generator=generator)] for ids in self.combo_phrases])
        x = self._variant_features(phrase, generator)
        if self.config.mix > 0:  # a convex mix with another phrasing of the same combination
            partner = torch.stack(
                [
                    ids[torch.randint(len(ids), (1,), generator=generator)][0]
                    for ids in (self.combo_phrases[c] for c in self.of_combo[phrase])
                ]
            )
            y = self._variant_features(partner, generator)
            mixed = torch.rand(len(phrase), generator=generator) < self.config.mix
            lam = torch.rand(len(phrase), 1, generator=generator)
            x = torch.where(mixed[:, None], lam * x + (1 - lam) * y, x)
            x = x / x.norm(dim=1, keepdim=True).clamp(min=1e-6)
        if self.config.noise_std > 0:
            x = x + self.config.noise_std * torch.randn(x.shape, generator=generator)
            x = x / x.norm(dim=1, keepdim=True).clamp(min=1e-6)
        return x, self.masks[phrase]

    def _variant_features(self, phrase: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
        """Each phrase's original feature or (with ``word_drop``) one of its variants'. Shapes: (n,) -> (n, D)"""
        counts = self.counts[phrase]
        drop = (torch.rand(len(phrase), generator=generator) < self.config.word_drop) & (counts > 0)
        pick = (torch.rand(len(phrase), generator=generator) * counts.clamp(min=1)).long()
        return self.features[torch.where(drop, self.offsets[phrase] + pick, phrase)]
