"""The Python API against the physics, the CLI's files and itself (inputs, columns, step API, batches)."""
import csv
import math
import os
import pathlib
import subprocess
import threading
import time

import numpy as np
import pytest

import trackdyn


def same(a, b):
    """Bit-identical arrays (NaN where both are NaN: a spin pole at infinity); text arrays (modes) equal."""
    a, b = np.asarray(a), np.asarray(b)
    return np.array_equal(a, b) if a.dtype.kind in "US" else np.array_equal(a, b, equal_nan=True)


# ---------------------------------------------------------------- steady state

def test_steady_level_ground_radius_follows_eq22(examples):
    n = np.array([1.3, 2.0, 7.5])
    r = trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=n)
    assert r["status"] == ["ok"] * 3
    # R = (n + 1)/(n - 1) (C + beta_o L) with C = 0.858 m, L = 1.31 m (CVR(T))
    expected = (n + 1) / (n - 1) * (0.858 + r["beta_outer"] * 1.31)
    np.testing.assert_allclose(r["radius_m"], expected, rtol=1e-12)
    assert abs(r["radius_m"][0] - 10.28) < 0.006
    assert r["units"]["radius_m"] == "m" and r["units"]["torque_outer_Nm"] == "N m"
    # yaw rate = speed / radius for every case
    np.testing.assert_allclose(r["yaw_rate_radps"] * r["radius_m"], r["speed_mps"], rtol=1e-9)


def test_steady_not_steerable_rows_are_nan_with_status_and_keep_the_request(examples):
    r = trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=[2.0], gradient_deg=40)
    assert r["status"] == ["not_steerable"]
    assert math.isnan(r["radius_m"][0]) and r["steer_ratio"][0] == 2.0
    assert r["message"][0]


def test_steady_vehicle_as_dict_and_overrides_as_dict(examples):
    v = trackdyn.load_vehicle(examples / "vehicles/cvrt.yaml")
    a = trackdyn.steady_sweep(v, steer_ratios=[2.0], overrides={"vehicle.track.gauge_m": 1.8})
    b = trackdyn.steady_sweep(str(examples / "vehicles/cvrt.yaml"), steer_ratios=[2.0],
                              overrides=["vehicle.track.gauge_m=1.8"])
    assert a["radius_m"][0] == b["radius_m"][0]
    assert a["vehicle"]["track"]["gauge_m"] == 1.8
    # a wider gauge (larger C/L) turns wider at the same steer ratio
    c = trackdyn.steady_sweep(v, steer_ratios=[2.0])
    assert a["radius_m"][0] > c["radius_m"][0]


def test_steady_bad_input_raises_config_error(examples):
    with pytest.raises(trackdyn.ConfigError):
        trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=[0.5])
    with pytest.raises(ValueError, match="track.gauge_m"):
        trackdyn.load_vehicle(examples / "vehicles/cvrt.yaml", ["track.gauge_m=-1"])
    with pytest.raises(trackdyn.ConfigError, match="vehicle.<field>"):
        trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=[2.0], overrides={"track.gauge_m": 1.8})


def test_track_functions_round_trip():
    for b in (0.01, 0.3682, 4.0):
        assert abs(trackdyn.slip_radius(trackdyn.track_force(b)) - b) < 1e-12
    assert trackdyn.slew_moment(0.0) == 0.5


def test_schema_has_units_and_inline_fields():
    s = trackdyn.schema("vehicle")
    assert s["track.contact_length_m"]["unit"] == "m"
    sc = trackdyn.schema("scenario")
    assert sc["vehicle"]["type"] == "string or mapping"
    assert "ground.soil" in trackdyn.schema("scenario", model="ride")
    assert set(trackdyn.models()) >= {"planar", "ride"}


# ---------------------------------------------------------------- inputs: paths and dicts

