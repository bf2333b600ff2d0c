# @package _global_
# The default SRP (what `python train/srp.py` trains): MiniLM phrase features, preset srp_base, phrase table v2, furniture-true labels.
# python train/srp.py experiment=srp_base_v2
name: srp_base_v2
tags: [srp, minilm]
seed: 0
