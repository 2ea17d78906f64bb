"""`python -m trackdyn` (the CLI from the package) and trackdyn.plot on results and output folders."""
import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import trackdyn
import trackdyn.plot
from trackdyn.plot import _references


def python_m(*args, cwd=None):
    env = dict(os.environ)
    if os.environ.get("TRACKDYN_PYTHONPATH"):
        env["PYTHONPATH"] = os.environ["TRACKDYN_PYTHONPATH"]
    return subprocess.run([sys.executable, "-m", *args], capture_output=True, text=True, env=env, cwd=cwd)


def test_python_m_trackdyn_is_the_cli(tmp_path, brake_turn):
    h = python_m("trackdyn", "--help")
    assert h.returncode == 0 and "steady" in h.stdout and "run" in h.stdout
    out = tmp_path / "bt"
    r = python_m("trackdyn", "run", str(brake_turn), "--out", str(out), "--plot", "-q")
    assert r.returncode == 0, r.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["events"][0]["what"] == "brake locked"
    for png in ("trajectory", "yaw_rate", "forces", "drive"):
        assert (out / f"{png}.png").stat().st_size > 10000
    bad = python_m("trackdyn", "run", str(brake_turn), "--set", "drive.cletrac.brake_factor=0")
    assert bad.returncode == 2 and "brake_factor" in bad.stderr
    spin = python_m("trackdyn", "run", str(brake_turn.parent / "speed_study_7mps.yaml"), "-q")
    assert spin.returncode == 3


def test_plots_from_results_in_memory(tmp_path, examples):
    spin = trackdyn.run(examples / "scenarios/speed_study_7mps.yaml", output_interval_s=0.05)
    paths = trackdyn.plot.run(spin, tmp_path / "spin")
    assert sorted(os.path.basename(p) for p in paths) == ["drive.png", "forces.png", "trajectory.png", "yaw_rate.png"]
    assert all(os.path.getsize(p) > 10000 for p in paths)
    with pytest.raises(ValueError, match="out_dir"):
        trackdyn.plot.run(spin)
    sweep = trackdyn.steady_sweep(examples / "vehicles/cvrt.yaml", steer_ratios=[1.3, 1.5, 2, 3, 5, 7.5])
    paths = trackdyn.plot.steady(sweep, tmp_path / "steady")
    assert len(paths) == 6 and all(os.path.getsize(p) > 10000 for p in paths)
    ride = trackdyn.run(examples / "scenarios/ride_grade_e_sandy_loam_60kmh.yaml", {"duration_s": 0.5})
    paths = trackdyn.plot.generic(ride, tmp_path / "ride")
    assert "overview.png" in [os.path.basename(p) for p in paths]


def test_plots_from_cli_folders(tmp_path, examples, cli):
    scen = examples / "scenarios"
    subprocess.run([cli, "run", str(scen / "brake_turn_kb1.3.yaml"), str(scen / "brake_turn_kb1.5.yaml"), "--out",
                    str(tmp_path / "cmp"), "-q"], check=True)
    paths = trackdyn.plot.run([tmp_path / "cmp/brake_turn_kb1.3", tmp_path / "cmp/brake_turn_kb1.5"],
                              compare=tmp_path / "cmp")
    assert (tmp_path / "cmp/comparison_yaw_rate.png").exists() and len(paths) == 10
    subprocess.run([cli, "study", "timestep", str(scen / "brake_turn_kb1.3.yaml"), "--steps", "0.01,0.003", "--out",
                    str(tmp_path / "ts")], check=True, capture_output=True)
    paths = trackdyn.plot.timestep(tmp_path / "ts")
    assert [os.path.basename(p) for p in paths] == ["yaw_rate_vs_step.png", "cpu_vs_step.png"]
    subprocess.run([cli, "steady", str(examples / "vehicles/cvrt.yaml"), "--steer-ratio", "1.3:7.5:0.5", "--out",
                    str(tmp_path / "st"), "-q"], check=True)
    assert len(trackdyn.plot.steady(tmp_path / "st")) == 6  # charts from the library when the CSVs are absent


def test_published_values_only_for_the_unchanged_bundled_scenario(brake_turn):
    bundled = trackdyn.load_scenario(brake_turn)
    name, vehicle = bundled["scenario"]["name"], bundled["vehicle"]["name"]
    refs = _references.lookup(name, vehicle, [])
    assert [v for v, _ in refs["yaw_rate_at_full_braking_radps"]] == [0.748, 0.757]
    assert _references.lookup(name, vehicle, ["drive.cletrac.brake_factor=1.5"]) == {}
    assert _references.lookup(name, "My own tank", []) == {}
    assert _references.lookup("My brake turn", vehicle, []) == {}


def test_titles_use_the_users_names(tmp_path, examples, brake_turn):
    sc = trackdyn.load_scenario(brake_turn)
    sc["scenario"]["name"] = "My brake turn"
    sc["scenario"]["vehicle"] = dict(sc["vehicle"], name="My own tank")
    sc["scenario"]["terrain"] = sc["terrain"]
    r = trackdyn.run(sc["scenario"], output_interval_s=0.1)
    from trackdyn.plot._common import Run
    run = Run.load(r)
    assert run.name == "My brake turn" and run.vehicle_name == "My own tank"
    assert _references.lookup(run.name, run.vehicle_name, run.overrides) == {}
    assert len(trackdyn.plot.run(r, tmp_path)) == 4


def test_cell_maps_plot_from_a_cli_folder(tmp_path, examples, cli):
    out = tmp_path / "maps"
    subprocess.run([cli, "run", str(examples / "scenarios/shear_cells_step_steer_10mps.yaml"), "--out", str(out),
                    "--cell-maps", "2", "-q"], check=True)
    paths = trackdyn.plot.cells(out)
    assert [os.path.basename(p) for p in paths] == ["cells_t2.png"] and os.path.getsize(paths[0]) > 10000


def test_rut_map_from_a_result_and_from_a_cli_folder(tmp_path, examples, cli):
    """A soft-soil run's terrain memory: the result's memory_maps and rut_map.csv hold the same nodes, as
    deep as the deepest sinkage the tracks reported; both draw rut_map.png."""
    scen = examples / "scenarios/soft_m113_lete_sand_steady_turn.yaml"
    r = trackdyn.run(scen, {"duration_s": 3})
    ruts = r["memory_maps"]["rut_map"]
    assert set(ruts) == {"X_m", "Y_m", "rut_depth_m", "max_pressure_Pa"}
    n = len(ruts["X_m"])
    assert n > 100 and all(len(v) == n for v in ruts.values())
    deepest = max(np.nanmax(r["series"]["left_sinkage_max_m"]), np.nanmax(r["series"]["right_sinkage_max_m"]))
    assert abs(ruts["rut_depth_m"].max() - deepest) <= 5e-3 * deepest
    assert "rut_map.png" in [os.path.basename(p) for p in trackdyn.plot.run(r, tmp_path / "py")]
    out = tmp_path / "cli"
    subprocess.run([cli, "run", str(scen), "--set", "duration_s=3", "--out", str(out), "--plot", "-q"], check=True)
    with open(out / "rut_map.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == n
    np.testing.assert_allclose([float(x["rut_depth_m"]) for x in rows], ruts["rut_depth_m"], rtol=1e-6, atol=1e-12)
    assert os.path.getsize(out / "rut_map.png") > 10000
    assert trackdyn.run(examples / "scenarios/m113_steady_turn.yaml", {"duration_s": 1})["memory_maps"] == {}
