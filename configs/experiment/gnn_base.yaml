# @package _global_
# The default GNN scorer (what `python train/gnn.py` trains): preset gnn_base, rules spatial scorer.
# python train/gnn.py experiment=gnn_base
name: gnn_base
tags: [gnn, rules]
seed: 0
trainer:
  max_epochs: 20
  log_every_n_steps: 10
