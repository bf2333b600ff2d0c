"""Benchmark shards (a scene, a building) over worker processes, with the numbers of one process.

``map_shards`` runs a worker, built once per process, on each shard and yields the results in
shard order. With ``workers > 1`` the processes are spawned (no fork of a process holding torch
threads) and the factory and shards travel by pickling, so they are top-level callables and data.

Why the numbers match one process: a text encoder's cached vector keeps the last bits of the
batch it was first encoded in, so a shard's scores would depend on which shards its process saw
before. A worker takes an ``EncoderCheckpoint`` once it is loaded and restores it before every
shard, so each shard starts from the same caches in every process and every worker count.
"""

from __future__ import annotations

import logging
import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

from ovsg.encoders.encoder_set import EncoderSet

log = logging.getLogger(__name__)

S = TypeVar("S")
R = TypeVar("R")

#: The worker of this process (``_start``), called on each shard (``_call``).
_WORKER: Callable[[Any], Any] | None = None


def one_thread() -> None:
    """One torch thread per process: N workers use N cores, and a query's few words encode faster
    single-threaded (on a loaded 2-core machine, 2 threads took 0.6 s per string against 27 ms)."""
    try:
        import torch
    except ImportError:
        return
    torch.set_num_threads(1)


class EncoderCheckpoint:
    """The caches of an encoder set at one moment; ``restore`` forgets every string encoded since."""

    def __init__(self, encoders: EncoderSet, clear: bool = False) -> None:
        """``clear``: empty the caches first, so the checkpoint is the same in a fresh process and in one
        that has encoded before (the single-worker run, a test session)."""
        unique = {id(e): e for e in (encoders.object, encoders.name, encoders.words)}.values()
        if clear:
            for encoder in unique:
                encoder.forget_since(0)
        self._marks = [(encoder, encoder.cache_mark()) for encoder in unique]

    def restore(self) -> None:
        for encoder, mark in self._marks:
            encoder.forget_since(mark)


def check_workers(workers: int) -> int:
    """``--workers`` as given, or a ValueError saying what is allowed."""
    if workers < 1:
        raise ValueError(f"--workers must be >= 1, got {workers}")
    return workers


def map_shards(factory: Callable[[], Callable[[S], R]], shards: Sequence[S], workers: int = 1) -> Iterator[R]:
    """``factory()(shard)`` for every shard, in shard order; the worker is built once per process.

    ``workers == 1`` runs in this process; more spawn that many processes (at most one per shard).
    """
    check_workers(workers)
    if workers == 1 or len(shards) <= 1:
        worker = factory()
        yield from (worker(shard) for shard in shards)
        return
    n = min(workers, len(shards))
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=n, mp_context=context, initializer=_start, initargs=(factory,)) as pool:
        yield from pool.map(_call, shards)  # in shard order, whichever finishes first


def _start(factory: Callable[[], Callable[[Any], Any]]) -> None:
    global _WORKER
    _WORKER = factory()


def _call(shard: Any) -> Any:
    assert _WORKER is not None, "worker process not started"
    return _WORKER(shard)
