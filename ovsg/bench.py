"""``ovsg bench``: graph build time, match latency and peak memory on synthetic and ScanNet scenes.

The synthetic scenes (``ovsg.benchmarks.synthetic``) are floors of furnished rooms, a
10,000-object scene ~400 rooms, plus a building of several storeys at 100,000 objects; their
queries are drawn with the geometric rules, so every query has real context to match.
"""

from __future__ import annotations

import logging
import resource
import sys
import time
from pathlib import Path

import numpy as np

from ovsg.benchmarks.synthetic import FLOOR_NAMES, sample_queries, synthetic_scene
from ovsg.encoders.encoder_set import EncoderSet
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.query.graph import QueryGraph
from ovsg.scenes.scannet import ScanNetScenes
from ovsg.scenes.spec import SceneSpec

log = logging.getLogger(__name__)

#: Pose pairs of one SRP batch: every candidate-neighbour pair of a 130-object scene (16 neighbours each).
SRP_BATCH = 130 * 16


def time_scene(
    spec: SceneSpec, encoders: EncoderSet, queries: list[QueryGraph], config: GroundingConfig
) -> dict[str, float | int | str]:
    start = time.perf_counter()
    graph = spec.build(encoders)
    build_ms = (time.perf_counter() - start) * 1e3
    grounder = Grounder(graph, config)
    for q in queries:  # warm-up: encodes each query string once
        grounder.ground(q)
    times = []
    for q in queries:
        t0 = time.perf_counter()
        grounder.ground(q)
        times.append((time.perf_counter() - t0) * 1e3)
    return {
        "scene": spec.name,
        "objects": sum(1 for n in spec.nodes if n.type == "object"),
        "queries": len(queries),
        "build_ms": round(build_ms, 2),
        "p50_ms": round(float(np.percentile(times, 50)), 3),
        "p95_ms": round(float(np.percentile(times, 95)), 3),
        "peak_rss_mib": peak_rss_mib(),
    }


def peak_rss_mib() -> float:
    """The process's peak resident memory so far (``ru_maxrss``), in MiB: encoders, scorers, scenes and graphs."""
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return round(peak / (2**20 if sys.platform == "darwin" else 2**10), 1)  # bytes on macOS, KiB on Linux


def run_benchmark(
    sizes: list[int],
    queries: int = 50,
    seed: int = 0,
    data_root: str | Path | None = None,
    method: str = "likelihood",
    building: int = 0,
    floors: int = 10,
) -> dict[str, object]:
    """Build and match timings for synthetic scenes of ``sizes`` objects, the largest ScanNet scan and, when
    ``building`` > 0, a building of that many objects on ``floors`` storeys (timed last, so its row's peak
    memory is the building's)."""
    if not sizes or min(sizes) < 1:
        raise ValueError(f"scene sizes must be positive integers, got {sizes}")
    if building < 0:
        raise ValueError(f"--building is a number of objects (0: no building row), got {building}")
    if building and not 1 <= floors <= len(FLOOR_NAMES):  # checked before the other rows take minutes
        raise ValueError(f"--floors must be 1 to {len(FLOOR_NAMES)}, got {floors}")
    config = GroundingConfig(method=method)
    t0 = time.perf_counter()
    encoders = EncoderSet.from_config()
    encoders.object.encode(["warm up"])
    encoders.words.encode(["warm"])
    load_s = time.perf_counter() - t0
    rows = []
    try:
        scans = ScanNetScenes(data_root)
    except FileNotFoundError as err:
        log.warning("skipping the ScanNet row: %s", err)
    else:
        largest = max(scans.scene_ids(), key=scans.num_objects)
        spec = scans.load(largest)
        rows.append(time_scene(spec, encoders, sample_queries(spec, queries, np.random.default_rng(seed)), config))
    for n in sizes:
        rng = np.random.default_rng(seed)
        spec = synthetic_scene(n, rng)
        rows.append(time_scene(spec, encoders, sample_queries(spec, queries, rng), config))
    if building:
        rng = np.random.default_rng(seed)
        spec = synthetic_scene(building, rng, floors=floors)
        rows.append(time_scene(spec, encoders, sample_queries(spec, queries, rng), config))
    from ovsg.evaluation.parse_eval import REAL_BENCHMARK, load_benchmark, load_real_benchmark
    from ovsg.evaluation.srp_eval import time_srp_batch
    from ovsg.parsing import time_offline_parse

    try:
        srp = time_srp_batch(SRP_BATCH)
    except FileNotFoundError as err:
        log.warning("skipping the SRP timing: %s", err)
        srp = None
    return {
        "encoder_load_s": round(load_s, 2),
        "method": method,
        "seed": seed,
        "rows": rows,
        "offline_parse": time_offline_parse([case.query for case in load_benchmark()]),
        # the human descriptions of the real benchmark's dev file (1-4 sentences each; never the held-out file)
        "offline_parse_real": time_offline_parse([case.query for case in load_real_benchmark(REAL_BENCHMARK[:1])]),
        "srp_batch": srp,
    }
