# @package _global_
# Shared by the debug configs: tiny data, no logger, a short evaluation, and the export goes
# inside the run folder so a debug run never touches checkpoints/.
logger: null
callbacks:
  model_checkpoint: null
data:
  n_train: 2048
  n_val: 512
eval:
  limit: 512
export_path: ${paths.output_dir}/${name}.safetensors
trainer:
  max_epochs: 1
