# @package _global_
# Shared by the GNN's debug configs: tiny data (a few train-split buildings), no logger, and the
# export goes inside the run folder so a debug run never touches checkpoints/.
logger: null
callbacks:
  model_checkpoint: null
data:
  buildings: 2
  val_buildings: 1
  queries_per_building: 4
export_path: ${paths.output_dir}/${name}.safetensors
trainer:
  max_epochs: 1