def test_str_and_pathlib_give_the_same_run(brake_turn):
    a = trackdyn.run(brake_turn, output_interval_s=0.1)
    b = trackdyn.run(str(brake_turn), output_interval_s=0.1)
    assert np.array_equal(a["series"]["yaw_rate_radps"], b["series"]["yaw_rate_radps"])
    with pytest.raises(TypeError, match="pathlib"):
        trackdyn.run(42)


def test_scenario_as_dict_with_inline_vehicle_and_terrain_matches_the_files(examples, brake_turn):
    inputs = trackdyn.load_scenario(brake_turn)
    sc = inputs["scenario"]
    sc["vehicle"] = trackdyn.load_vehicle(examples / "vehicles/gerbert_olsson_1982.yaml")
    sc["terrain"] = trackdyn.load_terrain(examples / "terrain/gerbert_olsson_1982.yaml")
    a = trackdyn.run(sc, output_interval_s=0.05)
    b = trackdyn.run(brake_turn, output_interval_s=0.05)
    assert a["scenario"] == "<dict>"
    assert a["status"] == b["status"] == "completed"
    for name in b["series"]:
        assert same(a["series"][name], b["series"][name]), name
    assert a["events"][0]["t_s"] == b["events"][0]["t_s"]


def test_dict_scenario_resolves_file_names_against_base_dir(examples, brake_turn):
    sc = trackdyn.load_scenario(brake_turn)["scenario"]
    sc["vehicle"], sc["terrain"] = "vehicles/gerbert_olsson_1982.yaml", "terrain/gerbert_olsson_1982.yaml"
    a = trackdyn.run(sc, base_dir=examples, output_interval_s=0.5)
    b = trackdyn.run(brake_turn, output_interval_s=0.5)
    assert np.array_equal(a["series"]["x_m"], b["series"]["x_m"])
    with pytest.raises(trackdyn.ConfigError, match=r"<dict>: field 'vehicle': cannot read"):
        trackdyn.run(sc, base_dir=examples / "nowhere")


def test_errors_in_dicts_name_the_dict_and_the_field(examples, brake_turn):
    sc = trackdyn.load_scenario(brake_turn)["scenario"]
    sc["vehicle"] = dict(trackdyn.load_vehicle(examples / "vehicles/gerbert_olsson_1982.yaml"), mass_kg=-5)
    sc["terrain"] = str(examples / "terrain/gerbert_olsson_1982.yaml")
    with pytest.raises(trackdyn.ConfigError, match=r"<dict>: field 'vehicle.mass_kg'"):
        trackdyn.run(sc)
    sc["vehicle"] = str(examples / "vehicles/gerbert_olsson_1982.yaml")
    sc["duration_s"] = float("nan")
    with pytest.raises(trackdyn.ConfigError, match="duration_s"):
        trackdyn.run(sc)
    sc["duration_s"] = 10
    sc["drive"]["cletrac"]["brake_factr"] = 1.3
    with pytest.raises(trackdyn.ConfigError, match=r"drive.cletrac.brake_factr.*did you mean"):
        trackdyn.run(sc)


def test_dict_overrides_equal_string_overrides(brake_turn):
    a = trackdyn.run(brake_turn, {"vehicle.cog.x_m": 0.2, "drive.cletrac.brake_factor": np.float64(1.4)},
                     output_interval_s=0.1)
    b = trackdyn.run(brake_turn, ["vehicle.cog.x_m=0.2", "drive.cletrac.brake_factor=1.4"], output_interval_s=0.1)
    assert a["inputs"]["vehicle"]["cog"]["x_m"] == 0.2
    assert a["inputs"]["scenario"]["drive"]["cletrac"]["brake_factor"] == 1.4
    assert np.array_equal(a["series"]["yaw_rate_radps"], b["series"]["yaw_rate_radps"])
    assert a["overrides"] == ["vehicle.cog.x_m=0.2", "drive.cletrac.brake_factor=1.4"]
    # a stronger brake locks the drum earlier (docs/transient.md: 1.067 s at kb = 1.3, 0.649 s at 1.4)
    kb13 = trackdyn.run(brake_turn, output_interval_s=0.1)
    kb14 = trackdyn.run(brake_turn, {"drive.cletrac.brake_factor": 1.4}, output_interval_s=0.1)
    assert abs(kb13["events"][0]["t_s"] - 1.067) < 0.001 and abs(kb14["events"][0]["t_s"] - 0.649) < 0.001


