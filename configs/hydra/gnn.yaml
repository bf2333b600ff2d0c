# Run folders under outputs/ (gitignored); one subfolder per job of a multirun.
run:
  dir: ${paths.log_dir}/gnn/${name}/runs/${now:%Y-%m-%d}_${now:%H-%M-%S}
sweep:
  dir: ${paths.log_dir}/gnn/${name}/multiruns/${now:%Y-%m-%d}_${now:%H-%M-%S}
  subdir: ${hydra.job.num}
job:
  chdir: false
