# @package _global_
# fast_dev_run: one training and one validation batch end to end (python train/gnn.py debug=fdr).
defaults:
  - default
trainer:
  fast_dev_run: true
