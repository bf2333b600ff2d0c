# Run folders under outputs/<task>/ (gitignored); one subfolder per job of a multirun.
run:
  dir: ${paths.log_dir}/${task}/${name}/runs/${now:%Y-%m-%d}_${now:%H-%M-%S}
sweep:
  dir: ${paths.log_dir}/${task}/${name}/multiruns/${now:%Y-%m-%d}_${now:%H-%M-%S}
  subdir: ${hydra.job.num}
job:
  name: ${task}
  chdir: false
