"""LightningDataModule for the SRP: synthetic pose pairs generated up front, phrase features encoded once.

A batch is ``B`` pose pairs (both boxes in the pair's frame, and which base relations
hold there) plus one text feature per training phrase (augmented for training, clean
for validation); the module scores every pair against every phrase. Everything is
drawn from generators seeded by ``seed``, and batches are served in a seeded order in
the main process, so a run is reproducible; under DDP each process takes its share of each
batch (``train.batches``) and draws the same phrases, so N processes step as one does.
"""

from __future__ import annotations

import logging
from typing import Any

import lightning as L
import numpy as np
import torch
from torch.utils.data import BatchSampler, DataLoader, Dataset, RandomSampler, SequentialSampler

from data_synth.box_stats import load_box_stats
from data_synth.phrases import AugmentConfig, PhraseFeatures
from data_synth.pose_pairs import PosePairConfig, PosePairs, generate
from ovsg.encoders.base import TextEncoder, create_encoder
from ovsg.models.srp import PHRASE_SLOT
from ovsg.spatial.phrases import HELDOUT_TABLE, TRAIN_TABLE, load_phrase_table
from train.batches import ShardedBatchSampler, process_share

log = logging.getLogger(__name__)


class PairBatches(Dataset):
    """Indexed by a list of pair indices (from a ``BatchSampler``): returns one whole batch.

    Shapes of a batch: subject (B, 6), anchor (B, 6), relations (B, R) bool, margins (B, R) metres, frame (B,),
    text (P, D), masks (P, R) bool (P: the batch's phrases; all of them for validation).
    """

    def __init__(self, pairs: PosePairs, phrases: PhraseFeatures, augment: bool, seed: int) -> None:
        subject, anchor = pairs.framed()
        self.subject = torch.from_numpy(subject).float()
        self.anchor = torch.from_numpy(anchor).float()
        margins = pairs.margins()
        self.relations = torch.from_numpy(margins > 0)
        self.margins = torch.from_numpy(margins).float()
        self.frame = torch.from_numpy(pairs.frame.astype(np.int64))
        self.phrases = phrases
        self.augment = augment
        self.generator = torch.Generator().manual_seed(seed)

    def __len__(self) -> int:
        return len(self.subject)

    def __getitem__(self, index: list[int]) -> dict[str, torch.Tensor]:
        idx = torch.as_tensor(index, dtype=torch.long)
        if self.augment:
            text, masks = self.phrases.sample(self.generator)
        else:
            text, masks = self.phrases.clean(), self.phrases.masks
        return {
            "subject": self.subject[idx],
            "anchor": self.anchor[idx],
            "relations": self.relations[idx],
            "margins": self.margins[idx],
            "frame": self.frame[idx],
            "text": text,
            "masks": masks,
        }


class SRPDataModule(L.LightningDataModule):
    def __init__(
        self,
        n_train: int = 200_000,
        n_val: int = 10_000,
        batch_size: int = 512,
        val_batch_size: int = 1024,
        data_root: str | None = None,
        box_stats: str = "scannet",
        phrase_table: str = TRAIN_TABLE,
        heldout_table: str = HELDOUT_TABLE,
        generator: dict[str, Any] | None = None,
        augment: dict[str, Any] | None = None,
        encoder: dict[str, Any] | None = None,
        phrase_templates: list[str] | None = None,
        seed: int = 0,
    ) -> None:
        """Plain values only (Hydra passes them); dataclass configs are built here, so unknown keys fail at once.

        Args:
            generator: Fields of ``data_synth.pose_pairs.PosePairConfig`` (other than n_pairs, split).
            augment: Fields of ``data_synth.phrases.AugmentConfig``.
            encoder: ``{"name": <ENCODERS name>, <string options>...}``.
            phrase_templates: The model's ``SRPConfig.phrase_templates``; None = the bare phrase.
        """
        super().__init__()
        self.save_hyperparameters(logger=False)
        self.batch_size = batch_size
        self.val_batch_size = val_batch_size
        self.seed = seed
        gen = dict(generator or {})
        for reserved in ("n_pairs", "split", "data_root", "box_stats", "phrase_table"):
            if reserved in gen:
                raise ValueError(f"data.generator.{reserved} is set by the data module; use data.{reserved}")
        common = dict(data_root=data_root, box_stats=box_stats, phrase_table=phrase_table, **gen)
        self.train_config = PosePairConfig(n_pairs=n_train, split="train", **common)
        self.val_config = PosePairConfig(n_pairs=n_val, split="train", **common)
        self.augment_config = AugmentConfig(**(augment or {}))
        self.encoder_spec = dict(encoder or {"name": "minilm"})
        self.phrase_templates = tuple(phrase_templates or (PHRASE_SLOT,))
        self.table = load_phrase_table(phrase_table)
        self.heldout = load_phrase_table(heldout_table)
        self.train_set: PairBatches | None = None
        self.val_set: PairBatches | None = None

    @property
    def encoder(self) -> TextEncoder:
        spec = dict(self.encoder_spec)
        name = spec.pop("name")
        return create_encoder(name, **{k: str(v) for k, v in spec.items()})

    def setup(self, stage: str | None = None) -> None:
        if self.train_set is not None:
            return
        cfg = self.train_config
        stats = load_box_stats(cfg.data_root, "train", cfg.box_stats)  # type: ignore[arg-type]
        # independent streams: training pairs, validation pairs, phrase augmentation
        train_pairs = generate(cfg, np.random.default_rng([self.seed, 0]), stats)
        val_pairs = generate(self.val_config, np.random.default_rng([self.seed, 1]), stats)
        phrases = PhraseFeatures(
            self.table,
            self.encoder,
            self.augment_config,
            exclude=frozenset(self.heldout.texts()),
            templates=self.phrase_templates,
        )
        log.info(
            "SRP data: %d train / %d val pairs, %d phrases + %d word-drop variants, %s",
            len(train_pairs),
            len(val_pairs),
            phrases.n_phrases,
            phrases.n_variants,
            train_pairs.counts()["relation_positives"],
        )
        self.train_set = PairBatches(train_pairs, phrases, augment=True, seed=self.seed)
        self.val_set = PairBatches(val_pairs, phrases, augment=False, seed=self.seed)

    def train_dataloader(self) -> DataLoader:
        assert self.train_set is not None, "setup() first"
        order = RandomSampler(self.train_set, generator=torch.Generator().manual_seed(self.seed))
        batches = ShardedBatchSampler(order, self.batch_size, drop_last=True, **process_share(self.trainer))
        return DataLoader(self.train_set, sampler=batches, batch_size=None)

    def val_dataloader(self) -> DataLoader:
        assert self.val_set is not None, "setup() first"
        order = SequentialSampler(self.val_set)
        return DataLoader(
            self.val_set, sampler=BatchSampler(order, self.val_batch_size, drop_last=False), batch_size=None
        )
