# CLIP text tower (open_clip). No CLIP weights ship with ovsg: pretrained is required.
name: clip
model: ViT-B-32
# required: a local checkpoint file, e.g. encoder.pretrained=/models/ViT-B-32.pt
pretrained: ???
# optional open_clip model-config JSON for an architecture open_clip does not ship
model_config: ""
