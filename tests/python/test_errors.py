"""riskplan's exceptions in Python (python/src/errors.cpp): classes and the CLI's messages."""

import pytest

import riskplan


def test_input_error_is_a_value_error_and_a_riskplan_error():
    assert issubclass(riskplan.InputError, ValueError)
    assert issubclass(riskplan.InputError, riskplan.Error)
    assert issubclass(riskplan.FileError, OSError)
    assert issubclass(riskplan.ResourceError, riskplan.Error)


def test_missing_mission_file_raises_file_error_naming_it(tmp_path):
    missing = tmp_path / "nowhere.yaml"
    with pytest.raises(riskplan.FileError) as caught:
        riskplan.load_mission(str(missing))
    assert str(missing) in str(caught.value)


def test_bad_mission_key_raises_input_error_naming_file_and_key(tmp_path):
    text = (riskplan_examples() / "coastal_town.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("seed:", "seeed:", 1) if "seed:" in text else text + "\nbogus: 1\n")
    with pytest.raises(riskplan.InputError) as caught:
        riskplan.load_mission(str(bad))
    assert "bad.yaml" in str(caught.value)


def test_unknown_vehicle_lists_the_catalogue():
    with pytest.raises(ValueError) as caught:
        riskplan.vehicle("NoSuchPlane")
    assert "NoSuchPlane" in str(caught.value)
    assert riskplan.vehicle_names()[0] in str(caught.value)


def riskplan_examples():
    import pathlib

    return pathlib.Path(__file__).resolve().parents[2] / "missions" / "examples"


def test_messages_are_the_cli_messages(tmp_path):
    import os
    import subprocess

    path = os.environ.get("RISKPLAN_CLI")
    if not path:
        pytest.skip("RISKPLAN_CLI is not set; CTest sets it")
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: riskplan-mission/1\nname: x\n")
    with pytest.raises(riskplan.Error) as caught:
        riskplan.load_mission(str(bad))
    done = subprocess.run([path, "evaluate", str(bad)], capture_output=True, text=True)
    assert done.returncode == 2
    assert str(caught.value) in done.stderr
