# The SRP's architecture: a preset (ovsg/model_configs/<preset>.json) and only the fields that differ from it.
# The other keys are the fields of the preset's config dataclass (ovsg.models.srp.SRPConfig), registered from
# it by train/run.py; null = the preset's value. So model.hidden=64 overrides one field and a misspelt
# field fails at compose time. text_dim follows the text encoder.
defaults:
  - srp_fields
  - _self_
preset: srp_base
