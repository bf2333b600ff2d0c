# @package _global_
# Train the learned graph scorer: `python train/gnn.py` runs exactly experiment gnn_base.
# Groups compose as in lightning-hydra-template; an experiment overrides only what differs. This folder
# holds the GNN's own groups (data, model, experiment, debug); trainer, paths, logger, callbacks and hydra
# are shared by every task and live in configs/ (the search path below).
defaults:
  - _self_
  - data: match_tables
  - model: gnn
  - callbacks: default
  - logger: wandb
  - trainer: cpu
  - paths: default
  - hydra: default
  - experiment: gnn_base
  # machine-specific overrides (configs/local/ is gitignored)
  - optional local: default
  # debugging: debug=fdr (one batch end to end), debug=limit
  - debug: null

hydra:
  searchpath:
    - file://${oc.env:OVSG_REPO_ROOT,.}/configs

# the task: configs/gnn/, outputs/gnn/, checkpoints/gnn/
task: gnn
# experiment name: the export goes to checkpoints/gnn/<name>.safetensors (+ <name>.json)
name: gnn_base
tags: [gnn]
# never null: data, initialisation and batch order all follow from it
seed: 0
# torch intra-op threads (the model is tiny: one thread)
threads: 1
# write <name>.safetensors + its <name>.json card to export_path at the end
export: true
export_path: ${paths.checkpoint_dir}/${task}/${name}.safetensors
# what the resumable .ckpt callback keeps the best of, and what a Hydra sweeper maximises
monitor: val/whole/top1
optimized_metric: val/whole/top1
# AdamW with linear warm-up (share of the steps) and cosine decay to min_lr_ratio * lr (train/optim.py)
optim:
  lr: 0.003
  weight_decay: 0.05
  warmup: 0.05
  min_lr_ratio: 0.05
