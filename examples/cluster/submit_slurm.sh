#!/bin/bash
# Submits the shards, then the merge, which starts once every shard has succeeded.
set -euo pipefail
job=$(sbatch --parsable "$(dirname "$0")/bench_array.sbatch")
sbatch --parsable --dependency=afterok:"$job" --wrap 'faultnav bench-merge shards/* --out bench'
