"""The FMI 3.0 FMU (target/fmu/fmi3, issue #15): the same model behind a second shell.

- fmpy's validate_fmu reports nothing for either FMU.
- fmpy simulates both; every common output agrees bit for bit for the OMEGA and PPG-102 presets
  (the same core, the same libraries: no tolerance is needed).
- Through fmpy's FMU3Slave every call returns fmi3OK, and the FMI 3 shell keeps the core's
  conformance: refusals (out of range: Discard, nothing changed; a call out of phase: Error), the
  state functions and serialization, the bound of work per call, the envelope.
- The pV-loop arrays (FMI 3 only) read through fmpy: their loop area is the cycle's indicated
  work, they are finite at rest and reversed, they cannot be set; a PNG of the loop.
- rust-fmi's FMI 3 importer (examples/rust_fmi3_run.rs) runs both presets with every status OK
  and gives fmpy's FMI 3 numbers bit for bit.
- The aarch64-linux binary, run under qemu-user by a cross-built C importer
  (tests/platform/importer3.c), gives the x86_64-linux numbers to 1e-9.
"""

import json
import math
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from support import FMU, ROOT, VARS, preset
from support3 import DISCARD, ERROR, FMU3, MD3, OK, PV, VARS3, Slave3, unzip_dir_of

OUTPUTS = [n for n, v in VARS.items() if v.causality == "output"]


def test_validate_fmu_reports_nothing_for_either_fmu():
    assert validate_fmu(str(FMU)) == []
    assert validate_fmu(str(FMU3)) == []


def test_the_descriptions_agree_variable_by_variable():
    """Generated from the FMI 2 one: same names, units, ranges and starts; FMI 3 types."""
    kinds = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "Enumeration": "Enumeration"}
    assert set(VARS) == set(VARS3) - set(PV)
    for name, v2 in VARS.items():
        v3 = VARS3[name]
        assert v3.type == kinds[v2.type], name
        # the project's reader of the FMI 2 description against fmpy's of the FMI 3 one
        for ours, attr in (("causality", "causality"), ("variability", "variability"), ("unit", "unit"),
                           ("min_text", "min"), ("max_text", "max"), ("start_text", "start"),
                           ("declared_type", "declaredType")):
            a, b = getattr(v2, ours) or None, getattr(v3, attr, None)
            if attr == "declaredType":
                b = b and b.name
            if attr == "start" and v2.type == "Boolean":
                a, b = str(a).lower() in ("true", "1"), str(b).lower() in ("true", "1")
            assert str(a) == str(b), (name, attr, a, b)
    assert MD3.instantiationToken == read_model_description(str(FMU)).guid
    assert len({v.valueReference for v in MD3.modelVariables}) == len(MD3.modelVariables), "one space"
    binaries = sorted(p.name for p in (unzip_dir_of(FMU3) / "binaries").iterdir())
    assert binaries == ["aarch64-linux", "x86_64-linux", "x86_64-windows"]


@pytest.mark.parametrize("name", ["omega", "ppg102"])
def test_fmi2_and_fmi3_agree_bit_for_bit(name):
    runs = [simulate_fmu(str(f), start_values=preset(name), stop_time=0.4, output_interval=0.01,
                         output=OUTPUTS, fmi_type="CoSimulation") for f in (FMU, FMU3)]
    assert len(runs[0]) == len(runs[1]) == 41
    differ = [n for n in OUTPUTS if not np.array_equal(runs[0][n], runs[1][n])]
    assert not differ, differ
    assert np.isfinite(runs[1]["cycle.input_power"]).all()


@pytest.mark.parametrize("name", ["omega", "ppg102"])
def test_fmpy_runs_the_fmi3_presets_with_every_status_ok(name):
    s = Slave3()
    s.fmu.enterInitializationMode(startTime=0.0)
    for k, x in preset(name).items():
        s.set(k, x)
    s.fmu.exitInitializationMode()
    t = 0.0
    for _ in range(40):
        event, terminate, early, last = s.fmu.doStep(t, 0.01)
        assert not (event or terminate or early) and last == pytest.approx(t + 0.01)
        t += 0.01
    assert np.isfinite(s.get("cycle.net_cooling_power"))
    s.fmu.terminate()
    s.fmu.freeInstance()
    assert all(status == OK for status, _, _ in s.log), [m for m in s.log if m[0] != OK]
    if name == "ppg102":
        assert [c for _, c, _ in s.log].count("logNoticeRange") == 2, s.log