# ---------------------------------------------------------------- results: every column, with units

def test_run_returns_every_column_of_the_csv_with_its_unit(tmp_path, brake_turn, cli):
    out = tmp_path / "bt"
    subprocess.run([cli, "run", str(brake_turn), "--out", str(out), "-q"], check=True)
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    r = trackdyn.run(brake_turn)
    assert [c["name"] for c in r["columns"]] == header == list(r["series"])
    assert [c["name"] for c in trackdyn.columns(brake_turn)] == header
    assert len(header) > 50
    assert r["units"]["side_slip_deg"] == "deg" and r["units"]["yaw_rate_radps"] == "rad/s"
    assert all(r["units"][c] for c in header)
    assert len(r["series"]["t_s"]) == len(body)
    # the numbers are the CSV's to its 7 significant digits (side-slip in deg in both)
    for name in ("side_slip_deg", "yaw_rate_radps", "left_force_long_N", "speed_mps"):
        k = header.index(name)
        csv_col = np.array([float(row[k]) for row in body])
        np.testing.assert_allclose(r["series"][name], csv_col, rtol=1e-6, atol=1e-9)
    # modes as names, as in the CSV
    k = header.index("drive_mode")
    assert list(r["series"]["drive_mode"]) == [row[k] for row in body]
    assert r["status"] == "completed" and r["verdict"]["unstable"] is False and r["verdict"]["since_s"] is None
    assert r["events"][0]["what"] == "brake locked"
    assert abs(r["events"][0]["state"]["yaw_rate_radps"] / 0.748 - 1.0) < 0.025  # Thuvesen (1997): 0.748 rad/s


def test_spin_out_verdict_and_status(examples):
    r = trackdyn.run(examples / "scenarios/speed_study_7mps.yaml", output_interval_s=0.1)
    assert r["status"] == "unstable"
    assert r["verdict"]["unstable"] is True
    assert 1.0 < r["verdict"]["since_s"] < 3.0
    assert r["verdict"]["indicator"] == "max_side_slip_deg" and r["verdict"]["indicator_max"] > 30.0
    since = r["verdict"]["since_s"]
    t, beta = r["series"]["t_s"], r["series"]["side_slip_deg"]
    assert np.all(np.abs(beta[t < since - 0.1]) < 30.0)  # the limit is first exceeded at since_s


def test_impossible_calibration_is_a_status_not_an_error(brake_turn):
    r = trackdyn.run(brake_turn, {"stationary_calibration.speed_mps": 6})
    assert r["status"] == "impossible" and "friction limit" in r["message"]
    assert r["series"] == {}
    with pytest.raises(trackdyn.ScenarioImpossible, match="friction limit"):
        trackdyn.Simulator(brake_turn, {"stationary_calibration.speed_mps": 6})


def test_columns_selection_and_bad_column(brake_turn):
    r = trackdyn.run(brake_turn, columns=["yaw_rate_radps"], output_interval_s=0.5)
    assert list(r["series"]) == ["t_s", "yaw_rate_radps"]
    with pytest.raises(trackdyn.ConfigError, match="no output 'nope'"):
        trackdyn.run(brake_turn, columns=["nope"])


def test_stationary_circle_kinematics(brake_turn):
    c = trackdyn.stationary_circle(brake_turn)
    assert c["status"] == "stable" and c["reason"] == ""
    assert abs(c["speed_mps"] - 4.0) < 1e-9
    assert abs(c["yaw_rate_radps"] * c["radius_m"] - c["speed_mps"]) < 1e-6  # v = r R on a circle
    assert c["stationary_brake_torque_Nm"] > 0 and c["engine_torque_Nm"] > 0


