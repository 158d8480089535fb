"""Embedding in instrument thermal models (issue #6), through the FMU."""

import math

import numpy as np
import pytest

from support import ENUMS, FMU, OK, WARNING, Slave, preset


def started(values=None, **overrides):
    s = Slave()
    v = preset("omega")
    v.update(values or {})
    for k, x in overrides.items():
        v[k.replace("__", ".")] = x
    assert s.start(values=v) == OK
    return s, v


def revolutions(s, speed, n, per_rev, t0=0.0):
    h = 2 * math.pi / speed / per_rev
    for k in range(n * per_rev):
        assert s.step(t0 + k * h, h) in (OK, WARNING)
    return t0 + n * per_rev * h


def test_fixed_mass_mean_pressure_falls_as_the_ideal_gas_says():
    fixed = ENUMS["ChargeMode"]["fixed_mass"]
    # At a uniform temperature equal to the fill temperature the gas is as filled: the cycle-mean
    # pressure is the fill pressure (1e-6: T_cold is 0.1 mK below T_hot).
    s, v = started(charge_mode=fixed, T_hot=290.0, T_cold=289.9999)
    assert s.get("cycle.mean_pressure") == pytest.approx(v["charge.fill_pressure"], rel=1e-6)
    mass = s.get("gas_mass")
    t, last = 0.0, math.inf
    for t_cold in [250.0, 200.0, 150.0, 100.0, 77.0]:
        s.set(T_cold=t_cold)
        t = revolutions(s, v["speed"], 2, 4, t)
        p = s.get("cycle.mean_pressure")
        assert s.get("gas_mass") == mass, "the charge is kept"
        assert p < last
        last = p
    # Filled at 9.6 bar and 290 K, the OMEGA charge runs near 6 bar at 77 K.
    assert last == pytest.approx(6.0e5, rel=0.01)
    s.free()


def test_at_rest_only_conduction_leaks():
    s, v = started(speed=0.0)
    assert s.step(0.0, 0.5) == OK
    conduction = v["conduction.conductivity"] * math.pi / 4 * (
        v["conduction.outer_diameter"] ** 2 - v["conduction.inner_diameter"] ** 2
    ) * (v["T_hot"] - v["T_cold"]) / v["conduction.length"]
    assert s.get("cycle.loss.conduction") == pytest.approx(conduction, rel=1e-12)
    assert s.get("cycle.net_cooling_power") == -s.get("cycle.loss.conduction")
    assert s.get("cycle.input_power") == 0.0
    for name in ["shuttle", "pump", "regenerator_thermal", "hysteresis", "mechanical_friction"]:
        assert s.get(f"cycle.loss.{name}") == 0.0, name
    # Restart from rest with a motor ramp.
    t, full = 0.5, preset("omega")["speed"]
    for k in range(1, 41):
        s.set(speed=full * min(1.0, k / 20))
        assert s.step(t, 0.01) in (OK, WARNING)
        t += 0.01
    assert s.get("cycle.net_cooling_power") > 0.05
    s.free()


def test_torque_mean_times_speed_is_the_input_power():
    s, v = started()
    h = 2 * math.pi / v["speed"] / 360
    for k in range(360):  # one revolution so that the next average is a steady one
        s.step(k * h, h)
    torque = []
    for k in range(360, 720):
        torque.append(s.get("shaft_torque"))
        s.step(k * h, h)
    mean = float(np.mean(torque))
    assert mean * v["speed"] == pytest.approx(s.get("cycle.input_power"), rel=1e-6)
    s.free()


def test_cooldown_energy_holds_across_the_coupling():
    """scripts/cooldown's default run (1800 s in 0.1 s steps, 54 000 revolutions): the cold mass's
    enthalpy change equals the parasitic load minus the FMU's net-cooling total to round-off
    (1e-12: the coupling uses the total's increments), and the revolution averages integrated by
    the master give that total to the README's 2e-4 (they lag the changing temperature by up to a
    revolution: 1.9e-4 measured). Before issue 20 every cycle average read 0 on 451 rows from
    t = 1419 s on, and the averages were 1.8e-3 off."""
    from stirling.cooldown import cooldown, time_to

    result = cooldown(fmu_path=FMU)
    balance = result["load_energy"] - result["net_cooling_energy"]
    assert result["enthalpy_change"] == pytest.approx(balance, rel=1e-12)
    assert result["net_cooling_from_averages"] == pytest.approx(result["net_cooling_energy"], rel=2e-4)
    series = result["series"]
    # Once the motor has started (the averages are those at rest until a revolution completes),
    # no average reads 0.
    turning = series[series["time"] > 2.0]
    assert np.all(turning["input_power"] > 0) and np.all(turning["mean_pressure"] > 0)
    assert time_to(series, 80.0) is not None
    assert series["T_cold"][-1] == pytest.approx(77.0, abs=0.5)
