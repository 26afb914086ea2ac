#!/bin/bash
# SHARDS shards with GNU parallel on this machine (add -S host1,host2 to spread them over ssh),
# then the merge. Re-running it resumes: finished units are kept.
set -euo pipefail
shards=${SHARDS:-8}
parallel -j "${JOBS:-$shards}" faultnav bench maps/paper.yaml --faults "${FAULTS:-all}" --runs "${RUNS:-50}" \
  --time "${TIME:-10}" \
  --planners "${PLANNERS:-fuzzy,RRTConnect,RRTstar,PRMstar,BITstar,KPIECE1,cRRT,cKPIECE1,cSST,cEST,cPDST}" \
  --shard {}/"$shards" --out shards/{} --resume --quiet ::: $(seq "$shards")
faultnav bench-merge shards/* --out bench
