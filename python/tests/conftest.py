"""Shared fixtures: the qmep command line the parity tests compare with."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _find_cli():
    """The qmep binary: $QMEP_BIN, else the newest of target/{release,quick,debug}/qmep."""
    env = os.environ.get("QMEP_BIN")
    if env:
        return Path(env)
    found = [ROOT / "target" / p / "qmep" for p in ("release", "quick", "debug")]
    found = [p for p in found if p.is_file()]
    if not found:
        return None
    return max(found, key=lambda p: p.stat().st_mtime)


@pytest.fixture(scope="session")
def cli():
    """Runs `qmep ARGS...` and returns its stdout; fails with its stderr."""
    exe = _find_cli()
    if exe is None or not exe.is_file():
        pytest.fail("no qmep binary: build it (cargo build) or set QMEP_BIN to its path")

    def run(*args):
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        assert r.returncode == 0, f"qmep {' '.join(map(str, args))}: {r.stderr}"
        return r.stdout

    def fails(*args):
        """Runs `qmep ARGS...`, which must fail, and returns (exit code, stderr)."""
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        assert r.returncode != 0, f"qmep {' '.join(map(str, args))} succeeded"
        return r.returncode, r.stderr

    run.json = lambda *args: json.loads(run(*args))
    run.fails = fails
    return run
