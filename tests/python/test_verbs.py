"""The verbs as a user runs them (issue 13's table, one test a row): a subprocess, its exit code, and
for a refusal, a bad value, a bad name or a bad file exactly one line on stderr and no traceback."""

import csv
import math
import os
import stat
import subprocess
import sys

import fmpy
import pytest

import stirling
from stirling import units

from support import FMU, ROOT


def verb(name, *args, out=None):
    """python -m stirling.NAME (what scripts/NAME launches) on the FMU under test."""
    cmd = [sys.executable, "-m", f"stirling.{name}", *args, "--fmu", str(FMU)]
    if out is not None:
        cmd += ["--out", str(out)]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)


def one_line_error(r, *words):
    """A refusal: non-zero exit, one line on stderr naming `words`, no traceback."""
    assert r.returncode != 0, r.stdout
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "Traceback" not in r.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def ssv(path, parameters):
    body = "\n".join(f'    <ssv:Parameter name="{n}"><ssv:{kind} value="{v}"{f" unit={chr(34)}{u}{chr(34)}" if u else ""}/>'
                     f"</ssv:Parameter>" for n, kind, v, u in parameters)
    path.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<ssv:ParameterSet xmlns:ssv='
                    '"http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="custom">\n'
                    f"  <ssv:Parameters>\n{body}\n  </ssv:Parameters>\n</ssv:ParameterSet>\n")
    return path


