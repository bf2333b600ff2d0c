# Resumable .ckpt files stay in the Hydra run folder; the export (<name>.safetensors + card) is separate.
# `monitor` is the task's (configs/<task>/train.yaml).
model_checkpoint:
  _target_: lightning.pytorch.callbacks.ModelCheckpoint
  dirpath: ${paths.output_dir}/checkpoints
  filename: "epoch_{epoch:02d}"
  monitor: ${monitor}
  mode: max
  save_last: true
  auto_insert_metric_name: false
progress_bar:
  _target_: lightning.pytorch.callbacks.TQDMProgressBar
  refresh_rate: 25
