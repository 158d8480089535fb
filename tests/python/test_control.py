"""The regulating modes through fmpy (model reference §16), the master driving a lumped cold mass
as scripts/cooldown does: each step the mass gains its heat load and loses the change of the
FMU's energy.net_cooling (energy-exact coupling), and the FMU's own controller sets the speed from
the T_cold the master sets. The OMEGA preset in cycle_average (no ripple within a revolution to
resolve), a 2 J/K cold mass from 120 K, set point 80 K. The Rust tests (tests/integration/control.rs) check the
same closed loop at the model's level; these check it through the FMI 2.0 ABI, with the state and
the Boolean output."""

import numpy as np

import support
from support import OK, WARNING, Slave

CAPACITY = 2.0  # J/K


def load(t):
    """Heat load [W]: 0.15 W, a step to 0.30 W (within capacity, about 0.44 W at full speed and
    80 K), 0.60 W (beyond it), back to 0.15 W."""
    return 0.15 if t < 600 else 0.30 if t < 1000 else 0.60 if t < 1300 else 0.15


def closed_loop(stop, h, heat_load=load, extra=None):
    values = support.preset("omega")
    values.update({"time_resolution": support.ENUMS["TimeResolution"]["cycle_average"],
                   "control.mode": support.ENUMS["ControlMode"]["cold_temperature"],
                   "drive.model": support.ENUMS["DriveModel"]["bldc"],
                   "T_cold": 120.0, "T_setpoint": 80.0})
    values.update(extra or {})
    s = Slave("control")
    assert s.start(values=values) == OK
    temperature, rows = 120.0, [(0.0, 120.0, False, s.get("speed_command"), 0.0)]
    for k in range(int(round(stop / h))):
        t = k * h
        assert s.set(T_cold=temperature) == OK
        before = s.get("energy.net_cooling")
        assert s.step(t, h) in (OK, WARNING), s.log[-3:]
        net, saturated, speed, bus = s.get("energy.net_cooling", "control.saturated", "speed_command",
                                           "cycle.bus_power")
        temperature += (heat_load(t) * h - (net - before)) / CAPACITY
        rows.append((t + h, temperature, saturated, speed, bus))
    s.free()
    return np.array(rows, dtype=[("time", float), ("T", float), ("saturated", bool), ("speed", float),
                                 ("bus", float)])


def time_to(run, level):
    """First time [s] the cold mass reaches `level`, interpolated between communication points."""
    k = int(np.nonzero(run["T"] <= level)[0][0])
    t0, t1, y0, y1 = run["time"][k - 1], run["time"][k], run["T"][k - 1], run["T"][k]
    return t0 + (t1 - t0) * (y0 - level) / (y0 - y1)


def between(run, a, b):
    return run[(run["time"] >= a) & (run["time"] <= b)]


def test_the_cold_tip_is_held_through_load_steps_and_saturation():
    run = closed_loop(1800.0, 0.1)
    # Held within 0.05 K at 0.15 W and, after the step to 0.30 W (within capacity), again.
    assert np.max(np.abs(between(run, 450, 600)["T"] - 80.0)) < 0.05
    assert np.max(np.abs(between(run, 850, 1000)["T"] - 80.0)) < 0.05
    # Beyond capacity: saturated at full speed, the cold tip drifts up.
    beyond = between(run, 1100, 1300)
    assert beyond["saturated"].all() and np.all(beyond["speed"] == 450.0)
    assert beyond["T"][-1] > 81.0
    # Back within capacity: no windup overshoot beyond 0.5 K, and held again.
    assert 80.0 - np.min(between(run, 1300, 1800)["T"]) < 0.5
    assert np.max(np.abs(between(run, 1650, 1800)["T"] - 80.0)) < 0.05
    # Not saturated while it holds.
    assert not between(run, 450, 1000)["saturated"].any()


def test_the_time_to_the_set_point_does_not_depend_on_the_step():
    fine = time_to(closed_loop(400.0, 0.1), 80.0)
    coarse = time_to(closed_loop(400.0, 1.0), 80.0)
    assert abs(coarse / fine - 1.0) < 5e-3, (fine, coarse)


def test_the_speed_input_is_ignored_with_a_notice():
    values = support.preset("omega")
    values.update({"control.mode": support.ENUMS["ControlMode"]["cold_temperature"],
                   "time_resolution": support.ENUMS["TimeResolution"]["cycle_average"]})
    s = Slave("ignored", logging_on=True)
    assert s.start(values=values) == OK
    assert s.set(speed=300.0) == OK
    assert s.step(0.0, 0.1) == OK
    assert any("speed input is ignored" in m for m in s.messages())
    assert s.get("speed_command") != 300.0
    s.free()


def test_bus_power_follows_a_demand_ramp_until_the_speed_limit():
    """The demand is met to 1e-9 while nothing binds; control.limit (an Enumeration output) says
    slew while the command ramps at control.slew_rate and speed_max at the limit, and
    control.saturated is true exactly then. The controller acts at every 0.1 s step."""
    values = support.preset("omega")
    values.update({"control.period": 0.1,
                   "time_resolution": support.ENUMS["TimeResolution"]["cycle_average"],
                   "control.mode": support.ENUMS["ControlMode"]["bus_power"],
                   "drive.model": support.ENUMS["DriveModel"]["bldc"]})
    limits = support.ENUMS["ControlLimit"]
    s = Slave("bus")
    assert s.start(values=values) == OK
    seen = set()
    for k in range(80):
        demand = 2.0 + 0.05 * k
        assert s.set(bus_power_demand=demand) == OK
        assert s.step(0.1 * k, 0.1) == OK
        bus, saturated, speed, limit = s.get("cycle.bus_power", "control.saturated", "speed_command",
                                             "control.limit")
        assert saturated == (limit != limits["none"])
        seen.add(limit)
        if limit == limits["speed_max"]:
            assert speed == 450.0 and bus < demand
        elif limit == limits["none"]:
            assert limits["speed_max"] not in seen
            assert abs(bus / demand - 1.0) < 1e-9, (demand, bus)
        else:
            assert limit == limits["slew"], limit
    assert limits["speed_max"] in seen
    s.free()


def test_the_controller_is_part_of_the_fmu_state():
    values = support.preset("omega")
    values.update({"time_resolution": support.ENUMS["TimeResolution"]["cycle_average"],
                   "control.mode": support.ENUMS["ControlMode"]["cold_temperature"], "T_cold": 100.0})
    s = Slave("state")
    assert s.start(values=values) == OK
    for k in range(10):
        s.step(0.1 * k, 0.1)
    state = s.fmu.getFMUstate()
    after = []
    for k in range(10, 20):
        s.step(0.1 * k, 0.1)
        after.append(s.get("speed_command"))
    s.fmu.setFMUstate(state)
    again = []
    for k in range(10, 20):
        s.step(0.1 * k, 0.1)
        again.append(s.get("speed_command"))
    assert after == again
    s.fmu.freeFMUstate(state)
    s.free()
