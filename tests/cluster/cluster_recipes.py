#!/usr/bin/env python3
"""The cluster recipes of docs/benchmarks.md, run for real with a small sweep, against one unsharded run.

    cluster_recipes.py slurm|parallel|resume BIN_DIR SOURCE_DIR

slurm:    a throw-away one-node Slurm cluster (scripts/slurm-local.sh), the job array and its
          dependent merge from examples/cluster/ exactly as docs/benchmarks.md shows them;
parallel: examples/cluster/bench_parallel.sh (GNU parallel);
resume:   a bench killed part-way (the whole process group, SIGKILL), then re-run with --resume.
Each compares the merged or resumed result with an unsharded, uninterrupted run of the same sweep:
the same unit files, seeds and runs, and the same solved counts and fuzzy results. Exit 77
(skipped) when the machine cannot run the recipe, with the reason on stdout.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SKIP = 77
# Small, and deterministic where compared: the fuzzy planner is, RRTConnect always solves the
# paper map well within its second; cSST makes units slow enough to be killed part-way.
SWEEP = {"FAULTS": "none,24", "RUNS": "2", "TIME": "1", "PLANNERS": "fuzzy,RRTConnect"}
EXACT_PLANNERS = ("fuzzy",)
SOLVED_PLANNERS = ("fuzzy", "RRTConnect")


def fail(message: str) -> None:
    print(f"FAIL: {message}")
    sys.exit(1)


def bench_args(sweep: dict) -> list:
    return ["bench", "maps/paper.yaml", "--faults", sweep["FAULTS"], "--runs", sweep["RUNS"], "--time",
            sweep["TIME"], "--planners", sweep["PLANNERS"], "--quiet"]


def units(directory: Path) -> dict:
    """unit file name -> (seed, planner -> run count)."""
    out = {}
    for f in sorted((directory / "units").glob("*.json")):
        j = json.loads(f.read_text())
        out[f.name] = (j["seed"], {p["planner"]: len(p["runs"]) for p in j["planners"]})
    return out


def compare(reference: Path, result: Path) -> None:
    ref_units, got_units = units(reference), units(result)
    if ref_units != got_units:
        fail(f"units differ:\n  unsharded {ref_units}\n  result    {got_units}")
    ref = json.loads((reference / "summary.json").read_text())
    got = json.loads((result / "summary.json").read_text())
    key = lambda r: (r["experiment"], r["planner"])  # noqa: E731
    ref_rows, got_rows = {key(r): r for r in ref}, {key(r): r for r in got}
    if set(ref_rows) != set(got_rows):
        fail(f"summary rows differ: {sorted(ref_rows)} vs {sorted(got_rows)}")
    for k, r in ref_rows.items():
        g = got_rows[k]
        fields = ["runs"]
        if k[1] in SOLVED_PLANNERS:
            fields.append("solved")
        if k[1] in EXACT_PLANNERS:
            fields += ["median_path_length_m", "median_min_clearance_m", "collisions"]
        for field in fields:
            if r[field] != g[field]:
                fail(f"{k} {field}: unsharded {r[field]}, result {g[field]}")
    print(f"equal: {len(got_units)} units, {len(got_rows)} summary rows")


def workdir(source: Path) -> Path:
    work = Path(tempfile.mkdtemp(prefix="faultnav-cluster-"))
    for name in ("maps", "meshes", "robot"):
        (work / name).symlink_to(source / name)
    return work


def run(cmd, env, cwd, timeout=600):
    p = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        fail(f"{' '.join(map(str, cmd))} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p


def slurm(work: Path, env: dict, source: Path) -> Path:
    cluster = work / "cluster"
    start = subprocess.run(["bash", source / "scripts/slurm-local.sh", "start", cluster], capture_output=True,
                           text=True)
    if start.returncode == SKIP:
        print(start.stdout.strip())
        sys.exit(SKIP)
    if start.returncode != 0:
        fail(f"slurm-local.sh start:\n{start.stdout}\n{start.stderr}")
    try:
        env = dict(env, SLURM_CONF=str(cluster / "slurm.conf"), SBATCH_ARRAY_INX="1-4")
        shutil.copy(source / "examples/cluster/bench_array.sbatch", work)
        shutil.copy(source / "examples/cluster/submit_slurm.sh", work)
        merge_job = run(["bash", "submit_slurm.sh"], env, work).stdout.split()[-1]
        deadline = time.monotonic() + 600
        while time.monotonic() < deadline:
            queue = run(["squeue", "-h", "-o", "%i %T"], env, work).stdout.strip()
            if not queue:
                break
            time.sleep(1)
        else:
            fail(f"the jobs did not finish within 600 s: {queue}")
        if not (work / "bench" / "summary.json").exists():
            logs = "".join(f"--- {f.name}\n{f.read_text()}" for f in sorted(work.glob("slurm-*.out")))
            fail(f"merge job {merge_job} wrote no bench/summary.json; job logs:\n{logs}")
        for log in work.glob("slurm-*.out"):
            if "\r" in log.read_text():
                fail(f"{log.name} holds carriage returns")
        return work / "bench", SWEEP
    finally:
        subprocess.run(["bash", source / "scripts/slurm-local.sh", "stop", cluster])


def parallel(work: Path, env: dict, source: Path) -> Path:
    if shutil.which("parallel") is None:
        print("skipped: GNU parallel not found (Debian: apt-get install parallel)")
        sys.exit(SKIP)
    run(["bash", source / "examples/cluster/bench_parallel.sh"], dict(env, SHARDS="3", JOBS="2"), work)
    return work / "bench", SWEEP


def resume(work: Path, env: dict, source: Path) -> Path:
    sweep = dict(SWEEP, RUNS="4", PLANNERS="fuzzy,RRTConnect,cSST")
    args = [shutil.which("faultnav", path=env["PATH"])] + bench_args(sweep) + ["--out", "resumed"]
    victim = subprocess.Popen(args, env=env, cwd=work, start_new_session=True, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    unit_dir = work / "resumed" / "units"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(unit_dir.glob("*.json"))) < 2:
        time.sleep(0.05)
    os.killpg(victim.pid, signal.SIGKILL)
    victim.wait()
    kept = {f.name: f.read_bytes() for f in unit_dir.glob("*.json")}
    total = 2 * int(sweep["RUNS"])
    if not 2 <= len(kept) < total:
        fail(f"the bench was to be killed part-way, but {len(kept)} of {total} units had finished")
    print(f"killed after {len(kept)} of {total} units")
    again = run([a for a in args if a != "--quiet"] + ["--resume"], env, work)
    if f"{len(kept)} of {total} units already done" not in again.stderr:
        fail(f"resume did not report the kept units: {again.stderr}")
    if "\r" in again.stderr:
        fail("progress to a pipe holds carriage returns")
    for name, content in kept.items():
        if (unit_dir / name).read_bytes() != content:
            fail(f"{name} was finished before the kill but was run again")
    return work / "resumed", sweep


RECIPES = {"slurm": ["bench_array.sbatch", "submit_slurm.sh"], "parallel": ["bench_parallel.sh"], "resume": []}


def check_docs(source: Path, mode: str) -> None:
    """docs/benchmarks.md shows the recipe files verbatim, so what users copy is what this test runs."""
    readme = (source / "docs" / "benchmarks.md").read_text()
    for name in RECIPES[mode]:
        text = (source / "examples/cluster" / name).read_text()
        if text not in readme:
            fail(f"docs/benchmarks.md does not show examples/cluster/{name} as it is")


def main() -> int:
    mode, bin_dir, source = sys.argv[1], Path(sys.argv[2]).resolve(), Path(sys.argv[3]).resolve()
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}", **SWEEP)
    check_docs(source, mode)
    work = workdir(source)
    try:
        result, sweep = {"slurm": slurm, "parallel": parallel, "resume": resume}[mode](work, env, source)
        run(["faultnav"] + bench_args(sweep) + ["--out", "unsharded"], dict(env, **sweep), work)
        compare(work / "unsharded", result)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
