# @package _global_
# The default SRP (what `python train/srp.py` trains): MiniLM phrase features, preset srp_base, phrase table v2, furniture-true labels.
# python train/srp.py experiment=srp_base_v2
name: srp_base_v2
tags: [srp, minilm]
seed: 0
# the furniture-true labels (under a table's top, on a shelf, against, pushed in under an edge) are
# harder to learn than the classic ones: 7 epochs on 360k pairs (5 on 300k gave 97.88% held-out)
trainer:
  max_epochs: 7
  # 4,900 steps took 12 min at a load average of ~10 on the shared 2 cores: let the schedule finish
  max_time: "00:00:30:00"
data:
  n_train: 360000
