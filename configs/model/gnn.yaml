# GNNScorerLitModule around ovsg's GNNScorerModel. The architecture is the preset JSON
# (ovsg/model_configs/<preset>.json); a non-null field below overrides it (sweep: model.hidden=32,64).
_target_: train.gnn_module.GNNScorerLitModule
preset: gnn_base
hidden: null
layers: null
rounds: null
dropout: null
# ablation: inputs zeroed, any of node_dist, edge_dist, target_dist, prior
drop_inputs: null
# AdamW with linear warm-up and cosine decay
lr: 0.003
weight_decay: 0.05
warmup: 0.05
min_lr_ratio: 0.05