def test_ride_model_runs_with_its_own_columns(examples):
    r = trackdyn.run(examples / "scenarios/ride_grade_e_sandy_loam_60kmh.yaml", {"duration_s": 0.5})
    assert r["model"] == "ride" and r["status"] == "completed"
    assert r["units"]["hull_vertical_acceleration_mps2"] == "m/s^2"
    assert abs(r["series"]["t_s"][-1] - 0.5) < 1e-12


# ---------------------------------------------------------------- the step API

def test_simulator_stepping_matches_run(brake_turn):
    r = trackdyn.run(brake_turn, output_interval_s=0.1)
    sim = trackdyn.Simulator(brake_turn)
    with pytest.raises(RuntimeError, match="initialize"):
        sim.outputs()
    sim.initialize()
    names = [v["name"] for v in sim.output_variables]
    assert names == list(r["series"])[1:]
    t = r["series"]["t_s"]
    on_grid = np.abs(t / 0.1 - np.round(t / 0.1)) < 1e-9
    for k in np.nonzero(on_grid)[0][1:]:
        assert sim.advance_to(t[k])
        assert abs(sim.time - t[k]) < 1e-12
        y = sim.outputs()
        for name in ("yaw_rate_radps", "x_m", "side_slip_deg", "left_force_long_N"):
            ref = r["series"][name][k]
            assert abs(y[name] - ref) <= 1e-5 * (1.0 + abs(ref)), (name, t[k], y[name], ref)
        assert sim.output("speed_mps") == y["speed_mps"]
        assert sim.output_array()[names.index("speed_mps")] == y["speed_mps"]
    assert sim.status == "completed"
    assert abs(sim.events[0]["t_s"] - r["events"][0]["t_s"]) < 1e-9
    assert sim.mode == r["final_mode"]
    assert len(sim.state) == len(sim.state_variables)


def test_simulator_inputs_change_the_run(examples):
    sim = trackdyn.Simulator(examples / "scenarios/m113_steady_turn.yaml", {"contact.model": "track_module"})
    assert [v["name"] for v in sim.input_variables] == ["left_belt_speed_mps", "right_belt_speed_mps"]
    sim.initialize()
    assert sim.advance_to(4.0)
    turning = sim.output("yaw_rate_radps")
    assert turning > 0.5
    sim.set_input("left_belt_speed_mps", 2.0)
    sim.set_input("right_belt_speed_mps", 2.0)
    assert sim.advance_to(14.0)
    # equal belt speeds: straight running at the belt speed (no rolling resistance in this contact model)
    assert abs(sim.output("yaw_rate_radps")) < 1e-6
    assert abs(sim.output("speed_mps") - 2.0) < 1e-6
    sim.set_input("left_belt_speed_mps", float("nan"))  # back to the scenario's own schedule
    sim.set_input("right_belt_speed_mps", float("nan"))
    assert sim.advance_to(30.0)
    assert abs(sim.output("yaw_rate_radps") / turning - 1.0) < 0.01
    with pytest.raises(trackdyn.ConfigError, match="no such input"):
        sim.set_input("throttle", 1.0)


