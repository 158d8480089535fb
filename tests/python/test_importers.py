"""The FMU through independent importers from the registries: fmpy (the reference), libcosim
(libcosimpy), Ecos (ecospy), rust-fmi (the `fmi` crate, through examples/rust_fmi_run.rs) and
the fmu-manipulation-toolbox checker (fmutool). Ecos and fmutool also take the FMI 3 FMU.

Each runs the OMEGA and the PPG-102 preset to the end on the same grid (0.01 s steps from t = 0)
with every status fmi2OK, and gives fmpy's outputs bit for bit: they set the same values and step
on the same grid, and the FMU steps to t + h as the importer passes it (libcosim's integer
nanoseconds and Ecos's accumulated t += h land on the same doubles here), so no tolerance is
needed; a difference is reported with its worst relative size.

Known limits, checked as such:
- libcosim and Ecos do not handle Enumeration variables (libcosim ignores them with a warning,
  Ecos does not expose them). They leave the enumerations at their start values, so they are
  compared with an fmpy run that does the same; for the OMEGA preset that is the preset itself.
- Ecos does not report the status of the FMU's calls to its caller (it stops on an error): the
  run must finish, and the FMU's statuses on this call sequence are those the other importers
  check.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from support import FMU, OK, ROOT, VARS, Slave, preset

H = 0.01  # communication step [s]
N = 40  # steps: 0.4 s, about 12 revolutions of OMEGA and 10 of the PPG-102
PRESETS = ["omega", "ppg102"]
COMPARED = [
    "pressure", "shaft_torque", "heat_flow_expansion", "cycle.input_power", "cycle.net_cooling_power",
    "cycle.COP", "cycle.loss.regenerator_flow", "energy.input", "energy.net_cooling", "revolutions", "gas_mass",
]


def without_enumerations(values):
    return {k: v for k, v in values.items() if VARS[k].type != "Enumeration"}


def fmpy_run(values):
    """The reference: fmpy's FMU2Slave, every status checked."""
    s = Slave(name="fmpy")
    assert s.start(values=values) == OK, s.log
    rows = []
    for k in range(N):
        assert s.step(k * H, H) == OK, s.log[-3:]
        rows.append([s.get(n) for n in COMPARED])
    assert s.fmu.terminate() in (None, OK)
    assert all(status == OK for status, _, _ in s.log), [m for m in s.log if m[0] != OK]
    log = s.log
    s.free()
    return np.array(rows), log


@pytest.mark.parametrize("name", PRESETS)
def test_fmpy_runs_the_presets_with_every_status_ok(name):
    rows, log = fmpy_run(preset(name))
    assert np.isfinite(rows).all()
    notices = [m for _, c, m in log if c == "logNoticeRange"]
    if name == "ppg102":
        # The paper's PPG-102 leaves two ranges at initialization: told, with fmi2OK.
        assert len(notices) == 2, log


def same(got, expected):
    """Bit for bit; otherwise the worst difference relative to each output's scale."""
    got, expected = np.asarray(got), np.asarray(expected)
    assert got.shape == expected.shape
    if not np.array_equal(got, expected):
        scale = np.abs(expected).max(axis=0)
        worst = np.max(np.abs(got - expected) / np.where(scale > 0, scale, 1.0))
        raise AssertionError(f"outputs differ from fmpy's: worst relative difference {worst:.3e}")


# --- rust-fmi -------------------------------------------------------------------------------

@pytest.mark.parametrize("name", PRESETS)
def test_rust_fmi_gives_fmpys_outputs_bit_for_bit(name):
    run = subprocess.run(
        ["cargo", "run", "--release", "--quiet", "--features", "calibration", "--example", "rust_fmi_run", "--", str(FMU), name, str(N), str(H),
         *COMPARED],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )
    result = json.loads(run.stdout)
    assert result["statuses"] == [], "every call returned fmi2OK"
    expected, _ = fmpy_run(preset(name))
    same(result["rows"], expected)


