# @package _global_
# The default SRP (what `python train/srp.py` trains): MiniLM phrase features, preset srp_base.
# python train/srp.py experiment=srp_base
name: srp_base
tags: [srp, minilm]
seed: 0
