# @package _global_
# A few batches per epoch, two epochs (python train/gnn.py debug=limit).
defaults:
  - default
trainer:
  max_epochs: 2
  limit_train_batches: 4
  limit_val_batches: 1
