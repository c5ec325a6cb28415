# Snakemake 7.21 profile for a Slurm cluster (its built-in `--slurm` executor: one sbatch job
# per rule and trial). Use from a login node, in the folder that holds the data:
#   snakemake -s /path/to/mvtrack/workflow/Snakefile --profile /path/to/mvtrack/workflow/profiles/slurm \
#     --config data_root=data mvtrack=/path/to/mvtrack model=yolov8m.onnx
# Edit the partitions, the account and the limits below for your cluster.
slurm: true
jobs: 100                 # jobs queued at once
latency-wait: 60          # seconds to wait for outputs to show up on a shared file system
keep-going: true          # one failing trial never stops the others
rerun-incomplete: true    # a job killed by the scheduler is rerun (detect resumes its checkpoint)
printshellcmds: true
default-resources:        # CPU jobs: calibrate, track, plot, evaluate, summary
  - slurm_partition=cpu
  # - slurm_account=my_account   # where the cluster requires one
  - runtime=30            # minutes
  - mem_mb=4000
set-resources:            # detection on the GPU partition, one GPU per job
  - detect:slurm_partition=gpu
  - detect:slurm_extra=--gres=gpu:1
  - detect:runtime=720
  - detect:mem_mb=16000
set-threads:
  - detect=8
