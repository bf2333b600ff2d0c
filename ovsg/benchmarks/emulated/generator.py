"""The entry point: every building of the benchmark with its queries, and the manifest that describes them."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import asdict
from typing import Any

import numpy as np

from ovsg.benchmarks.emulated.building import EmulatedBuilding, make_building, scan_pool
from ovsg.benchmarks.emulated.config import GENERATOR, GENERATOR_VERSION, EmulatedConfig
from ovsg.benchmarks.emulated.queries import EmulatedQuery, make_queries
from ovsg.benchmarks.emulated.vocabulary import study_phrases
from ovsg.scenes.scannet import ScanNetScenes


def generate(
    config: EmulatedConfig, rng: np.random.Generator, scans: ScanNetScenes
) -> list[tuple[EmulatedBuilding, list[EmulatedQuery]]]:
    """Every building of the benchmark with its queries.

    Building i is drawn from the i-th child of ``rng`` (``rng.spawn``), so a building does not
    depend on how many others are generated, and evaluation can run them in any order.
    """
    pool = scan_pool(config, scans)
    out = []
    for index, child in enumerate(rng.spawn(config.buildings)):
        layout_rng, query_rng = child.spawn(2)
        building = make_building(config, layout_rng, scans, pool, index)
        out.append((building, make_queries(config, query_rng, building)))
    return out


def manifest(config: EmulatedConfig, data: Sequence[tuple[EmulatedBuilding, list[EmulatedQuery]]]) -> dict[str, Any]:
    """Generator, version, seed, config and counts of a generated benchmark."""
    queries = [q for _, qs in data for q in qs]
    kinds = Counter(q.kind for q in queries)
    _, source = study_phrases()
    return {
        "generator": GENERATOR,
        "version": GENERATOR_VERSION,
        "seed": config.seed,
        "config": asdict(config),
        "buildings": len(data),
        "scans": len({s for b, _ in data for s in b.scans}),
        "objects": sum(sum(1 for n in b.spec.nodes if n.type == "object") for b, _ in data),
        "agents": sum(sum(1 for n in b.spec.nodes if n.type == "agent") for b, _ in data),
        "abstract_relations": sum(len(b.spec.relations) for b, _ in data),
        "queries": dict(sorted(kinds.items())),
        "unique": {k: sum(q.unique for q in queries if q.kind == k) for k in sorted(kinds)},
        "study_phrases": source,
    }
