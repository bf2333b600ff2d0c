# Synthetic pose pairs (data_synth.pose_pairs), generated up front, labelled by ovsg.spatial.rules.
_target_: train.srp_data.SRPDataModule
_convert_: all
n_train: 300000
n_val: 8000
batch_size: 512
val_batch_size: 1024
# folder holding scannet/; null = $OVSG_DATA_ROOT or ../shared/data
data_root: null
# scannet (ScanNet TRAIN-scene statistics) or builtin (a small hand table, tests only)
box_stats: scannet
phrase_table: srp_phrases_v2
# excluded from word-drop variants, so that no held-out phrasing is ever trained on
heldout_table: srp_phrases_heldout_v1
# fields of data_synth.pose_pairs.PosePairConfig
generator:
  constructed: 0.6
  real: 0.25
  random: 0.15
  frame_world: 0.4
  frame_anchor: 0.3
  frame_viewer: 0.3
  vertical_weight: 2.0
  near_weight: 0.35
  hard_negative_rate: 0.35
  degenerate_rate: 0.03
# fields of data_synth.phrases.AugmentConfig (random word drop, feature noise)
augment:
  word_drop: 0.4
  noise_std: 0.03
  fillers: true
  mix: 0.3
  max_drops: 2
  per_combination: 1
encoder: ${encoder}
seed: ${seed}
