"""Shared fixtures of the Python tests: the repository root, the example missions and a runner of
the mission-planner CLI (its path comes from CTest in RISKPLAN_CLI), whose JSON the module's
results must equal bit for bit."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "missions" / "examples"


@pytest.fixture(scope="session")
def coastal_town():
    import riskplan

    return riskplan.load_mission(str(EXAMPLES / "coastal_town.yaml"))


@pytest.fixture(scope="session")
def cli():
    """Runs mission-planner with --json and returns the parsed output (exit code 0 or 1)."""
    path = os.environ.get("RISKPLAN_CLI")
    if not path:
        pytest.skip("RISKPLAN_CLI (the mission-planner binary) is not set; CTest sets it")

    def run(*args):
        done = subprocess.run([path, *map(str, args), "--json"], capture_output=True, text=True,
                              cwd=ROOT, check=False)
        assert done.returncode in (0, 1), done.stderr
        return json.loads(done.stdout)

    return run
