# CPU training, deterministic; sized for <= 15 minutes on 2 cores including data and encoder.
_target_: lightning.pytorch.trainer.Trainer
default_root_dir: ${paths.output_dir}
accelerator: cpu
devices: 1
max_epochs: 5
# safety net on a busy machine: stop fitting after 11 minutes (the schedule assumes max_epochs)
max_time: "00:00:11:00"
deterministic: true
gradient_clip_val: 1.0
log_every_n_steps: 25
num_sanity_val_steps: 0
check_val_every_n_epoch: 1
enable_model_summary: true