def test_speed_0_runs_and_reports_the_parasitic_leak(tmp_path):
    r = verb("run", "--set", "speed=0", "--stop-time", "0.2", out=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "at rest" in r.stdout.lower()
    # the net cooling at rest is minus the conduction leak (the only loss at rest)
    with (tmp_path / "omega.csv").open() as f:
        last = list(csv.DictReader(f))[-1]
    assert float(last["cycle.input_power (W)"]) == 0.0
    assert float(last["cycle.net_cooling_power (W)"]) < 0
    leak = next(line for line in r.stdout.splitlines() if "solid conduction" in line)
    assert f"{-1e3 * float(last['cycle.net_cooling_power (W)']):.2f} mW" in leak


def test_a_negative_speed_runs_backwards_like_any_other_run(tmp_path):
    """Issue 20: the period of a negative speed was inf, so the run was one 1 s step (2 rows) and
    the pV plot empty. Backwards it is the forward run's 72 steps a revolution, 30 revolutions."""
    r = verb("run", "--set", "speed[rpm]=-1800", out=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "-30.0 revolutions at -1800 rpm" in r.stdout
    with (tmp_path / "omega.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 30 * 72 + 1
    assert (tmp_path / "omega-pv.png").stat().st_size > 40_000  # a loop drawn (78 kB)


def test_a_value_the_fmu_refuses_is_its_reason_in_one_line(tmp_path):
    line = one_line_error(verb("run", "--set", "T_cold=2000", out=tmp_path), "T_cold", "maximum 1000")
    assert line.startswith("run: the FMU refused")


def test_a_value_that_is_not_a_number_is_one_line(tmp_path):
    one_line_error(verb("run", "--set", "T_cold=abc", out=tmp_path), "T_cold", "'abc' is not a number")


def test_set_takes_a_unit(tmp_path):
    r = verb("run", "--set", "speed[rpm]=1500", "--stop-time", "0.2", out=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "at 1500 rpm" in r.stdout
    one_line_error(verb("run", "--set", "speed[furlong]=3", out=tmp_path), "unknown unit 'furlong'", "rpm")


def test_a_run_of_no_time_says_there_is_nothing_to_average(tmp_path):
    one_line_error(verb("run", "--stop-time", "0", out=tmp_path), "nothing to average")
    assert not (tmp_path / "omega.csv").exists() and not (tmp_path / "omega-pv.png").exists()


def test_a_long_run_writes_what_output_and_interval_choose(tmp_path):
    r = verb("run", "--stop-time", "60", out=tmp_path)
    assert r.returncode == 0, r.stderr
    size = (tmp_path / "omega.csv").stat().st_size
    assert size < 5e6, f"{size / 1e6:.0f} MB by default"
    with (tmp_path / "omega.csv").open() as f:
        rows = list(csv.reader(f))
    assert len(rows) <= 20_000 + 2 and float(rows[-1][0]) == pytest.approx(60.0)
    r = verb("run", "--stop-time", "2", "--output", "pressure", "cycle.COP", "--interval", "0.1", out=tmp_path)
    assert r.returncode == 0, r.stderr
    with (tmp_path / "omega.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time (s)", "pressure (Pa)", "cycle.COP (-)"]
    assert [float(x[0]) for x in rows[1:]] == pytest.approx([0.1 * k for k in range(21)])
    one_line_error(verb("run", "--output", "no_such_output", out=tmp_path), "no variable 'no_such_output'")


def test_a_1_kw_machine_reads_in_w_and_cm3(tmp_path):
    r = verb("run", "--preset", "ppg102", "--stop-time", "0.1", out=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "net cooling power 995.34 W," in r.stdout
    budget = r.stdout.split("Energy budget")[1].split("Exergy budget")[0]
    assert "(averages over the last revolution, W)" in budget and " mW" not in budget and " kW" not in budget
    # the pV plot's volumes: cm³ for the PPG-102 (up to 330 cm³), mm³ for OMEGA (up to 380 mm³)
    assert units.for_magnitude("m3", [3.3e-4]).label == "cm³"
    assert units.for_magnitude("m3", [3.8e-7]).label == "mm³"
    # and a sweep's axes and CSV
    r = verb("sweep", "--preset", "ppg102", "--x", "mean_pressure[MPa]=2,2.5", out=tmp_path)
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "ppg102-mean_pressure.csv").read_text().splitlines()[0]
    assert "cycle.net_cooling_power (W)" in header, header


def test_a_1_w_machine_reads_in_mw(tmp_path):
    r = verb("run", "--stop-time", "0.1", out=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "net cooling power 80.29 mW, input power 1357.90 mW" in r.stdout
    assert "(averages over the last revolution, mW)" in r.stdout


def test_help_names_the_verb_and_does_not_build_the_fmu(tmp_path):
    # A cargo that fails and leaves a mark: a build would show.
    fake = tmp_path / "bin"
    fake.mkdir()
    mark = tmp_path / "cargo-ran"
    (fake / "cargo").write_text(f"#!/bin/sh\ntouch {mark}\nexit 1\n")
    (fake / "cargo").chmod(stat.S_IRWXU)
    env = dict(os.environ, PATH=f"{fake}:{os.environ['PATH']}")
    for name in ("run", "sweep", "reproduce", "cooldown", "calibrate", "docs"):
        r = subprocess.run([str(ROOT / "scripts" / name), "--help"], capture_output=True, text=True, env=env,
                           cwd=ROOT, timeout=300)
        assert r.returncode == 0, r.stderr
        assert r.stdout.startswith(f"usage: scripts/{name} "), r.stdout[:80]
        assert ".py" not in r.stdout.splitlines()[0]
    assert not mark.exists(), "--help built the FMU"


def test_a_preset_without_an_input_falls_back_to_the_fmus_start_value(tmp_path):
    path = ssv(tmp_path / "custom.ssv", [("T_cold", "Real", "80", None)])
    r = verb("run", "--preset", str(path), "--stop-time", "0.1", out=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "T_cold 80 K, T_hot 290 K" in r.stdout


def test_an_ssv_unit_attribute_is_converted_to_si(tmp_path):
    path = ssv(tmp_path / "custom.ssv", [("speed", "Real", "2000", "rpm"), ("displacer.gap", "Real", "120", "um")])
    values = stirling.start_values(path)
    assert values["speed"] == pytest.approx(2000 * math.pi / 30)
    assert values["displacer.gap"] == pytest.approx(120e-6)
    r = verb("run", "--preset", str(path), "--stop-time", "0.3", out=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "10.0 revolutions at 2000 rpm" in r.stdout
    bad = ssv(tmp_path / "bad.ssv", [("speed", "Real", "2000", "furlongs")])
    one_line_error(verb("run", "--preset", str(bad), out=tmp_path), "speed", "unknown unit 'furlongs'")


def test_a_shipped_preset_becomes_fmpy_start_values():
    values = stirling.start_values("ppg102")
    assert values["gas"] == 1 and values["kinematics"] == 4  # helium, beta_crank: their values
    result = fmpy.simulate_fmu(str(FMU), stop_time=0.05, step_size=0.05 / 50, start_values=values,
                               output=["cycle.net_cooling_power"])
    assert result["cycle.net_cooling_power"][-1] == pytest.approx(995.34, abs=0.01)


@pytest.mark.parametrize("args,words", [
    (["--preset", "nosuch"], ["no preset 'nosuch'", "ppg102"]),
    (["--set", "no_such=1"], ["no variable 'no_such'"]),
    (["--set", "cycle.COP=1"], ["output", "only parameters and inputs"]),
    (["--set", "T_cold"], ["NAME=VALUE"]),
    (["--stop-time", "x"], ["--stop-time"]),
    (["--no-such-option"], ["unrecognized arguments"]),
])
def test_bad_names_and_arguments_are_one_line(tmp_path, args, words):
    one_line_error(verb("run", *args, out=tmp_path), *words)


def test_a_bad_file_is_one_line(tmp_path):
    (tmp_path / "broken.ssv").write_text("<ssv:ParameterSet")
    one_line_error(verb("run", "--preset", str(tmp_path / "broken.ssv"), out=tmp_path), "broken.ssv", "XML")
    path = ssv(tmp_path / "typo.ssv", [("T_cld", "Real", "80", None)])
    one_line_error(verb("run", "--preset", str(path), out=tmp_path), "typo.ssv", "T_cld", "T_cold")
    r = subprocess.run([sys.executable, "-m", "stirling.run", "--fmu", str(tmp_path / "missing.fmu")],
                       capture_output=True, text=True, cwd=ROOT)
    one_line_error(r, "missing.fmu")


@pytest.mark.parametrize("name,args,words", [
    ("sweep", ["--x", "T_cold[furlong]=1:2:3"], ["unknown unit 'furlong'"]),
    ("sweep", ["--x", "T_cold=1:a:3"], ["FROM and TO must be numbers"]),
    ("sweep", ["--x", "pressure=1:2:3"], ["output", "not a parameter or input"]),
    ("sweep", ["--x", "T_cold=60:90:3", "--output", "T_hot"], ["not an output"]),
    ("sweep", ["--x", "T_cold=60:90:3", "--workers", "0"], ["--workers"]),
    ("reproduce", ["--engine", "nosuch"], ["--engine"]),
    ("cooldown", ["--stop-time", "0"], ["--stop-time"]),
])
def test_the_other_verbs_refuse_in_one_line(tmp_path, name, args, words):
    one_line_error(verb(name, *args, out=tmp_path), *words)


def test_sweep_ranges_take_units(tmp_path):
    r = verb("sweep", "--x", "displacer.gap[um]=100,160", "--output", "cycle.net_cooling_power[mW]", "--serial",
             out=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = (tmp_path / "omega-displacer.gap.csv").read_text().splitlines()
    assert lines[0] == "displacer.gap (µm),cycle.net_cooling_power (mW)"
    assert [float(x.split(",")[0]) for x in lines[1:]] == [100.0, 160.0]
    assert float(lines[2].split(",")[1]) == pytest.approx(80.29, abs=0.01)


def test_debug_shows_the_traceback(tmp_path):
    r = verb("run", "--set", "T_cold=abc", "--debug", out=tmp_path)
    assert r.returncode != 0 and "Traceback" in r.stderr


def test_a_notice_is_shown_and_the_point_simulated(tmp_path):
    """The FMU logs a notice (fmi2OK, category logNoticeRange) when T_cold leaves the helium
    fits' range: `run` prints it and finishes, `sweep` keeps the point and names the notice in
    the CSV row and in its summary line."""
    r = verb("run", "--set", "T_cold=30", "--stop-time", "0.05", out=tmp_path)
    assert r.returncode == 0, r.stderr
    notices = [line for line in r.stdout.splitlines() if line.startswith("FMU notice:")]
    assert len(notices) == 1 and "T_cold = 30 K" in notices[0] and "40..350 K" in notices[0], r.stdout
    r = verb("sweep", "--x", "T_cold=30,80", "--output", "cycle.net_cooling_power", "--serial", out=tmp_path)
    assert r.returncode == 0, r.stderr
    rows = list(csv.reader((tmp_path / "omega-T_cold.csv").open()))
    assert rows[0][-1] == "FMU messages"
    assert "40..350 K" in rows[1][-1] and rows[2][-1] == "", rows
    assert math.isfinite(float(rows[1][1]))
    assert "FMU notice at 1 of 2 points, e.g. at T_cold = 30" in r.stdout, r.stdout
