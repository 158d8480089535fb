"""The Python part of scripts/bench (issue #7): the criterion medians of the Rust benches and the
costs seen through fmpy, printed one figure a line as `name: value`.

    bench.py --fmu target/fmu/StirlingCryocooler.fmu --criterion target/criterion [--since T]
             [--week target/bench/week.json] [--skip-reproduce]

Every fmpy figure uses fmpy's low-level API (`fmpy.fmi2.FMU2Slave`) on the FMU's start values
(the calibrated OMEGA preset, 1800 rpm, 360 substeps a revolution).
"""

from __future__ import annotations

import ctypes
import gc
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import fmpy
from fmpy.fmi2 import FMU2Slave

from . import cli
from . import description as desc

from .paths import ROOT  # noqa: E402


def out(name: str, value) -> None:
    print(f"{name}: {value}", flush=True)


def goal(value: float, bound: float, unit: str = "") -> str:
    """The goal `value <= bound` and whether it holds."""
    return f"goal <= {bound:g}{unit}: {'met' if value <= bound else 'NOT met'}"


# --- the machine -----------------------------------------------------------------------------

def machine() -> None:
    model, physical = None, set()
    try:
        package = core = None
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = (s.strip() for s in line.partition(":"))
            if key == "model name" and model is None:
                model = value
            elif key == "physical id":
                package = value
            elif key == "core id":
                core = value
            elif not key and core is not None:
                physical.add((package, core))
                package = core = None
        if core is not None:
            physical.add((package, core))
    except OSError:
        pass
    logical = os.cpu_count() or 0
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else logical
    out("cpu", model or platform.processor() or platform.machine())
    cores = f"{len(physical) or logical} physical, {logical} logical, {usable} usable"
    out("cores", cores)
    out("platform", f"{platform.system()} {platform.release()} {platform.machine()}, "
                    f"Python {platform.python_version()}, fmpy {fmpy.__version__}")
    # What else ran: on a shared machine the figures below move with it.
    if hasattr(os, "getloadavg"):
        out("load_average", " ".join(f"{x:.2f}" for x in os.getloadavg()) + " (1, 5, 15 min)")


# --- criterion -------------------------------------------------------------------------------

def criterion(directory: Path, since: float | None) -> None:
    """Medians [ns] of benches/model.rs from criterion's estimates.json."""

    def median_ns(bench: str) -> float:
        path = directory / bench / "new" / "estimates.json"
        if not path.exists():
            sys.exit(f"bench: {path} missing: did `cargo bench --features bench --bench model` run?")
        if since is not None and path.stat().st_mtime < since:
            sys.exit(f"bench: {path} is older than this run: the criterion bench {bench} did not run")
        return json.loads(path.read_text())["median"]["point_estimate"]

    out("ns_per_substep", f"{median_ns('substep'):.1f}")
    out("us_per_revolution", f"{median_ns('revolution') / 1e3:.2f}")
    omega, ppg102 = median_ns("cycle_constants_omega") / 1e3, median_ns("cycle_constants_ppg102") / 1e3
    out("us_cycle_constants_omega", f"{omega:.2f} (a new operating point, thread CPU time)")
    out("us_cycle_constants_ppg102",
        f"{ppg102:.2f} (a new operating point with the efficiency friction, eq. 25', thread CPU time)")
    out("ratio_cycle_constants_ppg102_omega",
        f"{ppg102 / omega:.2f} (the two timed in alternating batches; {goal(ppg102 / omega, 3.0)})")
    out("us_per_pv_loop_steady", f"{median_ns('pv_loop_steady') / 1e3:.2f} (the FMI 3 arrays' first read, one operating point)")
    out("us_per_pv_loop_360_operating_points",
        f"{median_ns('pv_loop_360_operating_points') / 1e3:.2f} (first read, every sample at its own operating point)")
    out("ns_per_cold_head_enthalpy", f"{median_ns('cold_head_enthalpy'):.1f} (H(T) of OFHC copper, 5-295 K)")
    out("ns_per_cold_head_temperature", f"{median_ns('cold_head_temperature'):.1f} (the node's T(E), 5-295 K)")
    out("ns_per_cold_head_step", f"{median_ns('cold_head_step'):.1f} (one step of the node: T(E), parasitics)")
    guard, before, after = (median_ns(b) for b in ("call_guard", "dostep_unguarded", "dostep_guarded"))
    out("ns_per_call_guard", f"{guard:.1f} (the per-instance reentrancy guard every call takes)")
    out("ns_per_dostep_unguarded", f"{before:.1f} (one substep on the FMI core, without the guard)")
    out("ns_per_dostep_guarded", f"{after:.1f} (the same with the guard, {after - before:+.1f} ns)")


