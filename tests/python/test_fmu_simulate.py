"""The FMU as users run it: fmpy validate, fmpy.simulate_fmu, the step independence of the cycle
averages, and agreement with the Rust library's steady cycle (examples/cycle.rs)."""

import json
import math
import subprocess
from functools import lru_cache

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from support import CYCLE, ENUMS, FMU, OUTPUTS, ROOT, VARS, preset

PRESETS = ["omega", "omega-uncalibrated", "ppg102"]


def test_fmpy_validate_finds_no_problem():
    assert validate_fmu(str(FMU)) == []
    cli = subprocess.run(
        [__import__("sys").executable, "-m", "fmpy", "validate", str(FMU)],
        capture_output=True,
        text=True,
    )
    assert cli.returncode == 0 and "No problems found" in cli.stdout, cli.stdout + cli.stderr


def test_simulate_one_second_of_the_omega_cooler():
    r = simulate_fmu(str(FMU), stop_time=1.0, output=OUTPUTS)
    assert r["time"][0] == 0.0 and r["time"][-1] == pytest.approx(1.0)
    assert len(r) == 101, "the default experiment's 0.01 s step"
    for name in OUTPUTS:
        assert np.all(np.isfinite(r[name])), name
    last = r[-1]
    # 1800 rpm for 1 s
    assert last["revolutions"] == pytest.approx(30.0, rel=1e-12)
    assert last["cycle.COP"] == pytest.approx(last["cycle.net_cooling_power"] / last["cycle.input_power"], rel=1e-12)
    # steady state: the running totals are the cycle averages times the time
    assert last["energy.input"] == pytest.approx(last["cycle.input_power"] * 1.0, rel=1e-9)
    assert last["energy.net_cooling"] == pytest.approx(last["cycle.net_cooling_power"] * 1.0, rel=1e-9)
    # the calibrated OMEGA cooler: about 80 mW of net cooling for 1.35 W (model reference §13.2)
    assert 0.06 < last["cycle.net_cooling_power"] < 0.10
    assert 1.0 < last["cycle.input_power"] < 1.7
    # the pressure oscillates within the cycle's range
    assert r["pressure"].min() < 6e5 < r["pressure"].max()


def cycle_after(revolutions, steps_per_revolution, start_values=None, input=None):
    speed = (start_values or {}).get("speed", VARS["speed"].start)
    period = 2 * math.pi / float(speed)
    r = simulate_fmu(
        str(FMU),
        start_time=0.0,
        stop_time=revolutions * period,
        step_size=period / steps_per_revolution,
        output_interval=period / steps_per_revolution,
        start_values=start_values or {},
        input=input,
        output=CYCLE,
    )
    return {n: r[n][-1] for n in CYCLE}


def relative(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300) if a != b else 0.0


def test_cycle_averages_do_not_depend_on_the_communication_step():
    one = cycle_after(5, 1)
    many = cycle_after(5, 72)
    worst = max(relative(one[n], many[n]) for n in CYCLE)
    assert worst <= 1e-3, {n: (one[n], many[n]) for n in CYCLE if relative(one[n], many[n]) > 1e-3}
    # and a step that is no divisor of a revolution
    odd = cycle_after(5, 7.3)
    assert max(relative(one[n], odd[n]) for n in CYCLE) <= 1e-3


def test_step_independence_holds_at_another_operating_point_and_preset():
    values = dict(preset("ppg102"))
    one = cycle_after(4, 1, values)
    many = cycle_after(4, 72, values)
    assert max(relative(one[n], many[n]) for n in CYCLE) <= 1e-3


def test_a_driven_crank_angle_gives_the_integrated_result():
    speed = float(VARS["speed"].start)
    period = 2 * math.pi / speed
    t = np.linspace(0.0, 4 * period, 401)
    signal = np.array(list(zip(t, speed * t)), dtype=[("time", np.float64), ("crank_angle", np.float64)])
    driven = cycle_after(3, 72, {"crank_angle_source": ENUMS["CrankAngleSource"]["input"]}, input=signal)
    integrated = cycle_after(3, 72, {"crank_angle_source": ENUMS["CrankAngleSource"]["integrated"]})
    assert max(relative(driven[n], integrated[n]) for n in CYCLE) <= 1e-9


@lru_cache(maxsize=None)
def library_cycle(name):
    """The Rust library's steady cycle of a preset (examples/cycle.rs), as JSON."""
    out = subprocess.run(
        ["cargo", "run", "--release", "--quiet", "--features", "calibration", "--example", "cycle", "--", name],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return json.loads(out)["cycle"]


def flatten(d, prefix="cycle."):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[prefix + k] = v
    return out


@pytest.mark.parametrize("name", PRESETS)
def test_cycle_averages_equal_the_rust_library_to_1e_9(name):
    expected = flatten(library_cycle(name))
    assert set(expected) == set(CYCLE), "every cycle.* output has a library value"
    values = preset(name)
    fmu = cycle_after(3, 72, values)
    bad = {n: (fmu[n], expected[n]) for n in CYCLE if relative(fmu[n], expected[n]) > 1e-9 and abs(fmu[n] - expected[n]) > 1e-15}
    assert not bad, bad
    # also straight after initialization, before a revolution completes
    at_start = cycle_after(0.25, 72, values)
    assert max(relative(at_start[n], expected[n]) for n in CYCLE if abs(expected[n]) > 1e-15) <= 1e-9
