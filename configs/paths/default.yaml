# The repository root: train/run.py sets OVSG_REPO_ROOT; "." when composing from the root without it.
root_dir: ${oc.env:OVSG_REPO_ROOT,.}
# exports: <checkpoint_dir>/<task>/<name>.safetensors (+ <name>.json)
checkpoint_dir: ${paths.root_dir}/checkpoints
# Hydra run folders (gitignored)
log_dir: ${paths.root_dir}/outputs
output_dir: ${hydra:runtime.output_dir}
