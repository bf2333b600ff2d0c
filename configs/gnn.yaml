# @package _global_
# Train the learned graph scorer: `python train/gnn.py` runs exactly experiment gnn_base.
# Groups compose as in lightning-hydra-template; an experiment overrides only what differs.
defaults:
  - _self_
  - data: gnn
  - model: gnn
  - callbacks: gnn
  - logger: wandb_gnn
  - trainer: cpu
  - paths: default
  - hydra: gnn
  - experiment: gnn_base
  # machine-specific overrides (configs/local/ is gitignored)
  - optional local: default
  # debugging: debug=gnn_fdr (one batch end to end), debug=gnn_limit
  - debug: null

# experiment name: the export goes to checkpoints/gnn/<name>.safetensors (+ <name>.json)
name: gnn_base
tags: [gnn]
# never null: data, initialisation and batch order all follow from it
seed: 0
# torch intra-op threads (the model is tiny: one thread)
threads: 1
# write <name>.safetensors + its <name>.json card to export_path at the end
export: true
export_path: ${paths.checkpoint_dir}/gnn/${name}.safetensors
# what a Hydra sweeper maximises (train/gnn.py's main returns it)
optimized_metric: val/whole/top1
