"""Training data of the GNN scorer: MatchTables of emulated queries on ScanNet TRAIN scans, precomputed once.

``precompute`` generates ``EmulatedConfig(split="train", ...)`` buildings (``ovsg.benchmarks.emulated``),
parses each query's text with the same parser the benchmark uses, builds the ``MatchTable`` with
the ``Grounder`` (the same candidates and pairs the hand-built scorers see) and flattens it with
``ovsg.scorers.gnn_features.featurize``. The label is the candidate that is the generated target;
queries whose target is not among the candidates (nothing to rank) are dropped and counted. The
target id is used for the label only, never as a feature. Results are cached (npz) by config.
``GNNDataConfig.kinds`` says which emulated query kinds are trained on: the paper's object-only
and whole by default (what the committed ``gnn_base`` saw); chain, negation and size can be added.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import time
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

import lightning as L
import numpy as np
import torch
from torch.utils.data import DataLoader, Dataset, RandomSampler

from ovsg.scorers.gnn_features import TableFeatures, featurize
from train.batches import ShardedBatchSampler, process_share

log = logging.getLogger(__name__)

ARRAYS = [f.name for f in fields(TableFeatures)]


@dataclass(frozen=True)
class GNNDataConfig:
    """Which queries; every field is data, the cache key is their hash."""

    buildings: int = 400
    val_buildings: int = 20
    queries_per_building: int = 20
    seed: int = 1000
    parser: str = "offline"
    spatial_scorer: str = "srp-rules"
    #: None: $OVSG_DATA_ROOT or ../shared/data
    data_root: str | None = None
    #: Emulated query kinds trained on (``ovsg.benchmarks.emulated.QUERY_KINDS``); the paper's two by
    #: default, the queries the committed gnn_base was trained on.
    kinds: tuple[str, ...] = ("object-only", "whole")


def _tables(config: GNNDataConfig, buildings: int, seed: int, workers_log: str) -> tuple[list[dict[str, Any]], dict]:
    """Featurised queries (dicts of arrays + label + kind) of ``buildings`` train-split buildings."""
    from ovsg.benchmarks.emulated import EmulatedConfig, generate
    from ovsg.encoders.encoder_set import EncoderSet
    from ovsg.grounding.engine import Grounder
    from ovsg.parsing.base import create_parser
    from ovsg.parsing.vocabulary import SceneVocabulary
    from ovsg.scenes.scannet import ScanNetScenes

    for name in ("ovsg.parsing", "ovsg.encoders", "ovsg.grounding", "ovsg.query"):
        logging.getLogger(name).setLevel(logging.ERROR)
    import ovsg.parsing.offline  # noqa: F401  (registers the offline parser)

    em = EmulatedConfig(
        seed=seed,
        split="train",
        buildings=buildings,
        queries_per_building=config.queries_per_building,
        kinds=tuple(config.kinds),  # type: ignore[arg-type]
    )
    data = generate(em, np.random.default_rng(em.seed), ScanNetScenes(config.data_root))
    encoders = EncoderSet.from_config()
    spatial = grounding_config(config).create_spatial_scorer()
    parser = create_parser(config.parser) if config.parser != "oracle" else None
    out: list[dict[str, Any]] = []
    stats = {"queries": 0, "not_parsed": 0, "no_candidates": 0, "target_missed": 0}
    for building, queries in data:
        graph = building.spec.build(encoders)
        vocabulary = SceneVocabulary.from_graph(graph)
        grounder = Grounder(graph, grounding_config(config), spatial_scorer=spatial)
        keys = np.array([n.key for n in graph.nodes], dtype=object)
        for q in queries:
            stats["queries"] += 1
            query = q.graph
            if parser is not None:
                try:
                    query = parser.parse(q.text, vocabulary)
                except ValueError:
                    stats["not_parsed"] += 1
                    continue
            try:
                table = grounder.match_table(query)  # the whole tree, as the benchmark grounds it
            except ValueError:
                stats["no_candidates"] += 1
                continue
            hit = np.flatnonzero(keys[table.candidates] == q.target)
            if len(hit) == 0:
                stats["target_missed"] += 1
                continue
            f = featurize(table)
            out.append({**{a: getattr(f, a) for a in ARRAYS}, "label": int(hit[0]), "kind": q.kind})
    log.info("%s: %s -> %d training queries", workers_log, stats, len(out))
    return out, stats


def grounding_config(config: GNNDataConfig) -> Any:
    """The ``GroundingConfig`` the training tables are built with (the benchmark's defaults)."""
    from ovsg.grounding.config import GroundingConfig

    return GroundingConfig(spatial_scorer=config.spatial_scorer)


def tables_fingerprint(config: GNNDataConfig) -> str:
    """Hash of what shapes a MatchTable: the grounding config, the source of the engine, spatial and
    parsing code, the word tables they read and the SRP cards (a retrained SRP has a new card).

    The cache must not outlive a change of edge distances (e.g. a new relative reading of relations).
    """
    import ovsg
    from ovsg.resources import PACKAGED_CHECKPOINTS

    root = Path(ovsg.__file__).resolve().parent
    h = hashlib.sha1(json.dumps(asdict(grounding_config(config)), sort_keys=True, default=str).encode())
    code = [*root.glob("grounding/*.py"), *root.glob("spatial/*.py"), *root.glob("parsing/*.py")]
    for path in sorted([*code, *root.glob("data/*.json"), *Path(PACKAGED_CHECKPOINTS).glob("srp/*.json")]):
        h.update(path.read_bytes())
    return h.hexdigest()[:12]


def precompute(config: GNNDataConfig, cache_dir: str | Path | None) -> tuple[list, list, dict[str, Any]]:
    """(train queries, val queries, stats); val buildings come from a different seed of the train split."""
    from ovsg.scorers.gnn_scorer import FEATURE_VERSION

    doc_key = {**asdict(config), "features": FEATURE_VERSION, "tables": tables_fingerprint(config)}
    key = hashlib.sha1(json.dumps(doc_key, sort_keys=True).encode()).hexdigest()[:12]
    cache = Path(cache_dir) / f"gnn_tables_{key}.npz" if cache_dir else None
    if cache is not None and cache.is_file():
        log.info("loading cached tables %s", cache)
        return load_tables(cache)
    start = time.perf_counter()
    train, train_stats = _tables(config, config.buildings, config.seed, "train")
    val, val_stats = _tables(config, config.val_buildings, config.seed + 1, "val")
    stats = {"train": train_stats, "val": val_stats, "seconds": round(time.perf_counter() - start, 1)}
    if cache is not None:  # written whole, then renamed: another DDP process may be reading the cache
        cache.parent.mkdir(parents=True, exist_ok=True)
        written = cache.with_name(f"{cache.name}.{os.getpid()}.tmp")
        save_tables(written, train, val, stats)
        os.replace(written, cache)
    return train, val, stats


def save_tables(path: Path, train: list[dict[str, Any]], val: list[dict[str, Any]], stats: dict[str, Any]) -> None:
    """The training tables as one ``.npz`` of plain arrays (no pickle): per split and feature array the
    queries' rows concatenated with their offsets, the labels, the kinds, and the stats as JSON text."""
    arrays: dict[str, np.ndarray] = {"stats": np.array(json.dumps(stats))}
    for split, items in (("train", train), ("val", val)):
        for a in ARRAYS:
            rows = [np.asarray(it[a]) for it in items]
            arrays[f"{split}/{a}"] = np.concatenate(rows) if rows else np.zeros(0)
            arrays[f"{split}/{a}/offsets"] = np.cumsum([0, *(len(r) for r in rows)])
        arrays[f"{split}/label"] = np.array([it["label"] for it in items], dtype=np.int64)
        arrays[f"{split}/kind"] = np.array([it["kind"] for it in items], dtype=str)
    with path.open("wb") as f:
        np.savez(f, **arrays)


def load_tables(path: Path) -> tuple[list[dict[str, Any]], list[dict[str, Any]], dict[str, Any]]:
    """What ``save_tables`` wrote: (train queries, val queries, stats), read with ``allow_pickle=False``."""
    with np.load(path, allow_pickle=False) as doc:
        splits = []
        for split in ("train", "val"):
            labels, kinds = doc[f"{split}/label"], doc[f"{split}/kind"]
            columns = {a: (doc[f"{split}/{a}"], doc[f"{split}/{a}/offsets"]) for a in ARRAYS}
            splits.append(
                [
                    {
                        **{a: rows[off[i] : off[i + 1]] for a, (rows, off) in columns.items()},
                        "label": int(labels[i]),
                        "kind": str(kinds[i]),
                    }
                    for i in range(len(labels))
                ]
            )
        return splits[0], splits[1], json.loads(str(doc["stats"]))


class QueryDataset(Dataset):
    def __init__(self, items: list[dict[str, Any]]) -> None:
        self.items = [it for it in items if len(it["cand_x"]) >= 2]  # one candidate: nothing to rank

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, i: int) -> dict[str, Any]:
        return self.items[i]


