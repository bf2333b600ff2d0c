# @package _global_
# The default GNN scorer (what `python train/gnn.py` trains): preset gnn_base, SRP edge distances (the engine's default).
# python train/gnn.py experiment=gnn_base
name: gnn_base
tags: [gnn, srp]
seed: 0
trainer:
  max_epochs: 20
  log_every_n_steps: 10
