"""What a new user meets in the first hour (issue 18): warnings, messages, schemas, Python habits."""
import json
import os
import subprocess
import warnings

import numpy as np
import pytest

import trackdyn


# ---------------------------------------------------------------- 1. plausibility warnings reach Python

def test_run_issues_a_plausibility_warning_and_lists_it(brake_turn):
    with pytest.warns(trackdyn.PlausibilityWarning, match="mass_kg"):
        r = trackdyn.run(brake_turn, {"vehicle.mass_kg": 20}, columns=["yaw_rate_radps"])
    assert any("mass_kg" in w for w in r["warnings"])
    clean = trackdyn.run(brake_turn, columns=["yaw_rate_radps"])
    assert clean["warnings"] == []


def test_warnings_filter_error_and_strict(brake_turn):
    with warnings.catch_warnings():
        warnings.simplefilter("error", trackdyn.PlausibilityWarning)
        with pytest.raises(trackdyn.PlausibilityWarning):
            trackdyn.run(brake_turn, {"vehicle.mass_kg": 20}, columns=["yaw_rate_radps"])
    with pytest.raises(trackdyn.ConfigError, match="mass_kg.*strict"):
        trackdyn.run(brake_turn, {"vehicle.mass_kg": 20}, strict=True)
    with pytest.raises(trackdyn.ConfigError, match="gauge_m"):
        trackdyn.run_batch([brake_turn] * 2, [{}, {"vehicle.track.gauge_m": 1600}], strict=True, threads=2)
    with pytest.raises(trackdyn.ConfigError, match="gauge_m"):
        trackdyn.Simulator(brake_turn, {"vehicle.track.gauge_m": 1600}, strict=True)
    with pytest.raises(trackdyn.ConfigError, match="gauge_m"):
        trackdyn.load_scenario(brake_turn, {"vehicle.track.gauge_m": 1600}, strict=True)


def test_python_warning_from_a_file_value(tmp_path, examples):
    v = tmp_path / "v.yaml"
    v.write_text((examples / "vehicles/cvrt.yaml").read_text().replace("gauge_m: ", "gauge_m: 1000 # ", 1))
    with pytest.warns(trackdyn.PlausibilityWarning, match="gauge_m"):
        trackdyn.load_vehicle(v)
    with pytest.raises(trackdyn.ConfigError, match="gauge_m"):
        trackdyn.load_vehicle(v, strict=True)
    with pytest.warns(trackdyn.PlausibilityWarning, match="gauge_m"):
        s = trackdyn.steady_sweep(v, steer_ratios=[2.0])
    assert any("gauge_m" in w for w in s["warnings"])
    with pytest.warns(trackdyn.PlausibilityWarning, match="friction_coefficient"):
        trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=[2.0], mu=3.5)


def test_an_impossible_result_names_the_implausible_input(brake_turn):
    with pytest.warns(trackdyn.PlausibilityWarning):
        r = trackdyn.run(brake_turn, {"vehicle.track.gauge_m": 1600})
    assert r["status"] == "impossible"
    assert "vehicle.track.gauge_m" in r["message"] or "track.gauge_m" in r["message"]


def test_every_batch_result_lists_its_warnings(brake_turn):
    with pytest.warns(trackdyn.PlausibilityWarning):
        runs = trackdyn.run_batch([brake_turn] * 3, [{}, {"vehicle.mass_kg": 20}, {"vehicle.mass_kg": 20}],
                                  threads=2, columns=["yaw_rate_radps"])
    assert runs[0]["warnings"] == []
    assert all(any("mass_kg" in w for w in r["warnings"]) for r in runs[1:])


