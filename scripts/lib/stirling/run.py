"""scripts/run: simulate a cooler with fmpy, print its energy and exergy budget, write a CSV of the
run and the pV diagram of the last revolution.

Values are SI unless a unit is given in brackets: --set T_cold=80 --set 'speed[rpm]=1500'
--set 'displacer.gap[um]=120' --set 'mean_pressure[bar]=8'. Variables a preset does not set keep
the FMU's start values. At speed 0 the cooler is at rest and the budget is the parasitic leak.

What the CSV holds: --output NAME ... (default: time, pressures, volumes, torque and the main
cycle averages; `--output all` for every variable), one row every --interval seconds (default:
every communication step for runs up to 20 000 steps, else 20 000 rows over the run).
"""

from __future__ import annotations

import csv
import math
import time
from pathlib import Path

from . import cli, paths, units, values
from . import description as desc
from .errors import UserError

np = cli.lazy("numpy")
budget = cli.lazy("stirling.budget")
fmu = cli.lazy("stirling.fmu")

SERIES = ["pressure", "pressure_compression", "pressure_expansion", "volume_compression", "volume_expansion",
          "shaft_torque", "cycle.net_cooling_power", "cycle.input_power", "cycle.COP"]
PV = ["pressure", "pressure_compression", "pressure_expansion", "volume_compression", "volume_expansion"]
MAX_ROWS = 20_000


def arguments(argv=None):
    p = cli.parser("scripts/run", __doc__)
    p.add_argument("--preset", default="omega",
                   help="omega (calibrated, default), omega-uncalibrated, ppg102 or an .ssv file")
    p.add_argument("--stop-time", type=float, default=1.0, metavar="S", help="simulated time (s), default 1")
    p.add_argument("--steps-per-revolution", type=int, default=72, metavar="N",
                   help="communication steps per revolution (default 72)")
    p.add_argument("--set", action="append", default=[], metavar="NAME[UNIT]=VALUE",
                   help="a parameter or input start value, e.g. T_cold=80 or 'speed[rpm]=1500'")
    p.add_argument("--output", nargs="+", metavar="NAME",
                   help="the CSV's columns (default: pressures, volumes, torque, main cycle averages; 'all': every variable)")
    p.add_argument("--interval", type=float, metavar="S",
                   help="one CSV row every S seconds (default: every step, at most 20 000 rows)")
    p.add_argument("--out", type=Path, default=paths.ROOT / "report" / "run",
                   help="folder for the CSV and the PNG (default report/run)")
    p.add_argument("--fmu", type=Path, default=paths.FMU_PATH, help="the .fmu (default: $STIRLING_FMU, the linux64 package the verb built, target/fmu/linux64/)")
    return p.parse_args(argv)


