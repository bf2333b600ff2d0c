"""``ovsg bench --serve``: latency and throughput of ``ovsg serve`` over HTTP, with 1, 4 and 16 clients.

The server runs in a child process (as a robot stack would run it) with the largest ScanNet scan;
clients are threads of this process on keep-alive connections (``http.client``, so the client's
own cost stays small) that send the rule-drawn queries of ``ovsg bench`` as DSL to ``POST /ground``.
Latency is a request's round trip; throughput is answered requests over wall time.
"""

from __future__ import annotations

import http.client
import json
import os
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.benchmarks.synthetic import sample_queries
from ovsg.query.dsl import format_dsl
from ovsg.scenes import ScanNetScenes
from ovsg.serve.process import ServerProcess

#: Requests each client sends per measurement (after every query has been asked once to warm up).
REQUESTS_PER_CLIENT = 100


def run_serve_benchmark(
    clients: list[int], queries: int = 50, seed: int = 0, data_root: str | Path | None = None
) -> dict[str, Any]:
    """p50 / p95 latency (ms) and queries per second for each number of concurrent clients."""
    if not clients or min(clients) < 1:
        raise ValueError(f"--clients must be positive integers, got {clients}")
    scans = ScanNetScenes(data_root)
    scene_id = max(scans.scene_ids(), key=scans.num_objects)
    spec = scans.load(scene_id)
    texts = [format_dsl(q) for q in sample_queries(spec, queries, np.random.default_rng(seed))]
    scene = f"scannet:{scene_id}"
    args = [scene] + ([] if data_root is None else ["--data-root", str(data_root)])
    server = ServerProcess(args, extra_env={"OMP_NUM_THREADS": "1"}).start()
    try:
        bodies = [json.dumps({"scene": scene, "query": t}).encode() for t in texts]
        _client(server.port, bodies)  # warm-up: every query string is encoded once
        load_before = os.getloadavg()[0]
        rows = [_measure(server.port, bodies, n) for n in clients]
    finally:
        server.stop()
    return {
        "scene": scene,
        "objects": sum(1 for n in spec.nodes if n.type == "object"),
        "queries": len(texts),
        "requests_per_client": REQUESTS_PER_CLIENT,
        "load_average_1min": [round(load_before, 2), round(os.getloadavg()[0], 2)],
        "cpus": os.cpu_count(),
        "rows": rows,
    }


def _measure(port: int, bodies: list[bytes], clients: int) -> dict[str, Any]:
    work = [[bodies[(c + i) % len(bodies)] for i in range(REQUESTS_PER_CLIENT)] for c in range(clients)]
    start = time.perf_counter()
    with ThreadPoolExecutor(clients) as pool:
        latencies = [t for batch in pool.map(lambda w: _client(port, w), work) for t in batch]
    wall = time.perf_counter() - start
    return {
        "clients": clients,
        "requests": len(latencies),
        "p50_ms": round(float(np.percentile(latencies, 50)), 2),
        "p95_ms": round(float(np.percentile(latencies, 95)), 2),
        "queries_per_s": round(len(latencies) / wall, 1),
    }


def _client(port: int, bodies: list[bytes]) -> list[float]:
    """Send each body on one keep-alive connection; each round trip in ms."""
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    times = []
    try:
        for body in bodies:
            t0 = time.perf_counter()
            connection.request("POST", "/ground", body, {"Content-Type": "application/json"})
            response = connection.getresponse()
            payload = response.read()
            times.append((time.perf_counter() - t0) * 1e3)
            if response.status != 200:
                raise RuntimeError(f"POST /ground answered {response.status}: {payload[:300]!r}")
    finally:
        connection.close()
    return times
