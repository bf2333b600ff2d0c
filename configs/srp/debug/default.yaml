# @package _global_
# Shared by the SRP's debug configs: tiny data, no logger, a short evaluation, and the export goes
# inside the run folder so a debug run never touches checkpoints/. No word-drop or filler variants of the
# phrases: encoding ~1,100 variants in five templates was most of a debug run (tests/data_synth checks them).
logger: null
callbacks:
  model_checkpoint: null
data:
  n_train: 2048
  n_val: 512
  augment:
    max_drops: 0
    fillers: false
eval:
  limit: 512
export_path: ${paths.output_dir}/${name}.safetensors
trainer:
  max_epochs: 1
