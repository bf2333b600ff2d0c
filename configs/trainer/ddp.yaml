# Distributed data parallel over `devices` processes (Lightning's DDP): python train/srp.py trainer=ddp
# runs 2 CPU processes (gloo); on GPUs: trainer=ddp trainer.accelerator=gpu trainer.devices=4 (NCCL).
# data.batch_size stays the effective batch: each step every process takes an equal share of one batch
# (train/batches.py), so N processes make the steps one process makes and the schedule is unchanged.
defaults:
  - cpu
  - _self_
strategy: ddp
devices: 2
# the data modules split their own batches; Lightning's DistributedSampler would draw other ones
use_distributed_sampler: false
