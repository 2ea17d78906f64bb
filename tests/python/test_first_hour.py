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


# ---------------------------------------------------------------- 5. every format a user writes is printable

@pytest.mark.parametrize("which,model,field", [
    ("soil", None, "k_phi"), ("vehicle", "ride", "ride.road_wheel_mass_kg"), ("half-vehicle", None, "half_vehicle_mass_kg"),
    ("drive", "planar", "type"),
    ("drive", "ride", "max_sprocket_speed_radps"), ("contact", None, "shear_cells.shear_modulus_m"),
    ("ground", None, "iso8608.iso_class"), ("road", None, "road_csv"), ("terrain", None, "friction_coefficient"),
])
def test_schema_prints_every_user_format(cli, which, model, field):
    args = ["schema", which] + (["--model", model] if model else [])
    p = subprocess.run([cli, *args], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert f"| `{field}` |" in p.stdout
    assert field in trackdyn.schema(which, model)


def test_schema_refuses_a_model_without_the_format_and_one_vehicle_serves_every_model(cli):
    p = subprocess.run([cli, "schema", "terrain", "--model", "ride"], capture_output=True, text=True)
    assert p.returncode == 2 and "ride model" in p.stderr and "terrain" in p.stderr
    planar = subprocess.run([cli, "schema", "vehicle"], capture_output=True, text=True).stdout
    ride = subprocess.run([cli, "schema", "vehicle", "--model", "ride"], capture_output=True, text=True).stdout
    assert planar == ride and "`mass_kg`" in ride and "`ride.jounce_travel_m`" in ride
    half = subprocess.run([cli, "schema", "half-vehicle"], capture_output=True, text=True).stdout
    assert "`half_vehicle_mass_kg`" in half and "`half_vehicle_mass_kg`" not in ride
    p = subprocess.run([cli, "schema", "soill"], capture_output=True, text=True)
    assert p.returncode == 2 and "soil" in p.stderr
    assert set(trackdyn.schemas()) >= {"vehicle", "terrain", "soil", "scenario", "study", "drive", "contact", "road"}


def test_a_vehicle_without_the_ride_group_given_to_the_ride_model_names_the_group_and_page(cli, examples):
    p = subprocess.run([cli, "run", examples / "scenarios/ride_grade_e_sandy_loam_60kmh.yaml",
                        "--set", "vehicle=../vehicles/cvrt.yaml"], capture_output=True, text=True)
    assert p.returncode == 2
    assert "cvrt.yaml: field 'ride': missing" in p.stderr and "trackdyn schema vehicle" in p.stderr
    assert "docs/ride.md" in p.stderr and "unknown field" not in p.stderr


def test_a_half_vehicle_file_given_to_steady_names_its_format(cli, examples):
    p = subprocess.run([cli, "steady", examples / "vehicles/li_tang_2015_half.yaml", "-n", "2"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "half-vehicle file of the ride model" in p.stderr and "unknown field" not in p.stderr


# ---------------------------------------------------------------- 7. Python habits

def test_one_track_functions_take_numpy_arrays():
    beta = np.array([[0.01, 0.3682], [1.0, 4.0]])
    x = trackdyn.track_force(beta)
    assert isinstance(x, np.ndarray) and x.shape == beta.shape
    np.testing.assert_allclose(x, beta * np.arcsinh(1 / np.abs(beta)), rtol=1e-14)
    np.testing.assert_allclose(trackdyn.slip_radius(x), beta, rtol=1e-10)
    m = trackdyn.slew_moment([0.0, 1.0])
    np.testing.assert_allclose(m, [0.5, (np.sqrt(2) - np.arcsinh(1)) / 2], rtol=1e-14)
    assert isinstance(trackdyn.track_force(0.5), float)


def test_unknown_names_raise_a_keyerror_with_did_you_mean(brake_turn):
    r = trackdyn.run(brake_turn, columns=["yaw_rate_radps"])
    with pytest.raises(KeyError, match="did you mean yaw_rate_radps"):
        r["series"]["yaw_rate"]
    with pytest.raises(trackdyn.UnknownName, match="did you mean"):
        r["seris"]
    sim = trackdyn.Simulator(brake_turn)
    sim.initialize()
    with pytest.raises(trackdyn.UnknownName, match="did you mean yaw_rate_radps"):
        sim.output("yaw_rate_rads")
    with pytest.raises(trackdyn.ConfigError, match="did you mean yaw_rate_radps"):
        trackdyn.run(brake_turn, columns=["yaw_rate_rad"])


def test_advance_to_an_earlier_time_names_the_argument(brake_turn):
    sim = trackdyn.Simulator(brake_turn)
    sim.initialize()
    sim.advance_to(1.0)
    with pytest.raises(trackdyn.ConfigError, match=r"advance_to\(t_s=0.5\).*current time 1 s") as e:
        sim.advance_to(0.5)
    assert "t_end" not in str(e.value)


def test_results_have_attributes_and_dataframes(brake_turn, examples):
    r = trackdyn.run(brake_turn, columns=["yaw_rate_radps", "side_slip_deg"])
    assert r.status == r["status"] == "completed" and r.series is r["series"]
    assert isinstance(r, dict) and "events" in dir(r)
    with pytest.raises(AttributeError, match="did you mean status"):
        r.stauts
    pandas = pytest.importorskip("pandas")
    df = r.to_dataframe()
    assert isinstance(df, pandas.DataFrame) and list(df.columns) == ["t_s", "yaw_rate_radps", "side_slip_deg"]
    assert len(df) == len(r.series["t_s"]) and df["yaw_rate_radps"].iloc[-1] == r.series["yaw_rate_radps"][-1]
    s = trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=[1.3, 2.0, 60.0], gradient_deg=25)
    sd = s.to_pandas()
    assert list(sd["status"]) == list(s.status) and len(sd) == 3 and "radius_m" in sd.columns


# ---------------------------------------------------------------- 8. schema honesty

def test_schema_says_which_choices_require_a_field_or_group(cli):
    s = trackdyn.schema("vehicle")
    assert "informative" not in s["track.shoe_width_m"]["doc"]
    assert s["track.shoe_width_m"]["required_by"] == "required with contact.model shear_cells or soft_soil, or with model ride"
    assert s["track.running_gear"]["type"] == "group"
    assert s["track.running_gear"]["required_by"] == "required with contact.model shear_cells or soft_soil, or with model ride"
    assert s["suspension"]["required_by"] == "required with load_transfer suspension, or with model ride"
    assert s["ride"]["required_by"] == "required with model ride"
    assert s["yaw_radius_of_gyration_m"]["required_by"] == "required with model planar"
    assert s["mass_kg"]["required_by"] == ""
    p = subprocess.run([cli, "schema", "vehicle"], capture_output=True, text=True)
    row = next(x for x in p.stdout.splitlines() if x.startswith("| `track.shoe_width_m`"))
    assert "required with contact.model shear_cells or soft_soil" in row
    assert any(x.startswith("| `suspension` | group |") and "load_transfer suspension" in x for x in p.stdout.splitlines())


@pytest.mark.parametrize("model", ["shear_cells", "soft_soil"])
def test_shoe_width_and_running_gear_are_required_by_the_shoe_models_naming_the_model(examples, model):
    m113 = examples / "scenarios/m113_steady_turn.yaml"  # contact: shear_cells
    ov = {"contact.model": model, "soil": "../soils/lete_sand.yaml"} if model == "soft_soil" else {}
    with pytest.raises(trackdyn.ConfigError,
                       match=rf"m113.yaml: field 'vehicle.track.shoe_width_m': not given, but required with contact.model {model}"):
        trackdyn.load_scenario(m113, {**ov, "vehicle.track.shoe_width_m": 0})
    with pytest.raises(trackdyn.ConfigError) as e:  # the CVR(T) file has no running gear
        trackdyn.load_scenario(m113, {**ov, "vehicle": "../vehicles/cvrt.yaml", "vehicle.track.shoe_width_m": 0.4})
    assert "vehicle.track.running_gear" in str(e.value) and f"required with contact.model {model}" in str(e.value)
    # the other contact models do not use them: no error for them
    r = trackdyn.load_scenario(m113, {"vehicle.track.shoe_width_m": 0, "contact.model": "track_module"})
    assert r["vehicle"]["track"]["shoe_width_m"] == 0.0


def test_the_suspension_group_is_required_by_load_transfer_suspension(examples, brake_turn):
    with pytest.raises(trackdyn.ConfigError,
                       match=r"field 'vehicle.suspension': missing group, required with load_transfer suspension"):
        trackdyn.load_scenario(examples / "scenarios/m113_steady_turn.yaml",
                               {"load_transfer": "suspension", "vehicle": "../vehicles/cvrt.yaml", "contact.model": "track_module"})
    assert trackdyn.load_scenario(brake_turn, {"load_transfer": "suspension"})["vehicle"]["suspension"]  # it has one
    with pytest.raises(trackdyn.ConfigError, match=r"yaw_radius_of_gyration_m': not given, but required with model planar"):
        trackdyn.load_scenario(brake_turn, {"vehicle.yaw_radius_of_gyration_m": 0})


# ---------------------------------------------------------------- 6. labels that do not lie

def test_echo_and_plot_titles_show_the_overrides(cli, brake_turn, tmp_path):
    out = tmp_path / "bt"
    p = subprocess.run([cli, "run", brake_turn, "--set", "drive.cletrac.brake_factor=1.5", "--out", out, "-q"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    echo = (out / "scenario.yaml").read_text()
    assert "kb = 1.3" in echo and "[with drive.cletrac.brake_factor=1.5]" in echo
    from trackdyn.plot import _common, _run
    title = _run._title(_common.Run.load(str(out)))
    assert "drive.cletrac.brake_factor=1.5" in title
    r = trackdyn.run(brake_turn, {"drive.cletrac.brake_factor": 1.5}, columns=["yaw_rate_radps"])
    assert "brake_factor=1.5" in _common.Run.load(r).label
    plain = subprocess.run([cli, "run", brake_turn, "--out", tmp_path / "plain", "-q"], capture_output=True, text=True)
    assert plain.returncode == 0 and "[with" not in (tmp_path / "plain" / "scenario.yaml").read_text()


def test_steady_header_states_speed_and_acceleration(cli, examples):
    p = subprocess.run([cli, "steady", examples / "vehicles/cvrt.yaml", "-n", "2", "--speed", "3", "--accel", "0.5"],
                       capture_output=True, text=True)
    assert p.returncode == 0 and "speed 3 m/s, acceleration 0.5 m/s^2" in p.stdout.splitlines()[1]


def test_steady_radius_chart_keeps_computed_radii_and_marks_validity(examples, tmp_path):
    from trackdyn.plot import _steady
    s = trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=[1.3, 2.5, 5.0], speed_mps=8)
    sw = _steady.Sweep(s)
    assert sw.beyond.tolist() == list(s["beyond_low_speed_validity"]) and sw.beyond.any()
    paths = trackdyn.plot.steady(s, tmp_path)
    assert any(p.endswith("radius_vs_steer_ratio.png") for p in paths)


def test_generic_plots_label_with_meanings_not_raw_names():
    from trackdyn.plot import _generic
    cols = [{"name": "wheel_1_load_N", "unit": "N", "doc": "force of the track on road wheel 1 (1 = front), + up"},
            {"name": "wheel_2_load_N", "unit": "N", "doc": "force of the track on road wheel 2 (1 = front), + up"}]
    assert "road wheel" in _generic._group_meaning(cols) and "wheel_1_load_N" not in _generic._group_meaning(cols)
    assert _generic._meaning(cols[0]).startswith("force of the track")


# ---------------------------------------------------------------- leftovers: steady.json, headers, -q, strict wording

def test_steady_json_lists_the_warnings_of_file_set_and_options(cli, examples, tmp_path):
    v = tmp_path / "v.yaml"
    v.write_text((examples / "vehicles/cvrt.yaml").read_text().replace("gauge_m: ", "gauge_m: 1000 # ", 1))
    p = subprocess.run([cli, "steady", v, "-n", "2", "--speed", "400", "--set", "vehicle.mass_kg=20",
                        "--out", tmp_path / "o", "-q"], capture_output=True, text=True)
    assert p.returncode in (0, 3), p.stderr
    w = json.loads((tmp_path / "o" / "steady.json").read_text())["warnings"]
    assert any("track.gauge_m" in x and "1000" in x for x in w)       # the file's value
    assert any("mass_kg" in x and "(--set)" in x for x in w)           # an override
    assert any("--speed" in x for x in w)                              # an option
    assert len(w) == 3, w                                              # each once, none repeated as (--set)
    assert p.stderr.count("warning:") == 3, p.stderr
    clean = subprocess.run([cli, "steady", examples / "vehicles/cvrt.yaml", "-n", "2", "--out", tmp_path / "c", "-q"],
                           capture_output=True, text=True)
    assert clean.returncode == 0 and json.loads((tmp_path / "c" / "steady.json").read_text())["warnings"] == []
    strict = subprocess.run([cli, "--strict", "steady", v, "-n", "2", "--out", tmp_path / "s", "-q"],
                            capture_output=True, text=True)
    assert strict.returncode == 2 and "track.gauge_m" in strict.stderr and "with --strict" in strict.stderr
    assert not (tmp_path / "s").exists() or not any((tmp_path / "s").iterdir())


def test_run_header_shows_the_overrides(cli, brake_turn):
    p = subprocess.run([cli, "run", brake_turn, "--set", "drive.cletrac.brake_factor=1.5", "--set", "duration_s=0.2"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[0] == ("trackdyn run: Brake turn, kb = 1.3 (Gerbert & Olsson) "
                                        "[with drive.cletrac.brake_factor=1.5, duration_s=0.2]")
    named = subprocess.run([cli, "run", brake_turn, "--set", "duration_s=0.2", "--set", "name=mine"],
                           capture_output=True, text=True)
    assert named.returncode == 0 and named.stdout.splitlines()[0] == "trackdyn run: mine"


@pytest.mark.parametrize("args", [
    ["study", "timestep", "{bt}", "--steps", "0.01", "--set", "duration_s=0.2"],
    ["study", "classic-divergence", "{sc}", "--belt-speeds", "1,0.1", "--time", "0.1"],
    ["stationary", "{bt}"],
])
def test_study_and_stationary_commands_accept_q(cli, examples, brake_turn, args):
    argv = [a.format(bt=brake_turn, sc=examples / "scenarios/shear_cells_step_steer_5mps.yaml") for a in args]
    loud = subprocess.run([cli, *argv], capture_output=True, text=True)
    assert loud.returncode == 0 and loud.stdout.strip(), loud.stderr
    for q in ("-q", "--quiet"):
        p = subprocess.run([cli, *argv, q], capture_output=True, text=True)
        assert p.returncode == 0 and p.stdout == "", (p.returncode, p.stdout, p.stderr)


def test_strict_messages_name_the_switch_the_caller_used(cli, brake_turn, tmp_path, examples):
    with pytest.raises(trackdyn.ConfigError) as e:
        trackdyn.run(brake_turn, {"vehicle.mass_kg": 20}, strict=True)
    assert "an error with strict=True" in str(e.value) and "--strict" not in str(e.value)
    with pytest.raises(trackdyn.ConfigError) as e:
        trackdyn.load_vehicle(examples / "vehicles/cvrt.yaml", {"track.gauge_m": 1600}, strict=True)
    assert "strict=True" in str(e.value) and "--strict" not in str(e.value)
    study = tmp_path / "study.yaml"
    study.write_text(f"scenario: {brake_turn}\nset: ['duration_s=0.2', 'vehicle.mass_kg=20']\n"
                     "sampling: list\nparameters: [{path: drive.cletrac.brake_factor}]\ncases: [{values: [1.3]}]\n")
    with pytest.raises(trackdyn.ConfigError) as e:
        trackdyn.sweep(study, strict=True)
    assert "strict=True" in str(e.value) and "--strict" not in str(e.value)
    p = subprocess.run([cli, "--strict", "run", brake_turn, "--set", "vehicle.mass_kg=20", "-q"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "an error with --strict" in p.stderr and "strict=True" not in p.stderr