def test_sweep_table_and_json_list_warnings(tmp_path, examples):
    study = tmp_path / "study.yaml"
    study.write_text(f"scenario: {examples / 'scenarios/brake_turn_kb1.3.yaml'}\n"
                     "set: ['duration_s=0.5', 'vehicle.track.front_track_angle_deg=70']\n"
                     "sampling: list\nparameters: [{path: vehicle.mass_kg}]\n"
                     "cases: [{values: [20]}, {values: [15000]}]\n")
    with pytest.warns(trackdyn.PlausibilityWarning, match="front_track_angle_deg"):
        sw = trackdyn.sweep(study, threads=1)
    w = sw["table"]["warnings"]
    assert "mass_kg" in w[0] and "mass_kg" not in w[1] and "front_track_angle_deg" in w[1]
    assert any("front_track_angle_deg" in x for x in sw["warnings"])
    assert sw["json"]["cases_with_warnings"] == 2
    with pytest.raises(trackdyn.ConfigError, match="strict"):
        trackdyn.sweep(study, strict=True)
    # --strict of one call does not stay on for the next
    with pytest.warns(trackdyn.PlausibilityWarning):
        trackdyn.sweep(study, threads=1)


def test_cli_summary_json_lists_warnings(cli, brake_turn, tmp_path):
    p = subprocess.run([cli, "run", str(brake_turn), "--set", "vehicle.mass_kg=20", "--out", str(tmp_path / "o"), "-q"],
                       capture_output=True, text=True)
    assert "warning" in p.stderr
    j = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert any("mass_kg" in w for w in j["warnings"])


# ---------------------------------------------------------------- 3. a file given to the wrong command

def _cli(cli, *args):
    p = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    return p.returncode, p.stderr


def test_a_vehicle_file_given_to_run_says_what_it_is(cli, examples):
    rc, err = _cli(cli, "run", examples / "vehicles/cvrt.yaml")
    assert rc == 2
    assert "is a vehicle file" in err and "trackdyn steady" in err and "vehicle:" in err
    assert "missing required field" not in err


def test_a_scenario_given_to_steady_and_a_study_given_to_run(cli, examples, brake_turn):
    rc, err = _cli(cli, "steady", brake_turn, "-n", "2")
    assert rc == 2 and "is a scenario file" in err and "trackdyn run" in err and "mass_kg" not in err
    rc, err = _cli(cli, "run", examples / "studies/spin_out_map.yaml")
    assert rc == 2 and "is a study file" in err and "trackdyn sweep" in err
    rc, err = _cli(cli, "sweep", brake_turn)
    assert rc == 2 and "is a scenario file" in err and "trackdyn run" in err
    rc, err = _cli(cli, "steady", examples / "terrain/dry_asphalt.yaml", "-n", "2")
    assert rc == 2 and "is a terrain file" in err and "--terrain" in err


def test_python_gets_the_same_wrong_file_message(examples):
    with pytest.raises(trackdyn.ConfigError, match="is a vehicle file.*trackdyn steady"):
        trackdyn.run(examples / "vehicles/cvrt.yaml")
    with pytest.raises(trackdyn.ConfigError, match="is a scenario file"):
        trackdyn.steady_sweep(examples / "scenarios/brake_turn_kb1.3.yaml", steer_ratios=[2])


# ---------------------------------------------------------------- 4. --set typos: one "did you mean"

@pytest.mark.parametrize("typo", ["vehicle.cog.heigth_m", "cog.height_m"])
def test_set_typo_suggests_the_path_in_cli_python_and_study(cli, brake_turn, tmp_path, typo):
    rc, err = _cli(cli, "run", brake_turn, "--set", typo + "=1.2")
    assert rc == 2 and "did you mean vehicle.cog.height_m?" in err, err
    assert len(err) < 400, err  # no list of every path
    with pytest.raises(trackdyn.ConfigError, match=r"did you mean vehicle\.cog\.height_m\?"):
        trackdyn.run(brake_turn, {typo: 1.2})
    study = tmp_path / "s.yaml"
    study.write_text(f"scenario: {brake_turn}\nsampling: list\nparameters: [{{path: {typo}}}]\ncases: [{{values: [1.2]}}]\n")
    rc, err = _cli(cli, "sweep", study)
    assert rc == 2 and "did you mean vehicle.cog.height_m?" in err, err


def test_steady_set_typo_suggests_too(cli, examples):
    rc, err = _cli(cli, "steady", examples / "vehicles/cvrt.yaml", "-n", "2", "--set", "vehicle.track.guage_m=1.8")
    assert rc == 2 and "did you mean" in err and "track.gauge_m" in err and len(err) < 400, err