# --- fmpy ------------------------------------------------------------------------------------

class Fmu:
    """The extracted FMU and its description."""

    def __init__(self, path: Path):
        self.path = path
        self.description = desc.read(path)
        self.directory = fmpy.extract(str(path))
        self.vr = {v.name: v.value_reference for v in self.description.variables}
        self.speed = float(self.description.variable("speed").start)
        self.substeps = int(self.description.variable("substeps").start)

    def slave(self, name: str = "bench") -> FMU2Slave:
        return FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=self.directory,
            modelIdentifier=self.description.identifier,
            instanceName=name,
        )

    def started(self, slave: FMU2Slave | None = None) -> FMU2Slave:
        """An instance in Step Complete at t = 0 (start values, no stop time)."""
        slave = slave or self.slave()
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        return slave

    def close(self) -> None:
        shutil.rmtree(self.directory, ignore_errors=True)


def dostep_overhead(fmu: Fmu, batches: int = 300, batch: int = 50) -> None:
    """One fmi2DoStep of 1/substeps revolution (one substep) against fmi2GetReal of one output,
    both through FMU2Slave's methods. The two calls are timed in alternating batches of `batch`
    calls (so that clock drift, frequency scaling and the neighbours' load hit both alike); each
    figure is the median of the per-call times of `batches` batches."""
    slave = fmu.started()
    h = 2.0 * math.pi / fmu.speed / fmu.substeps
    vr = [fmu.vr["pressure"]]
    t = 0.0
    get = slave.getReal
    step = slave.doStep
    clock = time.perf_counter_ns
    # Warm-up: caches, branch predictors, the first revolution.
    for _ in range(2 * fmu.substeps):
        step(t, h)
        t += h
        get(vr)
    steps, gets = [], []
    gc.disable()
    try:
        for _ in range(batches):
            t0 = clock()
            for _ in range(batch):
                step(t, h)
                t += h
            t1 = clock()
            for _ in range(batch):
                get(vr)
            t2 = clock()
            steps.append((t1 - t0) / batch)
            gets.append((t2 - t1) / batch)
    finally:
        gc.enable()
    slave.terminate()
    slave.freeInstance()
    do_step, get_real = statistics.median(steps), statistics.median(gets)
    out("ns_per_dostep_fmpy", f"{do_step:.0f}")
    out("ns_per_getreal_fmpy", f"{get_real:.0f}")
    out("dostep_overhead_ratio", f"{do_step / get_real:.3f}")


def realtime(fmu: Fmu, stop_time: float = 60.0, runs: int = 5) -> None:
    """OMEGA driven through FMU2Slave with a 1 s communication step for `stop_time` s, reading
    the cycle averages at every communication point as a master would. The wall time is that of
    the stepping loop (instantiation and initialization excluded); median of `runs` fresh runs."""
    names = ["cycle.net_cooling_power", "cycle.input_power", "cycle.COP", "shaft_torque",
             "energy.input", "revolutions"]
    vr = [fmu.vr[n] for n in names]
    walls = []
    last = None
    for _ in range(runs):
        slave = fmu.started()
        t, h = 0.0, 1.0
        steps = round(stop_time / h)
        t0 = time.perf_counter()
        for _ in range(steps):
            slave.doStep(t, h)
            t += h
            last = slave.getReal(vr)
        walls.append(time.perf_counter() - t0)
        slave.terminate()
        slave.freeInstance()
    wall = statistics.median(walls)
    revolutions = last[-1]
    out("realtime_factor", f"{stop_time / wall:.0f}")
    out("us_per_revolution_fmpy", f"{wall / revolutions * 1e6:.2f}")


