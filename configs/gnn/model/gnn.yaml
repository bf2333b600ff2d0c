# The GNN scorer's architecture: a preset (ovsg/model_configs/<preset>.json) and only the fields that differ.
# The other keys are the fields of the preset's config dataclass (ovsg.models.gnn.GNNScorerConfig), registered
# from it by train/run.py; null = the preset's value (model.hidden=32; ablation: model.drop_inputs=[edge_dist]).
defaults:
  - gnn_fields
  - _self_
preset: gnn_base