# --- libcosim -------------------------------------------------------------------------------

def libcosim_run(values):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(step_size=int(round(H * 1e9)))
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(FMU), instance_name="libcosim"))
    known = {v.name.decode(): v for v in execution.slave_variables(index)}
    assert not any(VARS[n].type == "Enumeration" for n in known), "libcosim now lists Enumerations"
    for n, x in values.items():
        v, kind = known[n], VARS[n].type
        if kind == "Real":
            assert execution.real_initial_value(index, v.reference, float(x))
        elif kind == "Integer":
            assert execution.integer_initial_value(index, v.reference, int(x))
        else:
            assert execution.boolean_initial_value(index, v.reference, bool(x))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    refs = [known[n].reference for n in COMPARED]
    rows = []
    for _ in range(N):
        assert execution.step(), "libcosim stopped: a status above fmi2Warning"
        rows.append(observer.last_real_values(index, refs))
    return np.array(rows)


@pytest.mark.parametrize("name", PRESETS)
def test_libcosim_runs_the_presets_with_every_status_ok(name, capfd):
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    values = without_enumerations(preset(name))
    # At trace level libcosim prints every message of the FMU with its status.
    log_output_level(CosimLogLevel.TRACE)
    try:
        rows = libcosim_run(values)
    finally:
        log_output_level(CosimLogLevel.WARNING)
    captured = capfd.readouterr()
    err = captured.out + captured.err
    statuses = [line.split("[FMI status=")[1].split(",")[0] for line in err.splitlines() if "[FMI status=" in line]
    assert statuses, "libcosim printed the FMU's messages"
    assert set(statuses) == {"ok"}, [line for line in err.splitlines() if "[FMI status=" in line and "ok," not in line]
    expected, _ = fmpy_run(values)
    same(rows, expected)
    if name == "ppg102":
        assert "category=logNoticeRange" in err, "the notices reach libcosim's log"


# --- Ecos -----------------------------------------------------------------------------------

@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("name", PRESETS)
def test_ecos_runs_the_presets_to_the_end(name, version):
    """Ecos imports FMI 2 and FMI 3 (it skips the Enumeration variables and, in FMI 3, the
    arrays): both FMUs give fmpy's FMI 2 numbers bit for bit."""
    from ecospy.EcosSimulation import EcosSimulation
    from ecospy.EcosSimulationStructure import EcosSimulationStructure
    from support3 import FMU3

    values = without_enumerations(preset(name))
    rows = []
    with EcosSimulationStructure() as structure:
        structure.add_model("ecos", str(FMU if version == "2.0" else FMU3))
        structure.add_parameter_set("preset", {f"ecos::{n}": x for n, x in values.items()})
        with EcosSimulation(structure=structure, step_size=H) as sim:
            assert sim.init(parameter_set="preset")
            for _ in range(N):
                sim.step()
                rows.append([sim.get_real(f"ecos::{n}") for n in COMPARED])
            assert abs(sim.get_time() - N * H) < 1e-9
            sim.terminate()
    expected, _ = fmpy_run(values)
    same(rows, expected)


# --- fmu-manipulation-toolbox ---------------------------------------------------------------

@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_fmutool_checker_finds_the_fmu_compliant(version):
    """fmutool's checks (the standard's XSD, then its semantic rules) on the FMI 2 FMU and on
    the FMI 3 one."""
    from support3 import FMU3
    fmutool = os.path.join(os.path.dirname(sys.executable), "fmutool")
    fmu = FMU if version == "2.0" else FMU3
    run = subprocess.run([fmutool, "-input", str(fmu), "-check"], capture_output=True, text=True)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out
    assert f"compliant with FMI-{version}" in out, out
    assert f"No semantic error against the FMI-{version[0]} standard" in out, out
    assert "ERROR" not in out and "WARNING" not in out, out
