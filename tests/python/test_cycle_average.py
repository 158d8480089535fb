"""time_resolution = cycle_average against the crank-angle march (issue 12), through fmpy: the
OMEGA cooldown of scripts/cooldown (1800 s, 0.1 s steps, the speed controller) in both modes, and
cycle_average at the verb's own step for it (1 s) against the march at 0.1 s."""

import pytest

from support import ENUMS, FMU, OK, Slave, preset


@pytest.fixture(scope="module")
def runs():
    from stirling.cooldown import DEFAULT_STEP, cooldown

    runs = {mode: cooldown(fmu_path=FMU, time_resolution=mode) for mode in ("crank_angle", "cycle_average")}
    # The verb's own step in cycle_average (scripts/cooldown's default, longer than the march's).
    runs["cycle_average_default_step"] = cooldown(fmu_path=FMU, time_resolution="cycle_average",
                                                  step=DEFAULT_STEP["cycle_average"])
    return runs


CYCLE_AVERAGE_RUNS = ["cycle_average", "cycle_average_default_step"]


def test_the_parameter_is_declared():
    assert ENUMS["TimeResolution"] == {"crank_angle": 1, "cycle_average": 2}


@pytest.mark.parametrize("run", CYCLE_AVERAGE_RUNS)
def test_energy_totals_agree_to_a_thousandth(runs, run):
    """0.1 % (the issue's) against the march at 0.1 s: the modes differ by the trapezoid in the
    inputs' change against the march's piecewise-constant inputs and the ripple within a
    revolution, both far below it; at the verb's 1 s step the input energy is 0.09 % off (the
    master's coarser control and coupling), within it."""
    crank, average = runs["crank_angle"], runs[run]
    for key in ("net_cooling_energy", "input_energy"):
        assert average[key] == pytest.approx(crank[key], rel=1e-3), key


@pytest.mark.parametrize("run", CYCLE_AVERAGE_RUNS)
def test_time_to_80_k_agrees_to_a_percent(runs, run):
    from stirling.cooldown import time_to

    crank = time_to(runs["crank_angle"]["series"], 80.0)
    average = time_to(runs[run]["series"], 80.0)
    assert crank is not None and average is not None
    assert average == pytest.approx(crank, rel=0.01)


@pytest.mark.parametrize("mode", ["crank_angle"] + CYCLE_AVERAGE_RUNS)
def test_the_cold_mass_energy_closes_to_round_off(runs, mode):
    """The coupling through energy.net_cooling is exact in both modes: the cold mass's enthalpy
    change equals load minus net cooling to round-off of the enthalpy table (1e-12 relative)."""
    r = runs[mode]
    balance = r["load_energy"] - r["net_cooling_energy"]
    assert abs(r["enthalpy_change"] - balance) <= 1e-12 * abs(r["enthalpy_change"])


def test_cycle_average_steps_are_ok_and_finite_over_a_day():
    """A day in 1-minute steps with T_cold changing: every status OK, every output finite."""
    s = Slave()
    v = preset("omega")
    v["time_resolution"] = ENUMS["TimeResolution"]["cycle_average"]
    assert s.start(values=v) == OK
    t, h = 0.0, 60.0
    previous = s.get("energy.net_cooling")
    for k in range(1440):
        assert s.set(T_cold=80.0 + 0.01 * (k % 100)) == OK
        assert s.step(t, h) == OK
        t += h
        now = s.get("energy.net_cooling")
        assert now == now and abs(now) < 1e9
        previous = now
    assert previous != 0.0
    s.free()