def collate(items: list[dict[str, Any]]) -> dict[str, torch.Tensor]:
    """Concatenate queries, offsetting group and candidate indices; ``query`` (C,) says whose candidate."""
    parts: dict[str, list[np.ndarray]] = {a: [] for a in ARRAYS}
    query, label = [], []
    n_cand = n_group = 0
    for i, it in enumerate(items):
        c, g = len(it["cand_x"]), len(it["group_x"])
        for a in ARRAYS:
            v = it[a]
            if a == "pair_group":
                v = v + n_group
            elif a == "group_cand":
                v = v + n_cand
            parts[a].append(v)
        query.append(np.full(c, i))
        label.append(n_cand + it["label"])
        n_cand += c
        n_group += g
    batch = {a: torch.from_numpy(np.concatenate(parts[a])) for a in ARRAYS}
    batch["query"] = torch.from_numpy(np.concatenate(query)).long()
    batch["label"] = torch.tensor(label, dtype=torch.long)
    batch["whole"] = torch.tensor([it["kind"] == "whole" for it in items])
    return batch


class GNNDataModule(L.LightningDataModule):
    def __init__(
        self,
        buildings: int = 400,
        val_buildings: int = 20,
        queries_per_building: int = 20,
        data_seed: int = 1000,
        parser: str = "offline",
        spatial_scorer: str = "srp-rules",
        data_root: str | None = None,
        kinds: tuple[str, ...] | list[str] = ("object-only", "whole"),
        cache_dir: str | None = None,
        batch_size: int = 64,
        seed: int = 0,
    ) -> None:
        super().__init__()
        self.config = GNNDataConfig(
            buildings=buildings,
            val_buildings=val_buildings,
            queries_per_building=queries_per_building,
            seed=data_seed,
            parser=parser,
            spatial_scorer=spatial_scorer,
            data_root=data_root,
            kinds=tuple(kinds),
        )
        self.cache_dir = cache_dir
        self.batch_size = batch_size
        self.seed = seed
        self.stats: dict[str, Any] = {}
        self._train: QueryDataset | None = None
        self._val: QueryDataset | None = None

    def setup(self, stage: str | None = None) -> None:
        if self._train is None:
            train, val, self.stats = precompute(self.config, self.cache_dir)
            self._train, self._val = QueryDataset(train), QueryDataset(val)
            self.stats["train_usable"], self.stats["val_usable"] = len(self._train), len(self._val)

    def train_dataloader(self) -> DataLoader:
        assert self._train is not None
        g = torch.Generator().manual_seed(self.seed)  # the order and the loader's base seed, as shuffle=True drew them
        order = RandomSampler(self._train, generator=g)
        batches = ShardedBatchSampler(order, self.batch_size, drop_last=False, **process_share(self.trainer))
        return DataLoader(self._train, batch_sampler=batches, collate_fn=collate, generator=g)

    def val_dataloader(self) -> DataLoader:
        assert self._val is not None
        return DataLoader(self._val, batch_size=256, shuffle=False, collate_fn=collate)
