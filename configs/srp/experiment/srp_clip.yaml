# @package _global_
# The SRP on CLIP text features (512-d for ViT-B-32). Needs a local CLIP checkpoint:
# python train/srp.py experiment=srp_clip encoder.pretrained=/path/to/ViT-B-32.pt
defaults:
  - override /encoder: clip
name: srp_clip
tags: [srp, clip]
seed: 0
