"""Training batches that split across DDP processes: each step, every process takes an equal share of one batch.

Why: under DDP each process steps on its own batch and the gradients are averaged. Splitting every
batch of the one-process order evenly makes N processes take exactly the steps one process takes
(the same examples per step, the same order and learning-rate schedule), so ``data.batch_size``
stays the effective batch whatever the number of devices, and ``trainer=ddp`` trains the model
``trainer=cpu`` trains, up to the order of floating-point sums. Lightning's own
``DistributedSampler`` would give each process ``batch_size`` examples of a slice of another
permutation: the effective batch and the order would change with the device count. So
``configs/trainer/ddp.yaml`` sets ``use_distributed_sampler: false`` and the data modules use this.
Validation is not split: every process validates the whole (small) set on the same weights.
"""

from __future__ import annotations

from collections.abc import Iterator, Sized
from typing import Any

from torch.utils.data import BatchSampler, Sampler


class ShardedBatchSampler(Sampler[list[int]]):
    """This process's share (``rank`` of ``world_size``) of every batch of ``order``.

    With more than one process, a last partial batch that does not split evenly is dropped (a share
    of another size would weigh its examples differently in the averaged gradient).
    """

    def __init__(
        self, order: Sampler[int], batch_size: int, drop_last: bool, world_size: int = 1, rank: int = 0
    ) -> None:
        if batch_size % world_size:
            raise ValueError(
                f"data.batch_size={batch_size} does not split over {world_size} processes: "
                f"use a multiple of {world_size} (it is the effective batch, shared by the processes)"
            )
        super().__init__()
        self.batches = BatchSampler(order, batch_size, drop_last)
        self.world_size = world_size
        self.rank = rank

    def __iter__(self) -> Iterator[list[int]]:
        for batch in self.batches:
            if len(batch) % self.world_size == 0:
                yield batch[self.rank :: self.world_size]

    def __len__(self) -> int:
        assert isinstance(self.batches.sampler, Sized)
        full, rest = divmod(len(self.batches.sampler), self.batches.batch_size)
        return full + int(bool(rest) and not self.batches.drop_last and rest % self.world_size == 0)


def process_share(trainer: Any) -> dict[str, int]:
    """``world_size`` and ``rank`` of the process fitting the data (one process without a trainer)."""
    if trainer is None:
        return {"world_size": 1, "rank": 0}
    return {"world_size": int(trainer.world_size), "rank": int(trainer.global_rank)}
