# SRPLitModule around ovsg's SRPModel. The architecture is the preset JSON
# (ovsg/model_configs/<preset>.json); a non-null field below overrides it (sweep: model.hidden=64,128).
_target_: train.srp_module.SRPLitModule
preset: srp_base
hidden: null
pose_layers: null
text_layers: null
head_hidden: null
head_layers: null
dropout: null
pose_scale: null
margin_outputs: null
# sentences each phrase is set in before encoding, each with one {phrase} (the preset: four)
phrase_templates: null
# auxiliary regression of the base relations' margins (metres, clipped), added to the BCE
margin_weight: 0.5
margin_clip: 1.0
# AdamW with linear warm-up and cosine decay
lr: 0.005
weight_decay: 0.01
warmup: 0.03
min_lr_ratio: 0.02
