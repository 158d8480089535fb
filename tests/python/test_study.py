"""Parameter studies through the FMU (stirling.study, stirling.reproduction and the scripts/sweep
and scripts/reproduce front ends): a Dask sweep equals the serial one bit for bit, a reused FMU
instance equals a fresh one, and the optima land where the model puts them (model reference
§13.3)."""

import gc
import json
import math
import subprocess
import sys

import fmpy
import numpy as np
import pytest

from support import FMU, ROOT

from stirling import fmu, reproduction, study

OUTPUTS = fmu.cycle_names()


def small_sweep():
    return study.points("omega", study.grid(T_cold=[60.0, 77.0, 90.0], speed=[120.0, 188.49555921538757, 300.0],
                                            **{"displacer.gap": [1.0e-4, 1.6e-4]}), fmu_path=FMU)


def test_a_sweep_on_a_two_worker_local_cluster_equals_the_serial_sweep():
    values = small_sweep()
    with study.Runner(engine="serial", fmu_path=FMU) as runner:
        serial = runner.evaluate(values, OUTPUTS, progress=False)
    with study.Runner(workers=2, engine="local", fmu_path=FMU) as runner:
        assert len(runner.client.scheduler_info()["workers"]) == 2
        parallel = runner.evaluate(values, OUTPUTS, progress=False)
        extracted = runner.client.run(lambda: len(study._extracted))
    assert sum(extracted.values()) >= 1, "the workers ran the points"
    assert parallel == serial, "identical (==), not merely close"
    assert all("error" not in r for r in serial)
    # and the sweep varies: 18 distinct points
    assert len({r["cycle.net_cooling_power"] for r in serial}) == len(values)


def test_a_reused_instance_gives_what_a_fresh_fmpy_simulation_gives():
    package = study.Package.load(FMU)
    a, b = study.points("omega", [{"T_cold": 65.0, "phase_shift": 1.4}, {"speed": 400.0, "mean_pressure": 1.0e6}],
                        fmu_path=FMU)
    first = study.evaluate_point(package, a, OUTPUTS)
    study.evaluate_point(package, b, OUTPUTS)
    again = study.evaluate_point(package, a, OUTPUTS)
    assert again == first
    period = 2 * math.pi / a["speed"]
    fresh = fmpy.simulate_fmu(str(FMU), start_time=0.0, stop_time=2 * period, step_size=period,
                              output_interval=period, start_values=a, output=OUTPUTS)[-1]
    assert {n: float(fresh[n]) for n in OUTPUTS} == first


def test_one_communication_step_a_revolution_gives_the_steady_cycle():
    """The FMU integrates at `substeps` internally: 1 step per revolution over 2 revolutions equals
    36 steps per revolution over 4 (the cycle averages of the last revolution)."""
    package = study.Package.load(FMU)
    (values,) = study.points("omega", [{"T_cold": 70.0}], fmu_path=FMU)
    one = study.evaluate_point(package, values, OUTPUTS, revolutions=2, steps_per_revolution=1)
    many = study.evaluate_point(package, values, OUTPUTS, revolutions=4, steps_per_revolution=36)
    for n in OUTPUTS:
        assert one[n] == pytest.approx(many[n], rel=1e-9, abs=1e-15), n


def test_a_refused_point_is_a_row_with_the_reason():
    package = study.Package.load(FMU)
    (values,) = study.points("omega", [{"displacer.gap": -1.0}], fmu_path=FMU)
    row = study.evaluate_point(package, values, ["cycle.COP"])
    assert math.isnan(row["cycle.COP"]) and "displacer.gap" in row["error"]
    # the next point on the same worker is unaffected
    (good,) = study.points("omega", [{}], fmu_path=FMU)
    assert 0.05 < study.evaluate_point(package, good, ["cycle.COP"])["cycle.COP"] < 0.07


def test_a_study_instance_keeps_its_messages_while_other_instances_come_and_go():
    """fmpy routes an FMI 2 logger through one proxy per process that the latest instance takes
    over: the study's long-lived instance must log through its own callback, or its refusals
    reach a later instance's freed one (a segfault in the whole suite, a missing reason here)."""
    package = study.Package.load(FMU)
    (bad,) = study.points("omega", [{"displacer.gap": -1.0}], fmu_path=FMU)
    (good,) = study.points("omega", [{}], fmu_path=FMU)
    study.evaluate_point(package, good, ["cycle.COP"])  # the instance this thread keeps
    md = fmpy.read_model_description(str(FMU))
    other = fmpy.instantiate_fmu(fmpy.extract(str(FMU)), md, "CoSimulation", logger=lambda *a: None)
    other.freeInstance()
    del other
    gc.collect()
    row = study.evaluate_point(package, bad, ["cycle.COP"])
    assert "displacer.gap" in row["error"] and "below its minimum" in row["error"]
    fmu._repoint_fmpy_log_proxy()  # fmpy's proxy still names the freed logger


def test_an_fmpy_run_after_one_with_a_logger_of_ours_logs_safely():
    """After stirling.fmu.simulate (its logger freed with the run), a plain fmpy run whose FMU
    logs goes through fmpy's C proxy: the message must reach a live logger (fmpy's printer).
    Before the proxy was repointed this process died (SIGSEGV here, SIGILL in the suite); in a
    subprocess, so that a crash is this test's failure."""
    script = f"""
import gc, fmpy
from stirling import fmu
fmu.simulate(fmu.start_values("omega", {{}}), 0.01, 0.01, ["cycle.COP"], fmu={str(FMU)!r})
gc.collect()
try:
    fmpy.simulate_fmu({str(FMU)!r}, stop_time=0.01, step_size=0.01, start_values={{"displacer.gap": -1.0}})
except Exception as e:
    print("raised", type(e).__name__)
"""
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, (r.returncode, r.stderr[-2000:])
    assert "'displacer.gap' (vr 14) = -1 refused: below its minimum" in r.stdout, r.stdout
    assert "raised FMICallException" in r.stdout, r.stdout