def median_dostep_us(fmu: Fmu, integers: dict[str, int], h: float, changing: bool, steps: int,
                     warm_up: int, reals: dict[str, float] | None = None,
                     base: float | None = None) -> float:
    """The median [us] over `steps` calls of fmi2DoStep alone (FMU2Slave.doStep) of `h` seconds,
    after `warm_up` calls, on an instance started with the integer or enumeration values
    `integers` and the real values `reals`; with `changing`, T_cold is set to base + 0.01 (k mod
    7) K (fmi2SetReal, outside the timing) before each step (base: T_cold's start value)."""
    slave = fmu.slave()
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    for name, value in integers.items():
        slave.setInteger([fmu.vr[name]], [value])
    for name, value in (reals or {}).items():
        slave.setReal([fmu.vr[name]], [value])
    slave.exitInitializationMode()
    t_cold = [fmu.vr["T_cold"]]
    if base is None:
        base = float(fmu.description.variable("T_cold").start)
    clock = time.perf_counter_ns
    t, times = 0.0, []
    gc.disable()
    try:
        for k in range(steps + warm_up):
            if changing:
                slave.setReal(t_cold, [base + 0.01 * (k % 7)])
            t0 = clock()
            slave.doStep(t, h)
            t1 = clock()
            t += h
            if k >= warm_up:
                times.append(t1 - t0)
    finally:
        gc.enable()
    slave.terminate()
    slave.freeInstance()
    return statistics.median(times) / 1e3


def long_steps(fmu: Fmu, steps: int = 300) -> None:
    """Issue 12: what a doStep costs as a thermal master drives it. Each figure is the median
    over `steps` calls of fmi2DoStep alone (FMU2Slave.doStep), after a warm-up: one substep
    (1/substeps revolution) at constant inputs; 1 s (30 revolutions at 1800 rpm) at constant
    inputs; 1 s with T_cold changed (fmi2SetReal, outside the timing) before each step, in both
    time resolutions. Ratios are against the one-substep step."""
    items = None
    if "time_resolution" in fmu.vr:
        items = {i.name: i.value for i in fmu.description.variable("time_resolution").items}

    def median_us(h: float, changing: bool, mode: str | None = None) -> float:
        integers = {} if mode is None else {"time_resolution": items[mode]}
        return median_dostep_us(fmu, integers, h, changing, steps, warm_up=20)

    one = median_us(2.0 * math.pi / fmu.speed / fmu.substeps, False)
    constant = median_us(1.0, False)
    out("us_per_dostep_one_substep", f"{one:.2f}")
    out("us_per_dostep_1s_constant", f"{constant:.2f} ({constant / one:.2f}x one substep; target <= 3x)")
    out("realtime_factor_1s_constant", f"{1e6 / constant:.0f}")
    changing = median_us(1.0, True)
    out("us_per_dostep_1s_changing", f"{changing:.2f} (crank_angle, {changing / one:.2f}x one substep)")
    if items is None:
        out("us_per_dostep_1s_changing_cycle_average", "n/a (no time_resolution in this FMU)")
        return
    averaged = median_us(1.0, True, "cycle_average")
    out("us_per_dostep_1s_changing_cycle_average",
        f"{averaged:.2f} ({averaged / one:.2f}x one substep; target <= 10x)")
    averaged_constant = median_us(1.0, False, "cycle_average")
    out("us_per_dostep_1s_constant_cycle_average", f"{averaged_constant:.2f}")


MODES = ("speed", "cold_temperature", "bus_power")
RESOLUTIONS = ("crank_angle", "cycle_average")


