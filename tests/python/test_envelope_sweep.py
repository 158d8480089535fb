"""Issue #11 through fmpy: inputs that sweep the declared ranges simulate with every output finite,
through the FMI 2 FMU and the FMI 3 one (issue #15: its pV-loop arrays included).

The sweeps: T_cold from its minimum past T_hot to its maximum and back, T_hot likewise, the
speed from +3000 rpm through 0 to -1000 rpm and back, with the declared extremes of speed, and
the crank angle across its range (driven, crank_angle_source = input).

Statuses: every call returns fmi2OK. The regime and validity notices these inputs raise are
logged (each once, in its logNotice* category) and by default do not change the status.
"""

import math

import numpy as np
import pytest

from support import ENUMS, OK, VARS, Slave
from support3 import Slave3

STANDARDS = pytest.mark.parametrize("standard", [Slave, Slave3], ids=["fmi2", "fmi3"])

RPM = math.pi / 30.0
H = 0.005
N = 120  # steps per sweep


def ranged(name):
    v = VARS[name]
    return float(v.min), float(v.max)


def triangle(lo, hi, n):
    """lo -> hi -> lo in n points."""
    up = np.linspace(lo, hi, n // 2)
    return np.concatenate([up, up[::-1]])


def sweeps():
    t_lo, t_hi = ranged("T_cold")
    s_lo, s_hi = ranged("speed")
    base = {"T_cold": 77.0, "T_hot": 290.0, "speed": 3000 * RPM}
    rows = []
    for t in triangle(t_lo, t_hi, N):
        rows.append({**base, "T_cold": t})
    for t in triangle(t_lo, t_hi, N):
        rows.append({**base, "T_hot": t})
    speed = np.concatenate(
        [np.linspace(3000 * RPM, -1000 * RPM, N // 2), np.linspace(-1000 * RPM, 3000 * RPM, N // 2)]
    )
    for w in speed:
        rows.append({**base, "speed": w})
    # The declared corners, each held for a few steps.
    for corner in [(t_lo, t_lo, s_hi), (t_hi, t_lo, s_lo), (t_lo, t_hi, s_lo), (t_hi, t_hi, s_hi), (t_hi, t_hi, 0.0)]:
        rows += [dict(zip(("T_cold", "T_hot", "speed"), corner))] * 4
    return rows


def run(standard, rows, source, angles=None):
    s = standard()
    assert s.start(values={"crank_angle_source": source}) == OK, s.log[-3:]
    t = 0.0
    for k, row in enumerate(rows):
        values = dict(row)
        if angles is not None:
            values["crank_angle"] = float(angles[k])
        assert s.set_values(values) == OK, (values, s.log[-3:])
        logged = len(s.log)
        status = s.step(t, H)
        assert status == OK, (k, values, status, s.log[logged:])
        t += H
        bad = {n: x for n, x in s.outputs().items() if not np.all(np.isfinite(x))}
        assert not bad, (k, values, bad)
    assert abs(s.get("time") - t) < 1e-9
    categories = [c for _, c, _ in s.log]
    for notice in ("logNoticeRegime", "logNoticeReversedRotation"):
        assert categories.count(notice) == 1, (notice, [r for r in s.log if r[1] == notice])
    s.free()


@STANDARDS
def test_temperatures_and_speed_sweep_their_declared_ranges(standard):
    rows = sweeps()
    a_lo, a_hi = ranged("crank_angle")
    # Integrated angle: the crank_angle input is swept too, and ignored (a notice).
    run(standard, rows, source=ENUMS["CrankAngleSource"]["integrated"], angles=np.linspace(a_lo, a_hi, len(rows)))


@STANDARDS
def test_driven_crank_angle_sweeps_its_declared_range(standard):
    a_lo, a_hi = ranged("crank_angle")
    rows = sweeps()
    angles = np.concatenate([np.linspace(a_lo, a_hi, len(rows) // 2), np.linspace(a_hi, a_lo, len(rows) - len(rows) // 2)])
    run(standard, rows, source=ENUMS["CrankAngleSource"]["input"], angles=angles)
