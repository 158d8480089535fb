"""Long runs through fmpy (issue 20): 3000 s of the FMU's start values (OMEGA, 1800 rpm, 90 000
revolutions) in 0.1 s and 1 s steps, through both FMUs (FMI 2.0 and FMI 3.0).

Before the shaft position was an integer grid index, every `cycle.*` output read 0 (with fmi2OK)
on 841 of the 30 001 rows of the 0.1 s run, the first at 41 724 revolutions. Here no `cycle.*`
sample departs from its steady value by more than 1e-12 relative: at constant inputs every
revolution is the cached steady one, so the first row (before a revolution completed, the steady
cycle itself) is the steady value; `revolutions` counts 30 a second to the round-off of its
magnitude, and the energy totals grow as the steady powers times the time to 1e-12.
"""

import numpy as np
import pytest
from fmpy import simulate_fmu

from support import CYCLE, FMU
from support3 import FMU3

STOP = 3000.0


@pytest.mark.parametrize("fmu", [FMU, FMU3], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("step", [0.1, 1.0])
def test_cycle_outputs_stay_steady_for_an_hour(fmu, step):
    outputs = CYCLE + ["revolutions", "energy.input", "energy.net_cooling"]
    r = simulate_fmu(str(fmu), stop_time=STOP, step_size=step, output_interval=step, output=outputs)
    assert len(r) == round(STOP / step) + 1
    worst = {}
    for name in CYCLE:
        x, steady = r[name], r[name][0]
        scale = abs(steady) if steady != 0 else 1.0
        departure = np.abs(x - steady) / scale
        worst[name] = float(departure.max())
        bad = np.nonzero(departure > 1e-12)[0]
        assert not bad.size, (f"{name}: {bad.size} of {len(r)} samples depart, the first at t = {r['time'][bad[0]]} "
                              f"({r['revolutions'][bad[0]]} revolutions): {x[bad[0]]} vs {steady}")
    t = np.arange(len(r)) * step  # the time as k h (fmpy's is a running sum)
    per_second = 30.0  # 1800 rpm
    assert np.all(np.abs(r["revolutions"] - per_second * t) <= 1e-12 * np.maximum(per_second * t, 1.0))
    for total, power in (("energy.input", "cycle.input_power"), ("energy.net_cooling", "cycle.net_cooling_power")):
        expected = r[power][0] * t
        assert np.all(np.abs(r[total] - expected) <= 1e-12 * np.maximum(np.abs(expected), 1e-300)), total
    print(f"{fmu.parent.name}/{fmu.name} {step} s: {r['revolutions'][-1]:.0f} revolutions, worst departure "
          f"{max(worst.values()):.1e}")
