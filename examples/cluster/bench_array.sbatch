#!/bin/bash
#SBATCH --array=1-16 --cpus-per-task=1 --time=02:00:00
# One bench shard per array task; a requeued (preempted) task keeps the units it had finished.
# The sweep: FAULTS, RUNS, TIME and PLANNERS from the environment (sbatch exports it).
faultnav bench maps/paper.yaml --faults "${FAULTS:-all}" --runs "${RUNS:-50}" --time "${TIME:-10}" \
  --planners "${PLANNERS:-fuzzy,RRTConnect,RRTstar,PRMstar,BITstar,KPIECE1,cRRT,cKPIECE1,cSST,cEST,cPDST}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --out "shards/${SLURM_ARRAY_TASK_ID}" --resume
