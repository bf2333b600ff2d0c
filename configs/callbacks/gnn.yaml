# Resumable .ckpt files stay in the Hydra run folder; the export is separate (train/gnn.py).
model_checkpoint:
  _target_: lightning.pytorch.callbacks.ModelCheckpoint
  dirpath: ${paths.output_dir}/checkpoints
  filename: "epoch_{epoch:02d}"
  monitor: val/whole/top1
  mode: max
  save_last: true
  auto_insert_metric_name: false
progress_bar:
  _target_: lightning.pytorch.callbacks.TQDMProgressBar
  refresh_rate: 25