def control_modes(fmu: Fmu, steps: int = 200) -> dict[str, float]:
    """Issue 30: a 1 s doStep in each control mode (model reference §16) and time resolution,
    with the same settings in every mode so that the modes compare: OMEGA with its drive on
    (drive.model = bldc), T_cold = T_setpoint, and in bus_power mode a constant feasible
    bus_power_demand, the speed mode's cycle.bus_power at that point after a minute (the speed it
    gives is the speed input's). `steady`: the inputs constant; `changing`: T_cold set to
    T_setpoint + 0.01 (k mod 7) K (fmi2SetReal, outside the timing) before each step, as during a
    cooldown. `cold_temperature` and `bus_power` choose the speed at each control.period.
    Medians over `steps`; ratio_{kind}_{mode}_speed_{resolution}: a regulating mode's step over
    the speed mode's of the same kind, with the issue's goals (steady <= 1.5, changing <= 3)."""
    if "control.mode" not in fmu.vr:
        out("us_per_dostep_1s_changing_control", "n/a (no control.mode in this FMU)")
        return {}
    enums = {name: {i.name: i.value for i in fmu.description.variable(name).items}
             for name in ("control.mode", "time_resolution", "drive.model")}
    set_point = float(fmu.description.variable("T_setpoint").start)

    def integers(mode: str, resolution: str) -> dict[str, int]:
        return {name: enums[name][item] for name, item in
                (("control.mode", mode), ("time_resolution", resolution), ("drive.model", "bldc"))}

    def demand(resolution: str) -> float:
        slave = fmu.slave()
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        for name, value in integers("speed", resolution).items():
            slave.setInteger([fmu.vr[name]], [value])
        slave.setReal([fmu.vr["T_cold"]], [set_point])
        slave.exitInitializationMode()
        for k in range(60):
            slave.doStep(float(k), 1.0)
        power = slave.getReal([fmu.vr["cycle.bus_power"]])[0]
        slave.terminate()
        slave.freeInstance()
        return power

    figures = {}
    for resolution in RESOLUTIONS:
        reals = {"T_cold": set_point, "bus_power_demand": demand(resolution)}
        for kind in ("steady", "changing"):
            for mode in MODES:
                us = median_dostep_us(fmu, integers(mode, resolution), 1.0, kind == "changing", steps,
                                      warm_up=5, reals=reals, base=set_point)
                name = f"us_per_dostep_1s_{kind}_{mode}_{resolution}"
                figures[name] = us
                out(name, f"{us:.2f}")
            for mode in MODES[1:]:
                ratio = (figures[f"us_per_dostep_1s_{kind}_{mode}_{resolution}"]
                         / figures[f"us_per_dostep_1s_{kind}_speed_{resolution}"])
                out(f"ratio_{kind}_{mode}_speed_{resolution}",
                    f"{ratio:.2f} (the {mode} step over the speed mode's; "
                    f"{goal(ratio, 1.5 if kind == 'steady' else 3.0)})")
    return figures


def week_fmu(path: Path | None) -> None:
    """week_fmu_s_{mode}_{resolution}_{steady|cooldown}: the FMU's own time for a simulated week
    at 1 s steps, the sum of the doStep durations without Python in the loop (benches/week.rs,
    whose record `path` holds; its header says how), with the issue's goals (<= 2 s steady,
    <= 10 s during a cooldown), and the thread's CPU time over the same loop (the wall sum less
    the time other processes held the core). A week projected past the bench's budget is
    extrapolated from its first simulated hour, and says so."""
    if path is None:
        return
    records = json.loads(path.read_text())
    for resolution in RESOLUTIONS:
        for mode in MODES:
            for kind, bound in (("steady", 2.0), ("cooldown", 10.0)):
                week_line(records, f"week_fmu_s_{mode}_{resolution}_{kind}", bound)
    lumped_weeks(records)


def week_line(records: dict, name: str, bound: float) -> dict:
    """Prints the week `name` of `records` with its CPU time and the goal `bound` [s]; its record."""
    r = records[name]
    how = ("a whole week" if r["steps"] == r["week_steps"]
           else f"extrapolated from its first {r['steps']} steps")
    out(name, f"{r['seconds']:.3f} ({how}; CPU time {r['cpu_seconds']:.3f} s; "
              f"{goal(r['seconds'], bound, ' s')})")
    return r