def main(argv=None) -> None:
    args = arguments(argv)
    if not math.isfinite(args.stop_time) or args.stop_time <= 0:
        raise UserError(f"--stop-time {args.stop_time:g}: a run of no time has nothing to average; give a positive "
                        "time (one revolution at 1800 rpm is 33 ms)")
    if args.steps_per_revolution < 1:
        raise UserError("--steps-per-revolution must be at least 1")
    if args.interval is not None and not args.interval > 0:
        raise UserError("--interval must be a positive time (s)")
    d = desc.read(args.fmu)
    overrides = dict(values.assignment(s, args.fmu) for s in args.set)
    start = values.start_values(args.preset, overrides, fmu=args.fmu)
    full = values.resolved(start, fmu=args.fmu)
    stem = Path(str(args.preset)).stem
    speed = float(full["speed"])
    at_rest = speed == 0
    period = fmu.period(full)
    step = min(args.stop_time, 0.01) if at_rest else period / args.steps_per_revolution
    n_steps = math.ceil(args.stop_time / step - 1e-9)

    columns = csv_columns(args.output, d)
    # Recorded every --interval only (a 60 s run at 72 steps a revolution has 130 000 steps).
    if args.interval:
        interval = step * max(1, round(args.interval / step))
    else:  # every step, or as many steps apart as keep the rows at MAX_ROWS
        interval = step * max(1, math.ceil(n_steps / MAX_ROWS - 1e-9))
    fine = interval == step
    recorded = list(dict.fromkeys([c for c in columns if c != "time"] + (PV if fine else [])
                                  + fmu.cycle_names(d) + ["revolutions"]))
    log = cli.FmuLog()
    started = time.perf_counter()
    result = fmu.simulate(start, args.stop_time, step, recorded, args.fmu, log, interval=interval)
    wall = time.perf_counter() - started
    last = result[-1]

    rpm = speed * 30 / math.pi
    state = "at rest (speed 0)" if at_rest else f"{last['revolutions']:.1f} revolutions at {rpm:.0f} rpm"
    print(f"StirlingCryocooler.fmu, preset '{stem}': {args.stop_time:g} s simulated ({state}, "
          f"T_cold {full['T_cold']:g} K, T_hot {full['T_hot']:g} K) in {wall:.2f} s wall time")
    for message in dict.fromkeys(log.notices):
        print(f"FMU notice: {message}")
    print()
    u = budget.power_unit(last)
    if at_rest:
        print("At rest the shaft does not turn: no cycle, no input power; the cold end takes the parasitic "
              f"leak, net cooling {u.show(last['cycle.net_cooling_power']):.2f} {u.label}.\n")
    else:
        if args.stop_time < period:
            print(f"The run is shorter than one revolution ({1e3 * period:.1f} ms): the cycle averages are those of "
                  "the steady cycle at these inputs.\n")
        print(f"net cooling power {u.show(last['cycle.net_cooling_power']):.2f} {u.label}, input power "
              f"{u.show(last['cycle.input_power']):.2f} {u.label}, COP {last['cycle.COP']:.4f}\n")
    print(budget.energy_budget(last, d, args.fmu))
    if not at_rest:
        print()
        print(budget.exergy_budget(last, d))
    if "cycle.bus_power" in last.dtype.names and last["cycle.bus_power"] != 0.0:
        print()
        print(budget.bus_budget(last))
    if stem == "ppg102":
        print()
        print(budget.table3(last))

    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / f"{stem}.csv"
    rows = write_csv(csv_path, result, columns, d)
    written = [f"{_rel(csv_path)} ({rows} rows, {len(columns)} columns in SI, one every {duration(interval)})"]
    if not at_rest:
        png = args.out / f"{stem}-pv.png"
        if not fine:
            # At constant inputs every revolution is the steady cycle (the model is periodic from
            # the first one): one revolution at the communication step gives the last one's pV.
            result = fmu.simulate(start, period, step, PV, args.fmu)
        pv_diagram(result, period, png, stem, d)
        written.append(_rel(png))
    print(f"\nwrote {' and '.join(written)}")


def csv_columns(requested: list[str] | None, d: desc.Description) -> list[str]:
    if requested is None:
        return ["time"] + SERIES
    if requested == ["all"]:
        return ["time"] + [v.name for v in d.variables if v.causality != "independent" and v.type != "String"]
    for name in requested:
        if name != "time":
            d.variable(name)
    return ["time"] + [n for n in requested if n != "time"]


def header(columns: list[str], d: desc.Description) -> list[str]:
    """The CSV's header: each column's name and SI unit, `pressure (Pa)`, `cycle.COP (-)`."""
    return [units.axis_label(c, units.Unit("s" if c == "time" else d.variable(c).unit)) for c in columns]


def write_csv(path: Path, result, columns: list[str], d: desc.Description) -> int:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header(columns, d))
        for r in result:
            w.writerow([_cell(r[c]) for c in columns])
    return len(result)


def duration(seconds: float) -> str:
    """A time for people: '13.9 ms', '1 s', '2.5 min'."""
    if seconds < 1:
        return f"{seconds * 1e3:.3g} ms"
    if seconds < 120:
        return f"{seconds:.3g} s"
    return f"{seconds / 60:.3g} min"


def _cell(x):
    if isinstance(x, (bool, np.bool_)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return f"{float(x):.10g}"
    return x


def _rel(p: Path) -> str:
    p = p.resolve()
    return str(p.relative_to(paths.ROOT)) if p.is_relative_to(paths.ROOT) else str(p)


def pv_diagram(result, period: float, path: Path, preset: str, d: desc.Description) -> None:
    """Pressure against the compression, expansion and total volume over the last revolution
    (volumes in mm³ for a small cooler, cm³ for a large one)."""
    from .figures import plt

    last_rev = result["time"] >= result["time"][-1] - period * (1 + 1e-9)
    r = result[last_rev]
    total = r["volume_compression"] + r["volume_expansion"]
    vu = units.for_magnitude("m3", total, d)
    pu = units.unit("pressure", None, d)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(vu.show(r["volume_compression"]), pu.show(r["pressure_compression"]), label="compression space")
    ax.plot(vu.show(r["volume_expansion"]), pu.show(r["pressure_expansion"]), label="expansion space")
    ax.plot(vu.show(total), pu.show(r["pressure"]), "k--", label="compression + expansion (uniform p)")
    ax.set_xlabel(f"volume ({vu.label})")
    ax.set_ylabel(f"pressure ({pu.label})")
    short = result["time"][-1] < period * (1 - 1e-9)
    ax.set_title(f"pV diagram, {'the part of a revolution simulated' if short else 'last revolution'} ({preset})")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    cli.run_main(main, "run")
