# The repository root: train/srp.py sets OVSG_REPO_ROOT; "." when composing from the root.
root_dir: ${oc.env:OVSG_REPO_ROOT,.}
# exports: <checkpoint_dir>/srp/<name>.safetensors (+ <name>.json)
checkpoint_dir: ${paths.root_dir}/checkpoints
# Hydra run folders (gitignored)
log_dir: ${paths.root_dir}/outputs
output_dir: ${hydra:runtime.output_dir}
