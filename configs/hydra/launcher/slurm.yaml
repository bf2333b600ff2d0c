# Sweeps on a SLURM cluster (hydra-submitit-launcher: pip install -c constraints.txt -e '.[train,cluster]'),
# one SLURM job per point of the sweep, submitted from the login node:
#   python train/srp.py -m hydra/launcher=slurm hydra.launcher.partition=<partition> seed=0,1,2
# With trainer=ddp a job runs trainer.devices tasks on its node and Lightning takes its ranks from SLURM
# (no second launch); on GPUs give the node as many:
#   python train/srp.py -m hydra/launcher=slurm trainer=ddp trainer.accelerator=gpu trainer.devices=4 \
#     hydra.launcher.gpus_per_node=4 seed=0,1
# Every field of the plugin's submitit_slurm config can be set the same way (account, qos, setup, ...).
defaults:
  - submitit_slurm
# minutes before SLURM stops a job (the default SRP run takes about 15 on 2 CPU cores)
timeout_min: 60
# one task per device: Lightning's SLURM environment expects ntasks-per-node == trainer.devices
tasks_per_node: ${trainer.devices}
# each task's torch threads are the run's `threads`; a core more for the data and the encoder
cpus_per_task: 2
mem_gb: 16
# null: the cluster's default partition
partition: null