def test_simulator_cletrac_torques_set_every_step_equal_the_schedule(examples):
    # The brake applied at 0.5 s: once as the scenario's schedule, once set from Python before every 10 ms step.
    # The runs differ only in where the integrator steps (the file's breakpoint ends a step at 0.5 s, the
    # outside run is restarted there), so at a tight tolerance they agree closely (C++: StepApi tests).
    def scenario(brake):
        cletrac = {"turn": "left", "carrier_inertia_kgm2": 70, "brake_inertia_kgm2": 0.7, "planetary_ratio": 0.2,
                   "engine_side_ratio": 2.5, "track_side_ratio": 3.2, "drive_wheel_radius_m": 0.275,
                   "brake_factor": 1.4, "engine_torque_Nm": {"type": "constant", "value": 167.0},
                   "brake_torque_Nm": brake}
        return {"vehicle": "vehicles/gerbert_olsson_1982.yaml", "terrain": "terrain/gerbert_olsson_1982.yaml",
                "duration_s": 3, "initial": {"speed_mps": 4.0}, "load_transfer": "none",
                "integrator": {"relative_tolerance": 1e-11, "absolute_tolerance": 1e-12},
                "drive": {"type": "cletrac", "cletrac": cletrac}}
    scheduled = trackdyn.Simulator(scenario({"type": "step", "t0_s": 0.5, "before": 0.0, "after": 304.1}),
                                   base_dir=examples)
    outside = trackdyn.Simulator(scenario({"type": "constant", "value": 0.0}), base_dir=examples)
    assert [v["name"] for v in outside.input_variables] == ["engine_torque_Nm", "brake_torque_Nm"]
    scheduled.initialize()
    outside.initialize()
    for k in range(300):
        outside.set_input("brake_torque_Nm", 0.0 if k < 50 else 304.1)
        outside.set_input("engine_torque_Nm", 167.0)
        assert scheduled.advance_to((k + 1) / 100) and outside.advance_to((k + 1) / 100)
        a, b = scheduled.output("yaw_rate_radps"), outside.output("yaw_rate_radps")
        assert abs(a - b) <= 1e-8 * (1 + abs(a)), (k, a, b)
    assert scheduled.output("yaw_rate_radps") > 0.5
    assert [e["what"] for e in outside.events] == [e["what"] for e in scheduled.events]
    with pytest.raises(trackdyn.ConfigError, match="brake_torque_Nm"):
        outside.set_input("brake_torque_Nm", -1.0)


# ---------------------------------------------------------------- batches and threads

def test_run_batch_in_order_identical_whatever_the_thread_count(brake_turn):
    speeds = [3.0 + 0.25 * i for i in range(9)]
    ov = [{"initial.speed_mps": v} for v in speeds]
    one = trackdyn.run_batch([brake_turn] * len(speeds), ov, threads=1, output_interval_s=0.1)
    two = trackdyn.run_batch([brake_turn] * len(speeds), ov, threads=2, output_interval_s=0.1)
    allc = trackdyn.run_batch([brake_turn] * len(speeds), ov, output_interval_s=0.1)
    for v, a, b, c in zip(speeds, one, two, allc):
        assert a["inputs"]["scenario"]["initial"]["speed_mps"] == v
        s = trackdyn.run(brake_turn, {"initial.speed_mps": v}, output_interval_s=0.1)
        for name in s["series"]:
            assert same(a["series"][name], s["series"][name])
            assert same(b["series"][name], s["series"][name])
            assert same(c["series"][name], s["series"][name])
        assert a["events"] == b["events"] == s["events"]


def test_run_batch_reports_the_first_bad_scenario(brake_turn):
    ok = trackdyn.load_scenario(brake_turn)["scenario"]
    with pytest.raises(trackdyn.ConfigError, match=r"scenarios\[2\]: field 'duration_s'"):
        trackdyn.run_batch([brake_turn, brake_turn, dict(ok, duration_s=-1), dict(ok, duration_s=-2)], threads=2)
    with pytest.raises(ValueError, match="one per scenario"):
        trackdyn.run_batch([brake_turn] * 2, [{}], threads=2)


def test_long_calls_release_the_gil(brake_turn):
    """While run_batch works in C++, another Python thread keeps running (it could not with the GIL held)."""
    window = {}

    def work():
        window["start"] = time.perf_counter()
        # Long enough to tell (a few tenths of a second): with the forces, every sample needs them.
        trackdyn.run_batch([brake_turn] * 300, threads=1, columns=["yaw_rate_radps", "left_force_long_N"])
        window["end"] = time.perf_counter()

    ticks = []
    th = threading.Thread(target=work)
    th.start()
    while th.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    th.join()
    start, end = window["start"] + 0.02, window["end"] - 0.02
    assert end > start, "the batch was too quick to tell"
    inside = [t for t in ticks if start < t < end]
    assert len(inside) >= 5