def lumped_weeks(records: dict) -> None:
    """week_fmu_s_{mode}_{resolution}_lumped_{steady|cooldown}: the same week with the FMU's
    own cold head (benches/week.rs: 0.1 kg of copper, 0.3 W), settled at its set point or
    cooling down from 300 K, with the goals of the week (<= 2 s, <= 10 s) and, per 1 s step, the
    ratio to the speed mode's week with the T_cold input (<= 1.5 settled, <= 3 cooling down)."""
    for resolution in RESOLUTIONS:
        for mode in ("speed", "cold_temperature"):
            for kind, bound, ratio_bound in (("steady", 2.0, 1.5), ("cooldown", 10.0, 3.0)):
                r = week_line(records, f"week_fmu_s_{mode}_{resolution}_lumped_{kind}", bound)
                base = records[f"week_fmu_s_speed_{resolution}_{kind}"]["seconds"]
                ratio = r["seconds"] / base
                out(f"ratio_week_{mode}_{resolution}_lumped_{kind}_speed",
                    f"{ratio:.2f} ({1e6 * r['seconds'] / r['week_steps']:.1f} us a 1 s step; "
                    f"{goal(ratio, ratio_bound)})")


def cooldown_fmu(fmu: Fmu) -> None:
    """cooldown_fmu_s: the seconds spent in the FMU's calls (setReal, doStep, getReal) during
    scripts/cooldown's run (OMEGA, 1800 s, 0.1 s steps), per time resolution, and in
    cycle_average with 1 s steps (the step a thermal model would take without the ripple)."""
    from contextlib import redirect_stdout

    from .cooldown import cooldown

    def seconds(**kwargs) -> float:
        # The FMU's notices (fmpy's logger prints them) go to stderr: stdout is one figure a line.
        with redirect_stdout(sys.stderr):
            return cooldown(fmu_path=fmu.path, **kwargs)["fmu_seconds"]

    out("cooldown_fmu_s", f"{seconds():.3f} (crank_angle, 0.1 s steps)")
    if "time_resolution" not in fmu.vr:
        return
    for step in (0.1, 1.0, 2.0, 5.0):
        out(f"cooldown_fmu_s_cycle_average_{step:g}s_steps",
            f"{seconds(step=step, time_resolution='cycle_average'):.3f}")


def state_size(fmu: Fmu) -> None:
    """fmi2SerializedFMUstateSize of a state taken after one revolution."""
    slave = fmu.started()
    h = 2.0 * math.pi / fmu.speed
    slave.doStep(0.0, h)
    state = slave.getFMUstate()
    size = ctypes.c_size_t()
    slave.fmi2SerializedFMUstateSize(slave.component, state, ctypes.byref(size))
    slave.freeFMUstate(state)
    slave.terminate()
    slave.freeInstance()
    out("state_bytes", size.value)


class _Mallinfo2(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in
                ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks",
                 "uordblks", "fordblks", "keepcost")]


def _heap_bytes() -> int | None:
    """Bytes of the C heap in use (glibc mallinfo2: allocated ordinary chunks + mmapped
    chunks), None where mallinfo2 is not available."""
    try:
        libc = ctypes.CDLL(None)
        f = libc.mallinfo2
    except (OSError, AttributeError):
        return None
    f.restype = _Mallinfo2
    m = f()
    return m.uordblks + m.hblkhd


