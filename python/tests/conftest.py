"""Shared by the faultnav Python tests: paths into the source tree and the CLI to compare with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("FAULTNAV_SOURCE_DIR", Path(__file__).resolve().parents[2]))


def source(relative: str) -> str:
    return str(SOURCE_DIR / relative)


@pytest.fixture(scope="session")
def cli():
    """Runs the faultnav executable; returns (exit code, stdout, stderr)."""
    exe = os.environ.get("FAULTNAV_CLI")
    if not exe:
        pytest.skip("FAULTNAV_CLI is not set (run through ctest)")

    def call(*args, stdin=None):
        p = subprocess.run([exe, *map(str, args)], input=stdin, capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout, p.stderr

    return call


@pytest.fixture(scope="session")
def cli_json(cli):
    def call(*args):
        code, out, err = cli(*args, "--json")
        assert code in (0, 1), err
        return json.loads(out)

    return call


@pytest.fixture(scope="session")
def paper():
    import faultnav

    return faultnav.load_map(source("maps/paper.yaml"))
