# Dask workers for the evolve node on a PBS (Torque / PBS Pro) cluster (dask-jobqueue); see docs/cluster.md.
# One batch job = `cores` worker processes of one thread each (an episode uses one core).
cluster: pbs
cores: 32               # per job: worker processes
memory: 64GB            # per job
walltime: "12:00:00"
queue: compute          # qsub -q
jobs: 16                # jobs to submit: 16 x 32 = 512 workers
account: ""             # qsub -A, if your site needs one
log_directory: logs/dask-jobs
shared_temp_directory: ""   # evolve -p cluster:=FILE: where the jobs read the run's temporary TLS credentials (shared filesystem); "" = where evolve runs
job_script_prologue:    # run before the worker starts: the same checkout, venv and workspace
  - cd $HOME/ppdw
  - source .venv/bin/activate
  - source ros_ws/install/setup.bash
