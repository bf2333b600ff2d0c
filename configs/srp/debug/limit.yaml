# @package _global_
# A few batches per epoch, two epochs (python train/srp.py debug=limit).
defaults:
  - default
trainer:
  max_epochs: 2
  limit_train_batches: 10
  limit_val_batches: 2
