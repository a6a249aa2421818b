"""Shared fixtures: the `caking` binary the package is compared against, and the repository.

The binary is `$CAKING_BIN`, or `target/release/caking` of this repository (`.ci/python`
builds it). A missing binary fails the comparisons: it is not a reason to skip them.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def caking_bin() -> Path:
    path = Path(os.environ.get("CAKING_BIN", REPO / "target" / "release" / "caking"))
    if not path.is_file():
        pytest.fail(f"the caking binary is missing at {path}: cargo build --release -p caking-cli, or set CAKING_BIN")
    return path


@pytest.fixture(scope="session")
def cli(caking_bin):
    """Runs `caking ARGS...`; returns the completed process (check=False)."""

    def run(*args, cwd=None):
        return subprocess.run([str(caking_bin), *map(str, args)], capture_output=True, text=True, cwd=cwd)

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Runs `caking ARGS...`, which must succeed, and parses its standard output as JSON."""

    def run(*args):
        p = cli(*args)
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)

    return run