def test_fmi3_refusals_states_bound_and_envelope():
    s = Slave3()
    # Out of phase: doStep before initialization is an Error, logged.
    assert s.status(s.fmu.doStep, 0.0, 0.01) == ERROR
    assert "illegal call sequence" in s.log[-1][2]
    # A refusal names the FMI 3 function called (not the core's FMI 2 one).
    assert s.log[-1][2].startswith("fmi3DoStep: "), s.log[-1]
    s.fmu.enterInitializationMode(startTime=0.0)
    s.fmu.exitInitializationMode()
    # Out of range: Discard, nothing changed.
    before = s.get("T_cold")
    assert s.status(s.set, "T_cold", 5000.0) == DISCARD
    assert s.get("T_cold") == before and "above its maximum" in s.log[-1][2]
    assert s.log[-1][2].startswith("fmi3SetFloat64: 'T_cold'"), s.log[-1]
    # Not finite: Discard too, nothing changed, the instance steps on.
    assert s.status(s.set, "T_cold", math.nan) == DISCARD
    assert s.get("T_cold") == before and "not a finite number" in s.log[-1][2]
    s.fmu.doStep(0.0, 0.01)
    # State functions: get, serialize, step on, deserialize, restore: the same outputs again.
    state = s.fmu.getFMUState()
    data = s.fmu.serializeFMUState(state)
    s.fmu.doStep(0.01, 0.01)
    after = s.get("pressure")
    restored = s.fmu.deserializeFMUState(data)
    s.fmu.setFMUState(restored)
    s.fmu.doStep(0.01, 0.01)
    assert s.get("pressure") == after
    s.fmu.freeFMUState(state)
    s.fmu.freeFMUState(restored)
    # The envelope: T_cold above T_hot and reversed rotation simulate, with fmi3OK.
    s.set("T_cold", 350.0)
    s.set("speed", -100.0)
    s.fmu.doStep(0.02, 0.01)
    assert np.isfinite(s.get("cycle.net_cooling_power"))
    statuses = {c: st for st, c, _ in s.log}
    assert statuses.get("logNoticeRegime") == OK and statuses.get("logNoticeReversedRotation") == OK
    # A 1e9 s step at constant inputs is whole revolutions (the revolution cache): taken in full.
    s.set("speed", 314.0)
    s.fmu.doStep(0.03, 0.01)
    event, terminate, early, last = s.fmu.doStep(0.04, 1e9)
    assert last == 0.04 + 1e9 and np.isfinite(s.get("cycle.net_cooling_power"))
    s.fmu.freeInstance()
    assert not [m for _, _, m in s.log if "fmi2" in m], "FMI 2 names in an FMI 3 log"
    # The bound of work per call: with the lumped cold head at 10^6 substeps a revolution (a
    # pass over the grid at every 0.05 s instant) the same step stops with Discard and the time
    # reached.
    s = Slave3()
    s.fmu.enterInitializationMode(startTime=0.0)
    s.set("substeps", 1000000)
    s.set("cold_head.model", 2)
    s.fmu.exitInitializationMode()
    assert s.status(s.fmu.doStep, 0.0, 1e9) == DISCARD
    bound = [m for _, _, m in s.log if "bound of work per call" in m]
    assert bound and bound[0].startswith("fmi3DoStep: ") and "lastSuccessfulTime" in bound[0], bound
    s.fmu.freeInstance()



