#!/usr/bin/env python3
"""The README shows these example files verbatim: what users copy is what the tests build and run.

    check_readme_examples.py SOURCE_DIR
"""

import sys
from pathlib import Path

EXAMPLES = [
    "examples/library/CMakeLists.txt",
    "examples/library/run_paper_map.cpp",
    "examples/library/plan_in_ompl.cpp",
    "examples/cluster/bench_array.sbatch",
    "examples/cluster/submit_slurm.sh",
    "examples/cluster/bench_parallel.sh",
]


def main() -> int:
    source = Path(sys.argv[1])
    readme = (source / "README.md").read_text()
    missing = [name for name in EXAMPLES if (source / name).read_text() not in readme]
    for name in missing:
        print(f"FAIL: README.md does not show {name} as it is")
    print(f"{len(EXAMPLES) - len(missing)} of {len(EXAMPLES)} example files shown verbatim in README.md")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
