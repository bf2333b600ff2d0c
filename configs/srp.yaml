# @package _global_
# Train the Spatial Relationship Predictor: `python train/srp.py` runs exactly experiment srp_base.
# Groups compose as in lightning-hydra-template; an experiment overrides only what differs.
defaults:
  - _self_
  - data: srp
  - model: srp
  - encoder: minilm
  - callbacks: default
  - logger: wandb
  - trainer: cpu
  - paths: default
  - hydra: default
  - experiment: null
  # machine-specific overrides (configs/local/ is gitignored)
  - optional local: default
  # debugging: debug=fdr (one batch end to end)
  - debug: null

# experiment name: the export goes to checkpoints/srp/<name>.safetensors (+ <name>.json)
name: srp_base
tags: [srp]
# never null: data, augmentation, initialisation and batch order all follow from it
seed: 0
# torch intra-op threads: the model's matrices are small, and on a shared 2-core machine one thread
# was faster than two (measured 52 vs 80 ms a step); threads=2 uses both cores
threads: 1
# write <name>.safetensors + its <name>.json card to export_path at the end
export: true
export_path: ${paths.checkpoint_dir}/srp/${name}.safetensors
# what a Hydra sweeper maximises (train/srp.py's main returns it)
optimized_metric: heldout/acc
eval:
  # held-out evaluation pairs; null = the packaged ovsg/data/srp_eval_v1
  pairs: null
  # evaluate only the first N pairs (debug configs); null = all
  limit: null