def importer3_arguments(name):
    """A preset as importer3 arguments (f:/i:/e:/b:VR=VALUE) and every scalar Float64 output
    (o:VR; the pV-loop arrays are compared through fmpy)."""
    prefix = {"Float64": "f", "Int32": "i", "Enumeration": "e", "Boolean": "b"}
    args = []
    for k, x in preset(name).items():
        v = VARS3[k]
        value = int(x) if v.type != "Float64" else repr(float(x))
        args.append(f"{prefix[v.type]}:{v.valueReference}={value}")
    outputs = [v.valueReference for v in MD3.modelVariables if v.causality == "output" and v.type == "Float64"
               and not v.dimensions]
    return args + [f"o:{r}" for r in outputs]


def run_importer(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = [line.split() for line in r.stdout.splitlines()[1:]]
    return np.array([[float(t), float(x)] for t, _, x in rows])


@pytest.mark.parametrize("name", ["omega", "ppg102"])
def test_aarch64_under_qemu_gives_the_x86_64_numbers(name, tmp_path):
    """The aarch64-linux binary, run by the FMI 3 importer cross-built with zig under Debian's
    qemu-user-static (with the arm64 C runtime of libc6-arm64-cross as its root), gives the
    x86_64-linux numbers to 1e-9 relative (another instruction set: fused multiply-adds may
    round differently)."""
    unpacked = unzip_dir_of(FMU3)
    source = Path(__file__).resolve().parents[1] / "platform" / "importer3.c"
    native, arm = tmp_path / "importer3", tmp_path / "importer3-aarch64"
    subprocess.run(["gcc", "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(native), str(source), "-ldl"], check=True)
    subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", "aarch64-linux-gnu.2.17", "-O2", "-Wall",
                    "-Wextra", "-Werror", "-o", str(arm), str(source), "-ldl"], check=True)
    qemu = shutil.which("qemu-aarch64-static")
    assert qemu, "qemu-user-static is installed by scripts/setup --with-wine"
    args = [MD3.instantiationToken, "0.2", "0.01", *importer3_arguments(name)]
    x86 = run_importer([str(native), str(unpacked / "binaries" / "x86_64-linux" / "StirlingCryocooler.so"), *args])
    a64 = run_importer([qemu, "-L", "/usr/aarch64-linux-gnu", str(arm),
                        str(unpacked / "binaries" / "aarch64-linux" / "StirlingCryocooler.so"), *args])
    assert x86.shape == a64.shape and len(x86) > 20 * 20
    assert np.array_equal(x86[:, 0], a64[:, 0]), "the same times"
    n_out = len([a for a in args if a.startswith("o:")])
    x, y = x86[:, 1].reshape(-1, n_out), a64[:, 1].reshape(-1, n_out)
    scale = np.maximum(np.abs(x).max(axis=0), 1e-300)
    worst = float(np.max(np.abs(x - y) / scale))
    print(f"{name}: aarch64 vs x86_64 worst relative difference {worst:.3e}")
    assert worst <= 1e-9, worst


def pv_loop(s):
    """The four pV-loop arrays of a Slave3, in one fmi3GetFloat64 call (nValues = 4 N)."""
    (n,) = {int(VARS3[name].dimensions[0].start) for name in PV}
    values = s.fmu.getFloat64([VARS3[name].valueReference for name in PV], nValues=len(PV) * n)
    return {name: np.array(values[k * n:(k + 1) * n]) for k, name in enumerate(PV)}


def loop_area(pv):
    """The trapezoid ∮p dV_c + ∮p dV_e, closing the loop [J]."""
    p = pv["pv.pressure"]
    v = pv["pv.compression_volume"] + pv["pv.expansion_volume"]
    return float(np.sum(0.5 * (p + np.roll(p, -1)) * (np.roll(v, -1) - v)))


def running(name, speed=None):
    s = Slave3()
    s.fmu.enterInitializationMode(startTime=0.0)
    for k, x in preset(name).items():
        s.set(k, x)
    if speed is not None:
        s.set("speed", speed)
    s.fmu.exitInitializationMode()
    return s


@pytest.mark.parametrize("name", ["omega", "ppg102"])
def test_the_pv_arrays_enclose_the_indicated_work(name):
    """The area of the arrays' loop is minus the indicated work a revolution (the model's
    indicated power is the power taken in, -p dV/dt): cycle.indicated_power / frequency.
    The arrays sample 360 angles, the cycle sums the `substeps` grid (spectrally exact for the
    periodic integrand); the trapezoid's error is (2 pi/360)^2/12 = 2.5e-5 times the ratio of
    the swing terms to the net work (a few), so 1e-3 relative (measured ~5e-5)."""
    s = running(name)
    t = 0.0
    for _ in range(10):
        s.fmu.doStep(t, 0.01)
        t += 0.01
    pv = pv_loop(s)
    assert len(pv["pv.pressure"]) == 360
    assert np.allclose(pv["pv.crank_angle"], np.arange(360) * 2 * np.pi / 360, rtol=0, atol=1e-15)
    frequency = abs(s.get("speed")) / (2 * np.pi)
    work = s.get("cycle.indicated_power") / frequency
    area = loop_area(pv)
    print(f"{name}: loop area {area:.6g} J, indicated work {work:.6g} J, relative {abs(area + work) / abs(work):.2g}")
    assert abs(area + work) <= 1e-3 * abs(work), (area, work)
    # A mixed call: a scalar between arrays, nValues = 2 N + 1.
    n = 360
    mixed = s.fmu.getFloat64([VARS3["pv.pressure"].valueReference, VARS3["speed"].valueReference,
                              VARS3["pv.expansion_volume"].valueReference], nValues=2 * n + 1)
    assert np.array_equal(mixed[:n], pv["pv.pressure"]) and mixed[n] == s.get("speed")
    assert np.array_equal(mixed[n + 1:], pv["pv.expansion_volume"])
    if name == "omega":
        plot_pv_loop(pv, name)
    s.fmu.terminate()
    s.fmu.freeInstance()
    assert all(status == OK for status, _, _ in s.log), [m for m in s.log if m[0] != OK]


def plot_pv_loop(pv, name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    p = np.append(pv["pv.pressure"], pv["pv.pressure"][0]) / 1e5
    for key, label in (("pv.compression_volume", "compression space V_c"),
                       ("pv.expansion_volume", "expansion space V_e")):
        ax.plot(np.append(pv[key], pv[key][0]) * 1e6, p, label=label)
    save(fig, ax, "volume (cm³)", f"{name}: pV loop read from the FMI 3 FMU's arrays (360 angles)", "pv-loop.png")


def save(fig, ax, xlabel, title, file_name):
    """Labels a pV figure and writes it beside the FMI 3 FMU."""
    import matplotlib.pyplot as plt
    ax.set_xlabel(xlabel)
    ax.set_ylabel("pressure (bar)")
    ax.set_title(title)
    ax.legend()
    ax.grid(alpha=0.3)
    out = FMU3.parent / file_name
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    assert out.stat().st_size > 0


def plot_revolutions(revolutions):
    """The expansion-space loops of successive revolutions read from the arrays."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for (label, pv), style in zip(revolutions.items(), ("-", "--", ":")):
        closed = {k: np.append(v, v[0]) for k, v in pv.items()}
        ax.plot(closed["pv.expansion_volume"] * 1e6, closed["pv.pressure"] / 1e5, style, label=label)
    save(fig, ax, "expansion-space volume V_e (cm³)", "omega: the last completed revolution, read from the FMI 3 arrays",
         "pv-loop-revolutions.png")


@pytest.mark.parametrize("speed", [0.0, -314.0])
def test_the_pv_arrays_are_finite_at_rest_and_reversed(speed):
    s = running("omega", speed)
    s.fmu.doStep(0.0, 0.01)
    pv = pv_loop(s)
    assert all(np.isfinite(a).all() for a in pv.values())
    assert (pv["pv.pressure"] > 0).all()


def test_the_pv_arrays_are_outputs_and_sized():
    s = running("omega")
    vr = VARS3["pv.pressure"].valueReference
    assert s.status(s.fmu.setFloat64, [vr], [1e5]) == ERROR
    assert "output array" in s.log[-1][2], s.log[-1]
    # nValues that does not match the elements the references name is refused, not overrun.
    assert s.status(s.fmu.getFloat64, [vr], 10) == ERROR
    assert "nValues" in s.log[-1][2], s.log[-1]
    pv_loop(s)  # the instance goes on
    s.fmu.freeInstance()


# --- rust-fmi's FMI 3 importer ----------------------------------------------------------------

RUST_COMPARED = [
    "pressure", "shaft_torque", "heat_flow_expansion", "cycle.input_power", "cycle.net_cooling_power",
    "cycle.COP", "cycle.loss.regenerator_flow", "energy.input", "energy.net_cooling", "revolutions", "gas_mass",
]


@pytest.mark.parametrize("name", ["omega", "ppg102"])
def test_rust_fmi3_gives_fmpys_fmi3_outputs_bit_for_bit(name):
    """rust-fmi (the `fmi` crate's fmi3 feature, examples/rust_fmi3_run.rs) runs the FMI 3 FMU
    0.5 s (50 steps of 0.01 s) with every status fmi3OK and no step flag; its outputs after
    every step and its pV-loop arrays at the end equal fmpy's FMI 3 run bit for bit (the same
    binary, the same calls: no tolerance)."""
    steps, h = 50, 0.01
    run = subprocess.run(
        ["cargo", "run", "--release", "--quiet", "--features", "calibration", "--example", "rust_fmi3_run", "--", str(FMU3), name, str(steps),
         str(h), *RUST_COMPARED],
        cwd=ROOT, capture_output=True, text=True, check=True,
    )
    result = json.loads(run.stdout)
    assert result["statuses"] == [], "every call returned fmi3OK"
    s = running(name)
    rows = []
    for k in range(steps):
        event, terminate, early, _ = s.fmu.doStep(k * h, h)
        assert not (event or terminate or early)
        rows.append([s.get(n) for n in RUST_COMPARED])
    pv = pv_loop(s)
    s.fmu.terminate()
    s.fmu.freeInstance()
    assert all(status == OK for status, _, _ in s.log), [m for m in s.log if m[0] != OK]
    assert np.array_equal(np.array(result["rows"]), np.array(rows))
    for key in PV:
        assert np.array_equal(np.array(result["pv"][key]), pv[key]), key


def test_the_pv_arrays_are_the_last_completed_revolution():
    """The refresh rule: the arrays show the last completed revolution, each p(theta_k) at the
    inputs in force as the shaft passed theta_k. T_cold raised half way through the second
    revolution shows once that revolution completes, in its second half only; the third
    revolution, all at the new T_cold, differs everywhere; the FMU state restores the record.
    The shaft turns from 0 in half-revolution steps, so theta_180 = pi is a step end (it
    belongs to the step that leaves it)."""
    s = running("omega")
    half = np.pi / s.get("speed")
    t = 0.0
    for _ in range(3):
        s.fmu.doStep(t, half)
        t += half
    first = pv_loop(s)
    s.set("T_cold", s.get("T_cold") + 20.0)
    assert np.array_equal(pv_loop(s)["pv.pressure"], first["pv.pressure"]), "not at the set"
    s.fmu.doStep(t, half)
    t += half
    second = pv_loop(s)
    p1, p2 = first["pv.pressure"], second["pv.pressure"]
    assert np.array_equal(p2[:180], p1[:180]), "the first half at the old T_cold"
    assert np.all(p2[180:] != p1[180:]), "the second half at the new T_cold"
    state = s.fmu.getFMUState()
    s.fmu.doStep(t, half)
    t += half
    assert np.array_equal(pv_loop(s)["pv.pressure"], p2), "the third revolution is under way"
    s.fmu.doStep(t, half)
    third = pv_loop(s)
    assert np.array_equal(third["pv.pressure"][180:], p2[180:])
    assert np.all(third["pv.pressure"][:180] != p1[:180])
    assert np.array_equal(third["pv.crank_angle"], first["pv.crank_angle"])
    assert np.array_equal(third["pv.compression_volume"], first["pv.compression_volume"])
    plot_revolutions({"first revolution (T_cold start)": first, "second (T_cold +20 K from pi)": second,
                      "third (T_cold +20 K)": third})
    s.fmu.setFMUState(state)
    assert all(np.array_equal(pv_loop(s)[k], second[k]) for k in PV)
    s.fmu.freeFMUState(state)
    s.fmu.freeInstance()
    assert all(status == OK for status, _, _ in s.log), [m for m in s.log if m[0] != OK]


def documentation_rows(fmu):
    """The variable table of an FMU's documentation/index.html: name -> (vr, type)."""
    import re
    with zipfile.ZipFile(fmu) as z:
        page = z.read("documentation/index.html").decode()
    rows = re.findall(r'<tr><td><code>(.+?)</code><br><span class="meta">vr (\d+), [^,<]+, [^,<]+, ((?:[^<]|<wbr>)+)</span>',
                      page)
    return page, {name.replace("<wbr>", ""): (int(vr), kind.split()[0]) for name, vr, kind in rows}


def test_each_fmus_documentation_names_its_own_references_and_types(tmp_path):
    """The FMI 3 FMU's page is its own: FMI 3.0 in the title, every variable with the FMI 3 value
    reference and type of its description (the pV arrays included), fmi3SetDebugLogging; the
    FMI 2 page keeps FMI 2's. The page's snippet that reads the arrays runs as printed."""
    import html
    import re
    page3, rows3 = documentation_rows(FMU3)
    page2, rows2 = documentation_rows(FMU)
    assert "FMI 3.0 co-simulation FMU" in page3 and "fmi3SetDebugLogging" in page3 and "fmi2" not in page3
    assert "FMI 2.0 co-simulation FMU" in page2
    with zipfile.ZipFile(FMU3) as z:
        assert "fmi2" not in z.read("modelDescription.xml").decode(), "FMI 3 names in the FMI 3 description"
    assert rows3 == {v.name: (v.valueReference, v.type + (f"[{v.dimensions[0].start}]" if v.dimensions else ""))
                     for v in MD3.modelVariables}
    assert rows2 == {v.name: (v.value_reference, v.type) for v in VARS.values()}
    (snippet,) = [html.unescape(c) for c in re.findall(r"<pre><code>(.*?)</code></pre>", page3, re.S) if "FMU3Slave" in c]
    shutil.copy(FMU3, tmp_path / "StirlingCryocooler.fmu")
    run = subprocess.run([sys.executable, "-c", snippet + "\nprint(len(p), len(v_c), len(v_e), min(p) > 0)"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["360", "360", "360", "True"]


def test_fmi3_messages_give_the_importers_value_references_and_types():
    """A message names a variable by the value reference the FMI 3 importer used and the type
    by its FMI 3 name: an Int32 out of range, an item that is not in an Enumeration, a reference
    of another type, an unknown Boolean."""
    s = Slave3()
    s.fmu.enterInitializationMode(startTime=0.0)
    substeps, mode, boolean = (VARS3[n] for n in ("substeps", "notice_status", "losses.shuttle"))
    assert s.status(s.fmu.setInt32, [substeps.valueReference], [1]) == DISCARD
    assert f"'substeps' (vr {substeps.valueReference})" in s.log[-1][2], s.log[-1]
    assert s.status(s.fmu.setInt64, [mode.valueReference], [99]) == DISCARD
    assert f"'notice_status' (vr {mode.valueReference}) = 99" in s.log[-1][2], s.log[-1]
    assert s.status(s.fmu.setFloat64, [substeps.valueReference], [1.0]) == ERROR
    assert s.log[-1][2] == f"fmi3SetFloat64: unknown Float64 value reference {substeps.valueReference}", s.log[-1]
    assert s.status(s.fmu.getBoolean, [boolean.valueReference + 999], ) == ERROR
    assert s.log[-1][2].endswith(f"unknown Boolean value reference {boolean.valueReference + 999}"), s.log[-1]
    s.fmu.freeInstance()
