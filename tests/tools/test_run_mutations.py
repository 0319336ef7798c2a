"""tools/run-mutations.py: what counts as a failed run, which keys it mutates, and that a planner
that crashes on one edge value fails the script naming the key, with the mission kept."""

import importlib.util
import json
import pathlib
import stat
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "tools" / "run-mutations.py"


@pytest.fixture(scope="module")
def mutations():
    spec = importlib.util.spec_from_file_location("run_mutations", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def finished(code, stdout=""):
    return subprocess.CompletedProcess([], code, stdout=stdout, stderr="")


def test_documented_exit_codes_and_clean_json_pass_and_everything_else_fails(mutations):
    json_command = ["evaluate", "--json"]
    for code in (0, 1, 2, 3):
        assert mutations.problem_of(json_command, finished(code, '{"valid": true}')) is None
    for code in (70, -11, -6, 4):  # internal error, SIGSEGV, SIGABRT (sanitizers), undocumented
        assert mutations.problem_of(json_command, finished(code, "{}")) is not None
    assert "not one JSON" in mutations.problem_of(json_command, finished(0, "{} trailing"))
    assert "NaN" in mutations.problem_of(json_command, finished(0, '{"risk": [1, NaN]}'))
    assert "NaN" in mutations.problem_of(json_command, finished(0, '{"a": {"b": Infinity}}'))
    assert mutations.problem_of(["check"], finished(0, "text, not JSON")) is None


def test_one_leaf_per_kind_of_key_and_only_under_the_given_top_level_keys(mutations):
    doc = {"vehicle": {"mass_kg": 2, "name": "x", "on": True},
           "trajectories": [{"primitives": [{"duration_s": 5}, {"duration_s": 6}]},
                            {"primitives": [{"duration_s": 7}]}],
           "seed": 4}
    paths = [p for p, _ in mutations.kinds_of_leaves(doc)]
    assert paths == [("vehicle", "mass_kg"), ("trajectories", 0, "primitives", 0, "duration_s"),
                     ("seed",)]  # texts and booleans are not numbers to mutate
    only = [p for p, _ in mutations.kinds_of_leaves(doc, {"vehicle"})]
    assert only == [("vehicle", "mass_kg")]
    assert mutations.edge_values(2.0) == [0, -1, 1e9, 2000.0, 0.002]


def fake_planner(tmp_path, body):
    path = tmp_path / "fake-planner"
    path.write_text(f"#!{sys.executable}\nimport sys, yaml\n{body}\n")
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return path


def run_script(planner, tmp_path, *extra):
    return subprocess.run([sys.executable, str(SCRIPT), "--planner", str(planner), "--scratch",
                           str(tmp_path / "scratch"), "--jobs", "2", *extra],
                          capture_output=True, text=True, check=False)


def test_a_planner_that_crashes_on_a_zero_mass_fails_the_script_naming_the_key(tmp_path):
    # Exits 70 (an internal error) on a vehicle of mass 0, else prints one JSON object.
    planner = fake_planner(tmp_path, (
        "mission = yaml.safe_load(open(sys.argv[2]))\n"
        "if mission['vehicle']['mass_kg'] == 0:\n"
        "    sys.exit(70)\n"
        "print('{}')"))
    done = run_script(planner, tmp_path, "--only", "vehicle.mass_kg")
    assert done.returncode == 1, done.stdout + done.stderr
    failures = [line for line in done.stdout.splitlines() if line.startswith("FAIL ")]
    # Both missions (Talon and Phantom 4), the value 0, each of the four commands.
    assert len(failures) == 2 * 4, done.stdout
    assert all("vehicle.mass_kg = 0:" in line and "exit code 70" in line for line in failures)
    kept = sorted((tmp_path / "scratch" / "failed").glob("*.yaml"))
    assert len(kept) == 2
    import yaml
    assert all(yaml.safe_load(p.read_text())["vehicle"]["mass_kg"] == 0 for p in kept)


def test_a_planner_that_refuses_cleanly_passes(tmp_path):
    planner = fake_planner(tmp_path, "print(" + repr(json.dumps({"valid": False})) +
                           ")\nsys.exit(2)")
    done = run_script(planner, tmp_path, "--only", "wind")
    assert done.returncode == 0, done.stdout + done.stderr
    # The Talon's wind: 4 keys x 5 values x 4 commands, every one refused (exit 2).
    assert "mutations: 20 missions x 4 commands" in done.stdout
    assert "exit 2: 80" in done.stdout