def test_version_is_the_cmake_project_version():
    expected = os.environ.get("TRACKDYN_EXPECTED_VERSION")
    if not expected:
        pytest.skip("TRACKDYN_EXPECTED_VERSION not set")
    assert trackdyn.__version__ == expected


def test_help_shows_units():
    assert "rad/s" in trackdyn.run.__doc__ and "deg" in trackdyn.run.__doc__
    assert "m/s" in trackdyn.steady_sweep.__doc__
    assert " s" in trackdyn.Simulator.advance_to.__doc__
    assert pathlib.Path(trackdyn.__file__).name == "__init__.py"


# ---------------------------------------------------------------- sweeps

def _small_study(tmp_path, examples, extra=""):
    study = tmp_path / "study.yaml"
    study.write_text(
        f"name: small\nscenario: {examples / 'scenarios' / 'brake_turn_kb1.3.yaml'}\n"
        "sampling: grid\nparameters:\n"
        "  - {path: drive.cletrac.brake_factor, values: [1.3, 2.0]}\n"
        "  - {path: initial.speed_mps, values: [4.0, 7.0]}\n" + extra)
    return study


def test_sweep_table_matches_single_runs_of_its_cases(tmp_path, examples):
    r = trackdyn.sweep(_small_study(tmp_path, examples), threads=2)
    t = r["table"]
    assert list(t["case"]) == [0, 1, 2, 3]
    assert r["units"]["initial.speed_mps"] == "m/s"
    assert sum(r["status_counts"].values()) == 4
    assert t["status"].dtype.kind == "U" and t["yaw_rate_radps_final"].dtype == float
    for i in range(4):
        kb, v = t["drive.cletrac.brake_factor"][i], t["initial.speed_mps"][i]
        one = trackdyn.run(examples / "scenarios" / "brake_turn_kb1.3.yaml",
                           {"drive.cletrac.brake_factor": kb, "initial.speed_mps": v}, output_interval_s=0.0)
        assert t["status"][i] == one["status"]
        # The table holds the CSV's 7 significant digits.
        assert t["final_yaw_rate_radps"][i] == pytest.approx(one["final_state"]["yaw_rate_radps"], rel=1e-6, abs=1e-9)
        assert t["t_end_s"][i] == pytest.approx(one["t_end_s"], rel=1e-6)
    # Thread count does not change the table.
    r1 = trackdyn.sweep(_small_study(tmp_path, examples), threads=1)
    for name, col in t.items():
        assert same(col, r1["table"][name]), name


def test_sweep_writes_its_folder_and_bad_studies_raise(tmp_path, examples):
    out = tmp_path / "out"
    trackdyn.sweep(_small_study(tmp_path, examples), out=out, threads=1)
    assert (out / "sweep.csv").is_file() and (out / "sweep.json").is_file()
    bad = _small_study(tmp_path, examples, "  - {path: drive.cletrac.no_such_field, values: [1]}\n")
    with pytest.raises(trackdyn.ConfigError, match="no_such_field"):
        trackdyn.sweep(bad)
    with pytest.raises(ValueError):
        trackdyn.sweep(bad, plot=True)


def test_run_summary_equals_the_cli_summary(tmp_path, brake_turn, cli):
    r = trackdyn.run(brake_turn)
    subprocess.run([cli, "run", str(brake_turn), "--out", str(tmp_path / "o"), "-q"], check=True)
    import json
    s = json.load(open(tmp_path / "o" / "summary.json"))["summary"]
    assert set(r["summary"]) == set(s)
    for k, v in s.items():
        assert r["summary"][k] == pytest.approx(v, rel=1e-12), k


def test_sweep_plots_with_this_interpreter(tmp_path, examples):
    pytest.importorskip("matplotlib")
    out = tmp_path / "plotted"
    trackdyn.sweep(_small_study(tmp_path, examples), out=out, threads=1, plot=True)
    assert list(out.glob("*.png")), "no plot written"