def _rss_bytes() -> int:
    with open("/proc/self/statm") as s:
        return int(s.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def instance_memory(fmu: Fmu, n: int = 200) -> None:
    """One instance's memory, as the growth of the C heap over creating `n` instances.

    Method: `n` FMU2Slave objects are made first (they share one dlopen of the library; their
    Python-side function tables are not the FMU's memory and are excluded by being made before
    the first reading). Then each is instantiated, initialized and stepped by one revolution, so
    that every allocation of a running instance (the fmi2Component, the simulation, its warning
    sets, the logger) is live. The FMU allocates with the C allocator (Rust's System allocator
    is malloc), so glibc's mallinfo2 (uordblks + hblkhd: bytes handed out by malloc, with the
    allocator's 16-byte chunk headers) counts exactly what the instances hold; the small Python
    objects fmpy makes per call (c_void_p, argument arrays) live in CPython's own arenas, not in
    malloc's. instance_bytes = growth / n. The resident set (RSS) growth over the same creations,
    page-granular and including any heap fragmentation, is printed as a cross-check."""
    slaves = [fmu.slave(f"bench{k}") for k in range(n)]
    h = 2.0 * math.pi / fmu.speed
    gc.collect()
    heap0, rss0 = _heap_bytes(), _rss_bytes()
    for s in slaves:
        fmu.started(s)
        s.doStep(0.0, h)
    gc.collect()
    heap1, rss1 = _heap_bytes(), _rss_bytes()
    for s in slaves:
        s.terminate()
        s.freeInstance()
    if heap0 is None:
        out("instance_bytes", f"{(rss1 - rss0) / n:.0f} (RSS growth: mallinfo2 unavailable)")
    else:
        out("instance_bytes", f"{(heap1 - heap0) / n:.0f}")
        out("instance_rss_bytes", f"{(rss1 - rss0) / n:.0f}")


def reproduce(skip: bool) -> None:
    script = ROOT / "scripts" / "reproduce"
    if skip:
        out("reproduce_wall_s", "skipped (--skip-reproduce)")
        return
    if not (script.exists() and os.access(script, os.X_OK)):
        out("reproduce_wall_s", "not available (scripts/reproduce missing)")
        return
    log = ROOT / "target" / "bench" / "reproduce.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w") as f:
        t0 = time.perf_counter()
        code = subprocess.run([str(script)], cwd=ROOT, stdout=f, stderr=subprocess.STDOUT).returncode
        wall = time.perf_counter() - t0
    if code != 0:
        out("reproduce_wall_s", f"failed (exit {code} after {wall:.1f} s; see {log.relative_to(ROOT)})")
    else:
        out("reproduce_wall_s", f"{wall:.1f}")


def calibrate(runs: int = 5) -> None:
    """calibrate_s (issue #16): the three-parameter fit of tests/data/calibration-example.csv
    (20 points, 40 measurements) by the Rust tool, median of `runs`, with the forward and the
    central finite-difference Jacobian; calibrate_wall_s: one whole scripts/calibrate (setup,
    units, fit, report)."""
    report = ROOT / "target" / "bench" / "calibrate"
    fit = "regenerator.wire_diameter,friction.multiplier,conduction.conductivity"
    t0 = time.perf_counter()
    r = subprocess.run([str(ROOT / "scripts" / "calibrate"), "--data", "tests/data/calibration-example.csv",
                        "--fit", fit, "--report", str(report)], cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        out("calibrate_s", f"failed (exit {r.returncode}: {r.stderr.strip()})")
        return
    for jacobian in ("forward", "central"):
        seconds, evaluations = [], 0
        for _ in range(runs):
            subprocess.run([str(ROOT / "target" / "release" / "calibrate"), "--data", str(report / "data-si.csv"),
                            "--fit", fit, "--jacobian", jacobian, "--json", str(report / "bench.json")],
                           cwd=ROOT, capture_output=True, check=True)
            record = json.loads((report / "bench.json").read_text())
            seconds.append(record["seconds"])
            evaluations = record["evaluations"]
        name = "calibrate_s" if jacobian == "forward" else "calibrate_central_s"
        out(name, f"{statistics.median(seconds):.4f} ({evaluations} evaluations of 20 points, "
                  f"{record['iterations']} iterations, {jacobian} Jacobian)")
    out("calibrate_wall_s", f"{wall:.2f}")


def main() -> None:
    parser = cli.parser("scripts/bench", __doc__)
    parser.add_argument("--fmu", type=Path, required=True)
    parser.add_argument("--criterion", type=Path, help="criterion's output directory")
    parser.add_argument("--since", type=float, help="estimates.json older than this (epoch s) are stale")
    parser.add_argument("--week", type=Path, help="benches/week.rs's record (week_fmu_s_* figures)")
    parser.add_argument("--skip-reproduce", action="store_true")
    args = parser.parse_args()

    machine()
    if args.criterion is not None:
        criterion(args.criterion, args.since)
    fmu = Fmu(args.fmu)
    try:
        dostep_overhead(fmu)
        realtime(fmu)
        long_steps(fmu)
        control_modes(fmu)
        week_fmu(args.week)
        cooldown_fmu(fmu)
        state_size(fmu)
        instance_memory(fmu)
    finally:
        fmu.close()
    calibrate()
    from . import optimize_bench

    optimize_bench.run(out)
    reproduce(args.skip_reproduce)


if __name__ == "__main__":
    cli.run_main(main, "bench")