def test_the_parabola_refines_an_optimum_between_samples():
    x = np.linspace(0, 10, 11)
    e = study.extremum(x, -(x - 4.3) ** 2 + 2, "max")
    assert e["x"] == pytest.approx(4.3, abs=1e-12) and e["y"] == pytest.approx(2.0, abs=1e-12)
    assert study.extremum(x, x, "max") == {"best_sample_x": 10.0, "at_edge": True, "x": 10.0, "y": 10.0}


def test_the_optima_land_where_the_model_puts_them():
    """Model reference §13.3: clearance 140-175 µm, cooling-optimal phase 80-92°, least input power at a
    piston diameter/stroke of 0.5-2 (a quick, coarser version of scripts/reproduce)."""
    with study.Runner(engine="serial", fmu_path=FMU) as runner:
        data = reproduction.run(runner, quick=True, progress=False)
    o = reproduction.summary_optima(reproduction.optima(data["sweeps"]))
    assert 140 <= o["optimum_clearance_um"] <= 175, o
    assert 80 <= o["optimum_phase_cooling_deg"] <= 92, o
    assert 80 <= o["optimum_phase_cop_deg"] <= 92, o
    assert 0.5 <= o["optimum_diameter_stroke_ratio"] <= 2, o
    # the one the paper's 80° is not reproduced for (model reference §13.3: near 91°)
    assert 88 <= o["max_input_phase_deg"] <= 94, o
    # the paper's OMEGA budget (the calibration targets) and Table 3 totals
    assert data["omega"]["cycle.net_cooling_power"] == pytest.approx(0.0805, rel=0.02)
    table = {r["term"]: r for r in reproduction.table3(data["ppg102"])}
    assert abs(table["total mechanical power"]["difference_percent"]) < 3
    assert abs(table["net cooling power"]["difference_percent"]) < 5


def run_script(name, *args):
    return subprocess.run([sys.executable, "-m", f"stirling.{name}", *args, "--fmu", str(FMU)],
                          capture_output=True, text=True, cwd=ROOT)


def test_scripts_sweep_writes_a_csv_and_the_plots(tmp_path):
    r = run_script("sweep", "--x", "T_cold=60:90:4", "--y", "speed[rpm]=1200,2400", "--set", "T_hot=300",
                   "--output", "cycle.net_cooling_power[W]", "cycle.COP", "--serial", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    lines = (tmp_path / "omega-T_cold-speed.csv").read_text().splitlines()
    assert lines[0] == "T_cold (K),speed (rpm),cycle.net_cooling_power (W),cycle.COP (-)"
    assert len(lines) == 1 + 8
    assert lines[1].split(",")[:2] == ["60", "1200"]
    assert (tmp_path / "omega-T_cold-speed-lines.png").stat().st_size > 10_000
    assert (tmp_path / "omega-T_cold-speed-map.png").stat().st_size > 10_000
    # the values are what the study functions give for the same point
    (values,) = study.points("omega", [{"T_cold": 60.0, "speed": 1200 * math.pi / 30, "T_hot": 300.0}], fmu_path=FMU)
    row = study.evaluate_point(study.Package.load(FMU), values, ["cycle.net_cooling_power"])
    assert float(lines[1].split(",")[2]) == pytest.approx(row["cycle.net_cooling_power"], rel=1e-9)


def test_scripts_reproduce_writes_the_report(tmp_path):
    r = run_script("reproduce", "--serial", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    for n in ["04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14"]:
        assert (tmp_path / f"fig{n}.png").stat().st_size > 10_000, n
        assert (tmp_path / f"fig{n}.csv").exists(), n
    assert (tmp_path / "table3.csv").exists() and (tmp_path / "table3.png").exists()
    summary = json.loads((tmp_path / "summary.json").read_text())
    for key in ["optimum_clearance_um", "optimum_phase_cooling_deg", "optimum_phase_cop_deg", "max_input_phase_deg",
                "optimum_diameter_stroke_ratio", "omega_budget", "ppg102_table3"]:
        assert key in summary, key
    assert 140 <= summary["optimum_clearance_um"] <= 175
    for sweep in reproduction.sweeps():
        assert len(sweep.values) >= 21, sweep.key
    report = (tmp_path / "report.md").read_text()
    assert report.count("![Fig.") == 11 and "![Table 3]" in report
    assert "wall time" in r.stdout


def test_the_auto_engine_stays_serial_when_a_cluster_would_not_pay_and_says_why():
    values = small_sweep()
    with study.Runner(fmu_path=FMU) as runner:  # engine "auto"
        rows = runner.evaluate(values, ["cycle.COP"], progress=False)
        assert runner.client is None, "18 points of well under a millisecond do not pay a cluster's start-up"
        assert "less than its" in runner.description and "start-up" in runner.description
    with study.Runner(engine="serial", fmu_path=FMU) as runner:
        assert runner.evaluate(values, ["cycle.COP"], progress=False) == rows
