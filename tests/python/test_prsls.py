"""import prsls: its results are the program's, value for value, and its errors the program's.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH at the build tree's package, PRSLS_BINARY the
program, PRSLS_SOURCE_DIR the repository and PRSLS_TEST_PLUGIN a plugin library.
"""
import csv
import glob
import json
import os
import subprocess
import threading
import warnings

import numpy as np
import pytest

import prsls

SOURCE = os.environ["PRSLS_SOURCE_DIR"]
PROGRAM = os.environ["PRSLS_BINARY"]
SCENARIOS = sorted(glob.glob(os.path.join(SOURCE, "assets", "scenarios", "*.yaml")))
TUSTIN = os.path.join(SOURCE, "assets", "scenarios", "tustin-1994-04-20.yaml")


def program(*args):
    return subprocess.run([PROGRAM, *args], capture_output=True, text=True)


def read_history(path):
    """history.csv's columns as the file holds them: the step as integers, the rest as floats."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        cells = [row[i] for row in body]
        columns[name] = np.array([int(c) for c in cells]) if name == "step" else np.array([float(c) for c in cells])
    return columns


def assert_same_columns(mine, theirs):
    assert list(mine) == list(theirs)
    for name in theirs:
        assert mine[name].shape == theirs[name].shape, name
        assert np.array_equal(mine[name], theirs[name]), name  # bit for bit


@pytest.mark.parametrize("engine", ["analytic", "simbody"])
@pytest.mark.parametrize("path", SCENARIOS, ids=[os.path.basename(p) for p in SCENARIOS])
def test_a_run_is_the_programs_summary_and_history_on_every_shipped_scenario(path, engine, tmp_path):
    done = program("run", path, "--engine", engine, "--out", str(tmp_path / "cli"))
    scenario = prsls.Scenario.load(path)
    if done.returncode == 2:  # the engine does not take this scenario: the same refusal
        with pytest.raises(prsls.InputError) as refused:
            prsls.run(scenario, engine=engine)
        assert str(refused.value) in done.stderr
        return
    assert done.returncode == 0, done.stderr
    result = prsls.run(scenario, engine=engine)
    with open(tmp_path / "cli" / "summary.json") as f:
        assert result.summary == json.load(f)  # every float the file's
    assert_same_columns(result.history, read_history(tmp_path / "cli" / "history.csv"))
    assert result.end_reason == result.summary["end_reason"]


def test_the_multibody_solvers_give_one_answer_and_direct_is_the_default():
    scenario = prsls.Scenario.load(TUSTIN)
    direct = prsls.run(scenario, engine="simbody")
    chosen = prsls.run(scenario, engine="simbody", solver="direct")
    reference = prsls.run(scenario, engine="simbody", solver="simbody")
    assert direct.summary == chosen.summary
    for key in ("end_time_s", "gas_work_at_end_inlbf", "payload_speed_at_end_in_s"):
        assert abs(direct.summary[key] - reference.summary[key]) <= 1e-6 * abs(reference.summary[key])


def test_out_writes_the_files_the_program_writes(tmp_path):
    program("run", TUSTIN, "--out", str(tmp_path / "cli"))
    prsls.run(prsls.Scenario.load(TUSTIN), out=str(tmp_path / "py"))
    for name in ("summary.json", "history.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert (tmp_path / "py" / "report.html").stat().st_size > 0


def test_a_bad_scenario_raises_input_error_naming_file_line_and_key():
    bad = os.path.join(SOURCE, "tests", "corpus", "scenarios", "absurd-diameter.yaml")
    with pytest.raises(prsls.InputError) as raised:
        prsls.Scenario.load(bad)
    error = raised.value
    assert (error.file, error.key) == (bad, "parachute.diameter")
    assert error.line > 0
    assert str(error) == program("run", bad, "--out", "/nonexistent/never").stderr.strip().removeprefix("prsls: ")
    assert isinstance(error, ValueError)


def test_with_values_is_the_file_edited_by_hand(tmp_path):
    edited = open(TUSTIN).read().replace("weight: 62.5 lbf", "weight: 70 lbf")
    (tmp_path / "heavier.yaml").write_text(edited)
    by_hand = prsls.run(prsls.Scenario.load(str(tmp_path / "heavier.yaml")))
    by_values = prsls.run(prsls.Scenario.load(TUSTIN).with_values({"payload.weight": "70 lbf"}))
    assert by_values.summary == by_hand.summary
    with pytest.raises(prsls.InputError) as raised:
        prsls.Scenario.load(TUSTIN).with_values({"payload.weight": "-3 lbf"})
    assert raised.value.key == "payload.weight"


def test_a_scenario_from_a_dict_is_the_scenario_from_its_yaml():
    values = {
        "name": "Tustin MCAS drop test, 20 April 1994",
        "retractor": {"initial_pressure": "220 psi", "tank_volume": "212 in^3", "piston_radius": "1.25 in",
                      "stroke": "24 in", "mechanical_advantage": 10, "piston_weight": "1 lbf"},
        "payload": {"weight": "62.5 lbf"},
        "parachute": {"diameter": "14 ft", "drag_coefficient": 0.75},
        "gas": {"process": "adiabatic", "specific_heat_ratio": 1.4},
        "simulation": {"piston_step": "0.1 in", "max_time": "4 s", "formulation": "report", "scheme": "listing"},
    }
    from_dict = prsls.run(prsls.Scenario.from_dict(values, base_directory=SOURCE))
    from_file = prsls.run(prsls.Scenario.load(TUSTIN))
    assert from_dict.summary == from_file.summary
    with pytest.raises(prsls.InputError) as raised:
        prsls.Scenario.from_dict({**values, "payload": {"weigth": "62.5 lbf"}})
    assert "payload" in raised.value.key


def test_options_are_the_programs_and_bad_ones_are_refused_by_name(tmp_path):
    scenario = prsls.Scenario.load(TUSTIN)
    program("run", TUSTIN, "--formulation", "consistent", "--scheme", "adaptive", "--out", str(tmp_path / "cli"))
    mine = prsls.run(scenario, formulation="consistent", scheme="adaptive")
    with open(tmp_path / "cli" / "summary.json") as f:
        assert mine.summary == json.load(f)
    for keyword, value, key in [("accuracy", 1.0, "accuracy"), ("engine", "fortran", "engine"),
                                ("scheme", "euler", "--scheme"), ("integrator", "rk4", "integrator"),
                                ("solver", "fortran", "solver")]:
        with pytest.raises(prsls.InputError) as raised:
            prsls.run(scenario, **{keyword: value})
        assert raised.value.key == key
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        prsls.run(scenario, formulation="seed")
    assert any("seed" in str(w.message) for w in caught)


def test_activation_is_the_programs_activation_json(tmp_path):
    program("activation", TUSTIN, "--from", "1", "--to", "20", "--step", "1 in", "--no-plots",
            "--out", str(tmp_path / "cli"))
    mine = prsls.activation(prsls.Scenario.load(TUSTIN), from_=1, to=20, step="1 in")
    with open(tmp_path / "cli" / "activation.json") as f:
        theirs = json.load(f)
    assert {k: v for k, v in mine.items() if k not in ("heights_ft", "impact_speeds_ft_s", "impact_times_s")} == theirs
    assert mine["heights_ft"][0] == 1.0 and abs(mine["heights_ft"][-1] - 20.0) < 1e-9
    assert len(mine["heights_ft"]) == len(mine["impact_speeds_ft_s"]) == 229


def test_a_sweep_is_the_programs_sweep_csv_and_sweep_json(tmp_path):
    plan = os.path.join(SOURCE, "assets", "sweeps", "tustin-monte-carlo.yaml")
    program("sweep", plan, "--threads", "2", "--out", str(tmp_path / "cli"))
    mine = prsls.sweep(plan, threads=2, out=str(tmp_path / "py"))
    assert (tmp_path / "py" / "sweep.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    with open(tmp_path / "cli" / "sweep.json") as f:
        assert mine["statistics"] == json.load(f)
    with open(tmp_path / "cli" / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    for i, name in enumerate(rows[0]):
        cells = [row[i] for row in rows[1:]]
        column = mine["columns"][name]
        if isinstance(column, list):
            assert column == cells, name
        else:
            assert np.array_equal(column, np.array([float(c) for c in cells])), name
    assert prsls.sweep(plan)["statistics"] == mine["statistics"]  # no out=: a folder of its own, gone after


def test_runs_on_two_threads_at_once_are_the_runs_one_at_a_time():
    scenario = prsls.Scenario.load(os.path.join(SOURCE, "assets", "scenarios", "tustin-1994-04-20-pod.yaml"))
    alone = prsls.run(scenario).summary
    together = [None, None]

    def work(i):
        together[i] = prsls.run(scenario).summary

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == [alone, alone]


def test_a_plugin_loaded_from_python_provides_its_force_type(tmp_path):
    model = open(os.path.join(SOURCE, "models", "prsls.urdf")).read()
    model = model.replace("</robot>", '  <prsls:force type="constant_lift" link="payload" force="2 lbf"/>\n</robot>')
    (tmp_path / "lifted.urdf").write_text(model)
    (tmp_path / "lifted.yaml").write_text("model: lifted.urdf\n" + open(TUSTIN).read())
    scenario = prsls.Scenario.load(str(tmp_path / "lifted.yaml"))
    library = os.environ["PRSLS_TEST_PLUGIN"]
    prsls.load_plugin(library)
    assert library in prsls.loaded_plugins()
    result = prsls.run(scenario, engine="simbody")
    assert "lift_work_inlbf" in result.history
    # An upward force on a payload that falls does negative work: −F times the drop.
    drop = -result.history["payload_disp_in"][-1]
    assert result.history["lift_work_inlbf"][-1] == pytest.approx(-2 * drop, rel=1e-6)


def test_trigger_draws_are_the_programs_trigger_csv(tmp_path):
    text = open(TUSTIN).read().split("simulation:")[0]
    text += ("trigger:\n  sensor: altimeter\n  threshold: 14 ft\n  noise: 0.5 ft\n  confirm: 2\n  seed: 3\n"
             "simulation:\n  max_time: 4 s\n")
    (tmp_path / "altimeter.yaml").write_text(text)
    path = str(tmp_path / "altimeter.yaml")
    done = program("activation", path, "--trigger-draws", "300", "--from", "8", "--to", "20", "--step", "1 ft",
                   "--no-plots", "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    mine = prsls.activation(prsls.Scenario.load(path), from_=8, to=20, step="1 ft", trigger_draws=300)
    with open(tmp_path / "cli" / "activation.json") as f:
        assert mine["trigger"] == json.load(f)["trigger"]
    with open(tmp_path / "cli" / "trigger.csv", newline="") as f:
        rows = list(csv.reader(f))
    for i, name in enumerate(rows[0]):
        assert np.array_equal(mine["trigger_settings"][name], np.array([float(r[i]) for r in rows[1:]])), name
    with pytest.raises(prsls.InputError):
        prsls.activation(prsls.Scenario.load(TUSTIN), trigger_draws=10)  # no sensor
