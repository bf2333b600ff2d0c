# Weights & Biases, offline by default (runs land in <run folder>/wandb; `wandb sync` uploads them).
# To log online: logger.wandb.offline=false (after `wandb login`).
wandb:
  _target_: lightning.pytorch.loggers.wandb.WandbLogger
  project: ovsg-${task}
  name: ${name}
  save_dir: ${paths.output_dir}
  offline: true
  log_model: false
  tags: ${tags}
