#!/usr/bin/env bash
# Installs the Debian packages faultnav needs, only when some are missing (apt-get update
# runs only then). Safe to call before every build.
set -euo pipefail

# `demo`: what building and running the CLI needs; `test` (the default): that, and what the
# tests, benchmarks, references and the Python package need.
set_name=${1:-test}
demo_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libompl-dev libfcl-dev libccd-dev libassimp-dev libcairo2-dev libpolyclipping-dev libsdformat-dev libtinyxml2-dev
  # Debian's OMPL CMake config names these Boost libraries without depending on them.
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
)
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev
  # GPL reference implementation: tests and benchmarks only, never linked into the library.
  libfuzzylite-dev
  # The Octave fuzzy-logic-toolkit's evalfis: the reference for Octave's .fis hedges (tests only).
  octave-fuzzy-logic-toolkit
  # ompl_benchmark_statistics: turns `faultnav bench` logs into Planner Arena's database (tested).
  ompl-demos python3
  # The Python package (pybind11) and its tests and examples.
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  # The cluster recipes' tests: a throw-away Slurm cluster, and GNU parallel.
  slurm-wlm munge parallel
)
case "$set_name" in
  demo) packages=("${demo_packages[@]}") ;;
  test) packages=("${demo_packages[@]}" "${test_packages[@]}") ;;
  *) echo "install-deps: unknown set '$set_name' (demo or test)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
