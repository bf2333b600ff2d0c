# @package _global_
# Train the Spatial Relationship Predictor: `python train/srp.py` runs experiment srp_base_v2 (the default below).
# Groups compose as in lightning-hydra-template; an experiment overrides only what differs. This folder
# holds the SRP's own groups (data, model, encoder, experiment, debug); trainer, paths, logger, callbacks
# and hydra are shared by every task and live in configs/ (the search path below).
defaults:
  - _self_
  - data: pose_pairs
  - model: srp
  - encoder: minilm
  - callbacks: default
  - logger: wandb
  - trainer: cpu
  - paths: default
  - hydra: default
  - experiment: srp_base_v2
  # machine-specific overrides (configs/local/ is gitignored)
  - optional local: default
  # debugging: debug=fdr (one batch end to end), debug=limit
  - debug: null

hydra:
  searchpath:
    - file://${oc.env:OVSG_REPO_ROOT,.}/configs

# the task: configs/srp/, outputs/srp/, checkpoints/srp/
task: srp
# experiment name: the export goes to checkpoints/srp/<name>.safetensors (+ <name>.json)
name: srp_base_v2
tags: [srp]
# never null: data, augmentation, initialisation and batch order all follow from it
seed: 0
# torch intra-op threads: the model's matrices are small, and on a shared 2-core machine one thread
# was faster than two (measured 52 vs 80 ms a step); threads=2 uses both cores
threads: 1
# write <name>.safetensors + its <name>.json card to export_path at the end
export: true
export_path: ${paths.checkpoint_dir}/${task}/${name}.safetensors
# what the resumable .ckpt callback keeps the best of
monitor: val/acc
# what a Hydra sweeper maximises (train/srp.py's main returns it)
optimized_metric: heldout/acc
# AdamW with linear warm-up (share of the steps) and cosine decay to min_lr_ratio * lr (train/optim.py)
optim:
  lr: 0.005
  weight_decay: 0.01
  warmup: 0.03
  min_lr_ratio: 0.02
# auxiliary regression of the base relations' margins (metres, clipped), added to the BCE (train/srp_module.py)
loss:
  margin_weight: 0.5
  margin_clip: 1.0
eval:
  # held-out evaluation pairs; null = the packaged ovsg/data/srp_eval_v2
  pairs: null
  # evaluate only the first N pairs (debug configs); null = all
  limit: null
