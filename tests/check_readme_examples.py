#!/usr/bin/env python3
"""The README and docs/ show these example files verbatim: what users copy is what the tests build
and run.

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
    pages = [source / "README.md", *sorted((source / "docs").glob("*.md"))]
    text = "\n".join(page.read_text() for page in pages)
    missing = [name for name in EXAMPLES if (source / name).read_text() not in text]
    for name in missing:
        print(f"FAIL: neither README.md nor docs/*.md shows {name} as it is")
    print(f"{len(EXAMPLES) - len(missing)} of {len(EXAMPLES)} example files shown verbatim in README.md or docs/")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
