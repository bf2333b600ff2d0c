# @package _global_
# The default GNN scorer (what `python train/gnn.py` trains): preset gnn_base, SRP edge distances (the engine's default).
# python train/gnn.py experiment=gnn_base
name: gnn_base
tags: [gnn, srp]
seed: 0
trainer:
  max_epochs: 20
  # fitting took 3 min on an idle machine; at load ~14 on the shared 2 cores the 11-min safety net could cut it
  max_time: "00:00:30:00"
  log_every_n_steps: 10
