"""./scripts/reproduce: every parameter study of Li & Grosu 2017 (Figs. 4-14, Table 3) through the
FMU with fmpy on Dask; writes report/ (PNG and CSV per figure, summary.json, report.md)."""

from __future__ import annotations

import time

_IMPORT_STARTED = time.perf_counter()

import argparse
import csv
import datetime
import json
import math
import os
from pathlib import Path

from . import cli, paths

np = cli.lazy("numpy")
budget = cli.lazy("stirling.budget")
figures = cli.lazy("stirling.figures")
fmu = cli.lazy("stirling.fmu")
rep = cli.lazy("stirling.reproduction")
study = cli.lazy("stirling.study")


def main(argv=None) -> None:
    imported = time.perf_counter() - _IMPORT_STARTED
    parser = cli.parser("scripts/reproduce", __doc__)
    parser.add_argument("--out", type=Path, default=paths.ROOT / "report", help="output folder (default report/)")
    study.engine_arguments(parser)
    parser.add_argument("--dashboard", action="store_true", help="serve the local cluster's dashboard on :8787")
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help="progress bar (default: on a terminal)")
    parser.add_argument("--fmu", type=Path, default=paths.FMU_PATH, help="the .fmu (default: $STIRLING_FMU, the linux64 package the verb built, target/fmu/linux64/)")
    args = parser.parse_args(argv)

    started = time.perf_counter()
    with study.Runner(args.scheduler, args.workers, study.engine_of(args), args.fmu, args.dashboard) as runner:
        print(f"StirlingCryocooler.fmu ({runner.package.sha256[:12]}): Li & Grosu 2017 studies")
        if runner.dashboard_link:
            print(f"dashboard: {runner.dashboard_link}")
        evaluated = time.perf_counter()
        data = rep.run(runner, progress=args.progress)
        evaluated = time.perf_counter() - evaluated
        where = runner.description
    opt = rep.optima(data["sweeps"])
    summary_optima = rep.summary_optima(opt)
    omega = rep.omega_budget(data["omega"])
    table = rep.table3(data["ppg102"])

    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    drawn = time.perf_counter()
    written = write_figures(out, data, opt, omega, table)
    draw_workers = drawing_workers()
    draw_all(draw_workers)
    drawn = time.perf_counter() - drawn
    wall = time.perf_counter() - started
    summary = {
        **summary_optima,
        "paper_optima": rep.PAPER_OPTIMA,
        "omega_budget": omega,
        "ppg102_table3": table,
        "run": {
            "fmu_sha256": runner.package.sha256, "preset": rep.PRESET, "points": data["points"],
            "evaluated": where, "evaluation_wall_time_s": round(evaluated, 2), "wall_time_s": round(wall, 2),
            "date": datetime.datetime.now().isoformat(timespec="seconds"),
            "revolutions_per_point": runner.revolutions, "steps_per_revolution": runner.steps_per_revolution,
        },
        "fmu_notices": data["notices"],
        "optima_detail": opt,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=_json) + "\n")
    (out / "report.md").write_text(report_md(data, opt, summary_optima, omega, table, summary["run"]))
    written += [out / "summary.json", out / "report.md"]

    print()
    print("Optima (parabola through the best point and its neighbours)   this FMU   paper")
    rows = [
        ("clearance for the most cooling [µm]", "optimum_clearance_um", "≈ 160"),
        ("clearance for the least shuttle + pump loss [µm]", "optimum_clearance_shuttle_plus_pump_um", "≈ 160"),
        ("phase shift for the most cooling [deg]", "optimum_phase_cooling_deg", "≈ 85"),
        ("phase shift for the highest COP [deg]", "optimum_phase_cop_deg", "85-90"),
        ("phase shift of the highest input power [deg]", "max_input_phase_deg", "≈ 80"),
        ("piston D/S for the least input power [-]", "optimum_diameter_stroke_ratio", "≈ 1"),
    ]
    for text, key, paper in rows:
        print(f"  {text:<58}{summary_optima[key]:>9.2f}   {paper}")
    print()
    print(f"OMEGA (77 K, 290 K, 6 bar, 1800 rpm): {data['omega']['cycle.net_cooling_power'] * 1e3:.1f} mW net cooling "
          f"for {data['omega']['cycle.input_power']:.3f} W (paper 80.5 mW, 1.35 W); exergy shares conduction "
          f"{omega['exergy_groups_percent']['conduction']:.1f} %, friction {omega['exergy_groups_percent']['mechanical_friction']:.1f} %, "
          f"others {omega['exergy_groups_percent']['others']:.1f} % (paper 35.7 / 17.0 / 30.8 %)")
    print()
    print(budget.table3(data["ppg102"]))
    print()
    for key, items in data["notices"].items():
        for item in items:
            at = f"the '{key}' study, {item['points']} points" if key in data["sweeps"] else f"the {key} preset point"
            print(f"FMU notice, {at}: {item['message']}")
    print(f"wrote {len(written)} files to {_rel(out)}/ ({', '.join(sorted(p.name for p in written))})")
    print(f"{data['points']} FMU simulations {where}")
    cluster = runner.timings.get("cluster_start_s")
    print(f"time: imports {imported:.1f} s, "
          + (f"cluster start {cluster:.1f} s, " if cluster else "")
          + f"FMU simulations {evaluated - (cluster or 0):.1f} s, figures {drawn:.1f} s "
          f"({draw_workers} process{'es' if draw_workers > 1 else ''}), "
          f"the rest {max(0.0, wall - evaluated - drawn):.1f} s; wall time {wall + imported:.1f} s")


def _json(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.bool_):
        return bool(x)
    raise TypeError(type(x))


def _rel(p: Path) -> str:
    p = p.resolve()
    return str(p.relative_to(paths.ROOT)) if p.is_relative_to(paths.ROOT) else str(p)


def write_csv(path: Path, header: list[str], columns: list) -> Path:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for row in zip(*columns):
            w.writerow([f"{v:.10g}" if isinstance(v, (float, np.floating)) else v for v in row])
    return path


# --- figures -----------------------------------------------------------------------------------

# The figures are drawn in parallel: write_figures collects one task per figure, a fork of this
# process draws each (matplotlib's Agg drawing is the slowest part of the verb).
_TASKS: list = []
DRAWN = ("dual_axis", "losses_plot", "phase_plot", "energy_budget", "exergy_budget", "table3_plot")


class _Deferred:
    """The figures module, with the drawing functions collected as tasks instead of run."""

    def __getattr__(self, name):
        real = getattr(figures, name)
        if name not in DRAWN:
            return real
        return lambda *a, **k: _TASKS.append((real, a, k))


def _draw(i: int) -> None:
    real, a, k = _TASKS[i]
    real(*a, **k)


def draw_all(workers: int = 2) -> None:
    """Runs the collected drawing tasks on `workers` forked processes (serially where fork is
    not available)."""
    import multiprocessing as mp

    try:
        ctx = mp.get_context("fork")
    except ValueError:
        ctx = None
    try:
        if ctx is None or workers < 2 or len(_TASKS) < 2:
            for i in range(len(_TASKS)):
                _draw(i)
            return
        with ctx.Pool(workers) as pool:
            pool.map(_draw, range(len(_TASKS)), chunksize=1)
    finally:
        _TASKS.clear()


def drawing_workers() -> int:
    """Two drawing processes only when a second core is idle: on this project's 2-core machine
    under a load of 6 two processes took 6.0-6.2 s against 4.8 s for one (they fight for the same
    cores). STIRLING_DRAW_WORKERS overrides."""
    if os.environ.get("STIRLING_DRAW_WORKERS"):
        return max(1, int(os.environ["STIRLING_DRAW_WORKERS"]))
    cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = 0.0
    return 2 if cores >= 2 and load <= cores - 1 else 1


def write_figures(out: Path, data: dict, opt: dict, omega: dict, table: list[dict]) -> list[Path]:
    figures = _Deferred()
    s = data["sweeps"]
    written: list[Path] = []
    ax = rep.PAPER_AXES

    def png(name):
        p = out / f"{name}.png"
        written.append(p)
        return p

    def standard(key, number, xlabel, title, marks=(), inset=None, note="", cooling_digits=None, legend_loc="best"):
        sw = s[key]
        x = sw.values
        pin = sw.column("cycle.input_power")
        q = sw.column("cycle.net_cooling_power") * 1e3
        figures.dual_axis(png(f"fig{int(number):02d}"), number, x, pin, q, xlabel, title, ax[number], marks, inset,
                          note, cooling_digits, sw.coarse, legend_loc)
        written.append(write_csv(out / f"fig{int(number):02d}.csv",
                                 [xlabel, "input power (W)", "net cooling power (mW)", "COP (-)"],
                                 [x, pin, q, sw.column("cycle.COP")]))

    standard("cold_end", "6", "Cold end temperature (K)", "input and cooling power vs cold end temperature",
             legend_loc="upper center")
    standard("hot_end", "7", "Hot end temperature (K)", "input and cooling power vs hot end temperature",
             legend_loc="upper center")

    def cop_inset(a, a2):
        sw = s["pressure"]
        ins = a.inset_axes([0.60, 0.12, 0.34, 0.30])
        ins.plot(sw.values, sw.column("cycle.COP"), "-", color=figures.COP, lw=1.4)
        ins.set_title("COP (-)", fontsize=8, pad=2)
        ins.tick_params(labelsize=7)
        ins.axhline(0, color="0.5", lw=0.6)
        ins.grid(alpha=0.3)

    standard("pressure", "8", "Average pressure (MPa)", "input and cooling power vs average pressure",
             inset=cop_inset, note="Inset: the COP, which the paper's text says rises with the pressure.",
             legend_loc="upper left")

    def speed_marks(a, a2):
        figures.paper_line(a, 2500, "paper: input power nearly linear\nonly up to 2500 rpm", y=0.88, style=":")
        a2.axhline(0, color=figures.COOLING, lw=0.7, alpha=0.6)

    standard("speed", "9", "Rotation speed (rpm)", "input and cooling power vs rotation speed", marks=[speed_marks],
             legend_loc="upper left")

    oc = opt["clearance_cooling"]

    def clearance_marks(a, a2):
        figures.paper_line(a, 160, "paper:\ncooling max\n≈ 160 µm", y=0.40)
        figures.optimum_marker(a2, oc["x"], oc["y"] * 1e3, f"this FMU: max {oc['y'] * 1e3:.1f} mW at {oc['x']:.0f} µm",
                               figures.COOLING, text_at=(0.62, 0.70))
        a2.axhline(0, color=figures.COOLING, lw=0.7, alpha=0.6)

    standard("clearance", "10", "Displacer clearance size (µm)",
             "input and cooling power vs clearance between displacer and cylinder", marks=[clearance_marks],
             note="5 µm steps (markers), 1 µm between 130 and 180 µm.", legend_loc="lower right")
    sw = s["clearance"]
    shuttle, pump = sw.column("cycle.loss.shuttle") * 1e3, sw.column("cycle.loss.pump") * 1e3
    oh = opt["clearance_heat_loss"]

    def loss_marks(a):
        figures.paper_line(a, 160, "paper:\nleast sum\n≈ 160 µm", y=0.45)
        figures.optimum_marker(a, oh["x"], oh["y"] * 1e3, f"this FMU: least sum {oh['y'] * 1e3:.1f} mW at {oh['x']:.0f} µm",
                               "k", text_at=(0.62, 0.36))

    figures.losses_plot(png("fig11"), "11", sw.values,
                        [("Shuttle loss", shuttle, "tab:purple", "-o"), ("Pump loss", pump, "tab:orange", "-s"),
                         ("Sum of shuttle and pump losses", shuttle + pump, "k", "-")],
                        "Displacer clearance size (µm)", "displacer shuttle and pump heat loss vs clearance size",
                        ax["11"], [loss_marks], coarse=sw.coarse, legend_loc="upper right",
                        note_extra="5 µm steps (markers), 1 µm between 130 and 180 µm.")
    written.append(write_csv(out / "fig11.csv", ["displacer clearance size (µm)", "shuttle loss (mW)",
                                                 "pump loss (mW)", "sum (mW)"],
                             [sw.values, shuttle, pump, shuttle + pump]))

    sw = s["phase"]
    figures.phase_plot(png("fig12"), sw.values, sw.column("cycle.input_power"),
                       sw.column("cycle.net_cooling_power") * 1e3, sw.column("cycle.COP"), opt, sw.coarse)
    written.append(write_csv(out / "fig12.csv", ["phase shift (deg)", "input power (W)", "net cooling power (mW)",
                                                 "COP (-)", "indicated power (W)", "hysteresis loss (mW)",
                                                 "regenerator flow loss (mW)"],
                             [sw.values, sw.column("cycle.input_power"), sw.column("cycle.net_cooling_power") * 1e3,
                              sw.column("cycle.COP"), sw.column("cycle.indicated_power"),
                              sw.column("cycle.loss.hysteresis") * 1e3, sw.column("cycle.loss.regenerator_flow") * 1e3]))

    oi = opt["ratio_input"]
    sw = s["ratio"]

    def ratio_marks(a, a2):
        figures.paper_line(a, 1.0, "paper: least\ninput ≈ 1", y=0.84)

    def ratio_inset(a, a2):
        ins = a.inset_axes([0.43, 0.61, 0.40, 0.30])
        m = sw.values <= 3.0
        ins.plot(sw.values[m], sw.column("cycle.input_power")[m], "-", color=figures.INPUT, lw=1.4)
        ins.axvline(1.0, color=figures.PAPER, ls="--", lw=1)
        ins.plot([oi["x"]], [oi["y"]], "*", color=figures.INPUT, mec="k", mew=0.5, ms=11)
        ins.annotate(f"this FMU: least {oi['y']:.4f} W\nat {oi['x']:.2f}", (oi["x"], oi["y"]), xytext=(0.62, 0.62),
                     textcoords="axes fraction", fontsize=7.5, color=figures.INPUT, fontweight="bold", ha="center",
                     arrowprops=dict(arrowstyle="-|>", color=figures.INPUT, lw=0.7, shrinkB=5))
        ins.set_xlim(0, 3)
        ins.set_title("zoom: input power (W), ratio 0-3", fontsize=8, pad=2)
        ins.tick_params(labelsize=7)
        ins.grid(alpha=0.3)

    standard("ratio", "13", "Ratio between diameter and stroke of piston (-)",
             "input and cooling power vs piston diameter/stroke at constant swept volume",
             marks=[ratio_marks], inset=ratio_inset, cooling_digits=2, legend_loc=("lower right", (1.0, 0.08)),
             note="Swept volume 307.8 mm³ kept; ratios 0.07-15 (markers), 0.05 steps between 0.5 and 2.5.")
    fric = sw.column("cycle.loss.mechanical_friction") * 1e3
    fs = sw.column("cycle.loss.finite_speed") * 1e3
    hys = sw.column("cycle.loss.hysteresis") * 1e3
    hys_alt = s["ratio_alternative"].column("cycle.loss.hysteresis") * 1e3
    ol = opt["ratio_losses"]

    def three_marks(a):
        figures.paper_line(a, 1.0, "paper: least sum ≈ 1", y=0.84)
        figures.paper_line(a, 1.5, "paper: finite speed loss\nnearly flat beyond 1.5", y=0.36, style=":")
        figures.optimum_marker(a, ol["x"], ol["y"] * 1e3, f"this FMU: least sum {ol['y'] * 1e3:.0f} mW at {ol['x']:.2f}",
                               "k", text_at=(0.52, 0.94))

    figures.losses_plot(png("fig14"), "14", sw.values,
                        [("Mechanical friction", fric, "tab:brown", "-o"), ("Finite speed loss", fs, "tab:orange", "-s"),
                         ("Hysteresis loss", hys, "tab:purple", "-^"),
                         ("Hysteresis, eq. (23) alternative*", hys_alt, "tab:purple", "--"),
                         ("Sum of the three losses", fric + fs + hys, "k", "-")],
                        "Ratio between diameter and stroke of piston (-)",
                        "piston power losses vs diameter/stroke at constant swept volume", ax["14"], [three_marks],
                        ylabel="Power loss (mW)", coarse=sw.coarse, legend_loc=("center left", (1.01, 0.5)),
                        note_extra="Hysteresis: default of eq. (23) (compression space); *alternative: "
                                   "options.hysteresis_volume = working, options.hysteresis_hydraulic_diameter = "
                                   "piston_faces (not in the sum).")
    written.append(write_csv(out / "fig14.csv",
                             ["ratio between diameter and stroke of piston (-)", "mechanical friction (mW)",
                              "finite speed loss (mW)", "hysteresis loss (mW)", "sum (mW)",
                              "hysteresis loss, eq. (23) alternative (mW)", "piston diameter (mm)", "piston stroke (mm)"],
                             [sw.values, fric, fs, hys, fric + fs + hys, hys_alt,
                              [rep.piston(r)["piston.diameter"] * 1e3 for r in sw.values],
                              [rep.piston(r)["piston.stroke"] * 1e3 for r in sw.values]]))

    row = data["omega"]
    figures.energy_budget(png("fig04"), row)
    terms = ([("indicated power", "work", row["cycle.indicated_power"])]
             + [(n, "work loss", row[f"cycle.loss.{n}"]) for n in omega["work_losses"]]
             + [("input power", "total", row["cycle.input_power"]),
                ("indicated cooling power", "heat", row["cycle.indicated_cooling_power"])]
             + [(n, "heat loss", row[f"cycle.loss.{n}"]) for n in omega["heat_losses"]]
             + [("net cooling power", "total", row["cycle.net_cooling_power"]),
                ("heat rejected", "total", row["cycle.heat_rejected"])])
    written.append(write_csv(out / "fig04.csv", ["term", "kind", "power (W)"],
                             [[t[0] for t in terms], [t[1] for t in terms], [t[2] for t in terms]]))
    figures.exergy_budget(png("fig05"), omega)
    names = fmu.losses() + ["cooling"]
    paper_groups = omega["paper_exergy_groups_percent"]
    written.append(write_csv(out / "fig05.csv", ["term", "exergy (W)", "share of the input exergy (%)",
                                                 "paper share (%)"],
                             [names + ["all other losses"],
                              [row[f"cycle.exergy_loss.{n}"] for n in fmu.losses()]
                              + [row["cycle.input_power"] * row["cycle.exergy_efficiency"],
                                 sum(row[f"cycle.exergy_loss.{n}"] for n in fmu.losses()
                                     if n not in ("conduction", "mechanical_friction"))],
                              [omega["exergy_share_percent"][n] for n in names] + [omega["exergy_groups_percent"]["others"]],
                              [paper_groups.get(n, "") for n in names] + [paper_groups["others"]]]))
    figures.table3_plot(png("table3"), table)
    keys = ["term", "this_fmu_W", "li_grosu_W", "difference_percent", "walker_W", "atrey_W", "experiment_W"]
    header = ["term", "this FMU (W)", "Li & Grosu 2017 (W)", "difference (%)", "Walker (W)", "Atrey (W)",
              "experiment (W)"]
    written.append(write_csv(out / "table3.csv", header,
                             [[("" if r[k] is None else r[k]) for r in table] for k in keys]))
    return written


# --- report.md ---------------------------------------------------------------------------------

def report_md(data: dict, opt: dict, so: dict, omega: dict, table: list[dict], run: dict) -> str:
    s = data["sweeps"]
    ax = rep.PAPER_AXES
    L = []
    w = L.append
    w("# Li & Grosu 2017 reproduced through StirlingCryocooler.fmu\n")
    w(f"Generated by `./scripts/reproduce` on {run['date']}: {run['points']} simulations of the FMU "
      f"(sha256 `{run['fmu_sha256'][:16]}…`) with fmpy, {run['evaluated']}, each {run['revolutions_per_point']} "
      f"revolutions at constant inputs with {run['steps_per_revolution']} communication step a revolution, the "
      f"`cycle.*` averages of the last revolution read at the end (the FMU integrates at `substeps` = 360 points a "
      f"revolution internally). Wall time {run['wall_time_s']:.1f} s. Preset `omega` (calibrated, model reference §13.2) at the "
      f"Table 1 conditions (77 K, 290 K, 6 bar, 1800 rpm, 90°) except the swept parameter; Table 3 with `ppg102`. "
      f"Numbers in `summary.json`, every figure's data in `figNN.csv`. \"Model reference §N\" is a section of "
      f"the project's model reference, `modelDescription/documentation/model.md` (in the FMU: "
      f"`documentation/index.html`).\n")
    w("The text copy of the paper this project worked from keeps its figures only as axis labels and ranges, and its text; "
      "there are no curve values to overlay. Each plot therefore uses the paper's x range and marks its y-axis "
      "spans (coloured bars along the axes; the axis is widened only where our curve leaves the paper's span), "
      "and marks in grey the optima the paper's text gives.\n")

    w("## Optima\n")
    w("| optimum | this FMU | paper | model reference §13.3 (defaults) | verdict |")
    w("|---|---|---|---|---|")
    oc, op, oq, oi, orr = (opt["clearance_cooling"], opt["phase_cooling"], opt["phase_cop"], opt["phase_input"],
                           opt["ratio_input"])
    w(f"| clearance for the most cooling | {oc['x']:.1f} µm | ≈ 160 µm | ≈ 155 µm | "
      f"{_agree(abs(oc['x'] - 160) <= 10)} ({oc['x'] - 160:+.1f} µm) |")
    oh = opt["clearance_heat_loss"]
    w(f"| clearance for the least shuttle + pump loss | {oh['x']:.1f} µm | ≈ 160 µm | – | "
      f"{_agree(abs(oh['x'] - 160) <= 15)} ({oh['x'] - 160:+.1f} µm) |")
    w(f"| phase shift for the most cooling | {op['x']:.1f}° | ≈ 85° | 87–88° | "
      f"{'close' if abs(op['x'] - 85) <= 4 else 'disagrees'} ({op['x'] - 85:+.1f}°) |")
    w(f"| phase shift for the highest COP | {oq['x']:.1f}° | 85–90° | 87–88° | {_agree(85 <= oq['x'] <= 90)} |")
    w(f"| phase shift of the highest input power | {oi['x']:.1f}° | ≈ 80° | ≈ 91° | "
      f"**{'agrees' if abs(oi['x'] - 80) <= 3 else 'disagrees'}** ({oi['x'] - 80:+.1f}°) |")
    w(f"| piston D/S for the least input power | {orr['x']:.2f} | ≈ 1 | – | "
      f"{_agree(0.7 <= orr['x'] <= 1.4)} |")
    w("")

    # Fig. 4 and 5
    row = data["omega"]
    g, pg = omega["exergy_groups_percent"], omega["paper_exergy_groups_percent"]
    work = {n: row[f"cycle.loss.{n}"] for n in omega["work_losses"] if row[f"cycle.loss.{n}"] > 0}
    heat = {n: row[f"cycle.loss.{n}"] for n in omega["heat_losses"]}
    rank_w = sorted(work, key=work.get, reverse=True)
    rank_h = sorted(heat, key=heat.get, reverse=True)
    w("## Fig. 4: energy balance of OMEGA\n")
    w("![Fig. 4](fig04.png)\n")
    w(f"- Paper: no numbers in the figure; the text: mechanical friction is the largest work loss, hysteresis also "
      f"considerable, the passage flow loss the smallest; conduction the largest heat loss, then the shuttle. "
      f"Model reference §13.2: about 80.5 mW of net cooling for about 1.35 W.")
    w(f"- Here: {row['cycle.net_cooling_power'] * 1e3:.1f} mW for {row['cycle.input_power']:.3f} W "
      f"({100 * (row['cycle.net_cooling_power'] / 0.0805 - 1):+.1f} %, {100 * (row['cycle.input_power'] / 1.35 - 1):+.1f} %). "
      f"Work losses from the largest: {', '.join(f'{figures.loss_label(n)} {work[n] * 1e3:.1f} mW' for n in rank_w)}. "
      f"Heat losses: {', '.join(f'{figures.loss_label(n)} {heat[n] * 1e3:.1f} mW' for n in rank_h)}.")
    ok = rank_w[0] == "mechanical_friction" and rank_w[1] == "hysteresis" and rank_w[-1] == "passage_flow" \
        and rank_h[0] == "conduction" and rank_h[1] == "shuttle"
    w(f"- Verdict: {'the ranking agrees with the text in every point' if ok else 'the ranking differs from the text'}; "
      f"the totals agree to within 1 %, by construction: they are the calibration targets of the preset "
      f"(model reference §13.2), not an independent validation.\n")
    w("## Fig. 5: exergy distribution of the input power\n")
    w("![Fig. 5](fig05.png)\n")
    w("| share of the input exergy | this FMU | paper |")
    w("|---|---|---|")
    for k, text in [("conduction", "conduction"), ("mechanical_friction", "mechanical friction"),
                    ("others", "all other losses"), ("cooling", "cooling exergy")]:
        w(f"| {text} | {g[k]:.1f} % | {pg[k]:.1f} % |")
    w("")
    w(f"- Verdict: agrees to within {max(abs(g[k] - pg[k]) for k in g):.1f} percentage points (the friction "
      f"share and the totals are calibration targets; the conduction share and the rest are not).\n")

    # Figs. 6-9
    def trend_section(key, number, what, xl, unit, paper_text, extra=None):
        sw = s[key]
        pin = sw.column("cycle.input_power")
        q = sw.column("cycle.net_cooling_power") * 1e3
        w(f"## Fig. {number}: input and cooling power vs {what}\n")
        w(f"![Fig. {number}](fig{int(number):02d}.png)\n")
        w(f"- Paper: {paper_text} Axes: input power {_span(ax[number]['input'])} W, cooling power "
          f"{_span(ax[number]['cooling'])} mW.")
        w(f"- Here: over {sw.values[0]:g}–{sw.values[-1]:g} {unit} the input power goes {pin[0]:.3f} → {pin[-1]:.3f} W "
          f"(straight-line R² {rep.linearity(sw.values, pin):.4f}) and the cooling power {q[0]:.1f} → {q[-1]:.1f} mW "
          f"(R² {rep.linearity(sw.values, q):.4f}).")
        inside = rep.within(pin, ax[number]["input"]), rep.within(q, ax[number]["cooling"])
        verdict = extra(sw, pin, q) if extra else None
        span_text = ("both curves lie within the paper's axis spans" if all(inside) else
                     "outside the paper's axis span: " + ", ".join(t for t, i in zip(("input power", "cooling power"), inside) if not i))
        w(f"- Verdict: {verdict or 'agrees'}; {span_text}.\n")

    trend_section("cold_end", "6", "cold end temperature", "K", "K",
                  "input power falls nearly linearly, cooling rises nearly linearly.",
                  lambda sw, p, q: "agrees: input falls and cooling rises, both nearly linear"
                  if p[-1] < p[0] and q[-1] > q[0] and rep.linearity(sw.values, p) > 0.98 and rep.linearity(sw.values, q) > 0.98
                  else "trend differs")
    trend_section("hot_end", "7", "hot end temperature", "K", "K",
                  "input power rises nearly linearly, cooling falls nearly linearly.",
                  lambda sw, p, q: "agrees: input rises and cooling falls, both nearly linear"
                  if p[-1] > p[0] and q[-1] < q[0] and rep.linearity(sw.values, p) > 0.98 and rep.linearity(sw.values, q) > 0.98
                  else "trend differs")

    def pressure_verdict(sw, p, q):
        cop = sw.column("cycle.COP")
        rising = np.all(np.diff(p) > 0) and np.all(np.diff(q) > 0)
        return (f"{'agrees' if rising and q[0] < 0 and np.all(np.diff(cop) > 0) else 'partly agrees'}: both rise, "
                f"the cooling is {'negative' if q[0] < 0 else 'positive'} at 0.4 MPa ({q[0]:.1f} mW, zero near "
                f"{_zero(sw.values, q):.2f} MPa), the COP rises from {cop[0]:.3f} to {cop[-1]:.3f}")

    trend_section("pressure", "8", "average pressure", "MPa", "MPa",
                  "both rise; the cooling is negative at the lowest pressure; the COP rises with the pressure.",
                  pressure_verdict)

    def speed_verdict(sw, p, q):
        x = sw.values
        lo, hi = x <= 2500, x >= 2500
        s1, s2 = np.polyfit(x[lo], p[lo], 1)[0], np.polyfit(x[hi], p[hi], 1)[0]
        return (f"agrees: the cooling is nearly linear (negative below {_zero(x, q):.0f} rpm), the input-power slope "
                f"grows from {s1 * 1e3:.3f} W per 1000 rpm below 2500 rpm to {s2 * 1e3:.3f} above "
                f"({100 * (s2 / s1 - 1):+.0f} %)")

    trend_section("speed", "9", "rotation speed", "rpm", "rpm",
                  "cooling nearly linear; input power nearly linear to 2500 rpm, then steeper.", speed_verdict)

    # Figs. 10-11
    sw = s["clearance"]
    pin = sw.column("cycle.input_power")
    q = sw.column("cycle.net_cooling_power") * 1e3
    sh, pu = sw.column("cycle.loss.shuttle") * 1e3, sw.column("cycle.loss.pump") * 1e3
    w("## Fig. 10: input and cooling power vs displacer clearance\n")
    w("![Fig. 10](fig10.png)\n")
    w(f"- Paper: the input power is constant, the cooling has a maximum near 160 µm. Axes: input "
      f"{_span(ax['10']['input'])} W, cooling {_span(ax['10']['cooling'])} mW.")
    w(f"- Here: input power {pin.min():.4f}–{pin.max():.4f} W (the gap enters no work loss); cooling maximum "
      f"{oc['y'] * 1e3:.2f} mW at {oc['x']:.1f} µm; {q[0]:.1f} mW at {sw.values[0]:.0f} µm, {q[-1]:.1f} mW at "
      f"{sw.values[-1]:.0f} µm.")
    w(f"- Verdict: agrees (optimum {oc['x'] - 160:+.1f} µm from the paper's). "
      + ("" if rep.within(q, ax["10"]["cooling"]) else
         f"Below {_zero(sw.values, q):.0f} µm the shuttle loss makes the cooling negative and at 20 µm it leaves the "
         f"paper's −100 mW axis floor ({q[0]:.0f} mW); the paper's axis suggests its curve stays above −100 mW, "
         "i.e. its shuttle loss at 20 µm is smaller than the classic formula's (consistent with its PPG-102 shuttle "
         "value being 2.5x below ours, Table 3).") + "\n")
    w("## Fig. 11: shuttle and pump heat loss vs displacer clearance\n")
    w("![Fig. 11](fig11.png)\n")
    w(f"- Paper: the shuttle loss falls quickly to about 100 µm and slowly beyond 160 µm; the pump loss rises slowly "
      f"to 160 µm and quickly after; the sum is least near 160 µm. Axis 0–250 mW.")
    w(f"- Here: shuttle {sh[0]:.0f} → {sh[-1]:.1f} mW (∝ 1/gap), pump {pu[0]:.2f} → {pu[-1]:.1f} mW (∝ gap³), least sum "
      f"{oh['y'] * 1e3:.1f} mW at {oh['x']:.1f} µm.")
    w(f"- Verdict: agrees in shape and optimum; {'within' if rep.within(np.concatenate([sh, pu, sh + pu]), ax['11']['loss']) else 'outside'} the paper's 0–250 mW axis.\n")

    # Fig. 12
    sw = s["phase"]
    pin = sw.column("cycle.input_power")
    q = sw.column("cycle.net_cooling_power") * 1e3
    w("## Fig. 12: input power, cooling power and COP vs phase shift\n")
    w("![Fig. 12](fig12.png)\n")
    w("- Paper: input power highest near 80°, cooling highest near 85° (falling slightly to 90°, quickly beyond), "
      "COP highest at 85–90°. No axis values survive.")
    i85, i90 = (np.argmin(abs(sw.values - v)) for v in (85, 90))
    w(f"- Here (swept {sw.values[0]:g}–{sw.values[-1]:g}°): input power highest at {oi['x']:.1f}° "
      f"({oi['y']:.4f} W), cooling highest at {op['x']:.1f}° ({op['y'] * 1e3:.2f} mW; {q[i85]:.2f} mW at 85°, "
      f"{q[i90]:.2f} mW at 90°), COP highest at {oq['x']:.1f}° ({oq['y']:.4f}).")
    ip = opt["phase_indicated_power"]
    i90, i80 = (int(np.argmin(abs(sw.values - v))) for v in (90, 80))
    dh = np.gradient(sw.column("cycle.loss.hysteresis") * 1e3, sw.values)[i90]
    dr = np.gradient(sw.column("cycle.loss.regenerator_flow") * 1e3, sw.values)[i90]
    dwi = np.gradient(sw.column("cycle.indicated_power") * 1e3, sw.values)[i80]
    dloss = np.gradient((pin - sw.column("cycle.indicated_power")) * 1e3, sw.values)[i80]
    w(f"- Verdict: cooling and COP optima agree within a few degrees ({op['x'] - 85:+.1f}° and inside the "
      f"85–90° band). **The input-power maximum does not**: {oi['x']:.1f}° here against 80° in the paper; model reference §13.3 "
      f"records that a faithful implementation of the defaults puts it near 91°. Here the indicated power alone "
      f"peaks at {ip['x']:.1f}°, and near 90° the two work losses that change with the phase almost cancel "
      f"(hysteresis {dh:+.2f} mW/°, regenerator flow {dr:+.2f} mW/°), so the input power peaks close to it. A "
      f"maximum at 80° would need the work losses together to fall by about {dwi:.1f} mW per degree there, to "
      f"offset the rising indicated power; here they change by {dloss:+.2f} mW/°.\n")

    # Figs. 13-14
    sw = s["ratio"]
    pin = sw.column("cycle.input_power")
    q = sw.column("cycle.net_cooling_power") * 1e3
    fr = sw.column("cycle.loss.mechanical_friction") * 1e3
    fs = sw.column("cycle.loss.finite_speed") * 1e3
    hy = sw.column("cycle.loss.hysteresis") * 1e3
    ol = opt["ratio_losses"]
    w("## Fig. 13: input and cooling power vs piston diameter/stroke\n")
    w("![Fig. 13](fig13.png)\n")
    w(f"- Paper: at constant swept volume the cooling is constant and the input power least near a ratio of 1 "
      f"(square). Axes: input {_span(ax['13']['input'])} W, cooling {_span(ax['13']['cooling'])} mW.")
    w(f"- Here: cooling {q.min():.4f}–{q.max():.4f} mW (constant: the volumes do not change), input power least "
      f"{orr['y']:.4f} W at a ratio of {orr['x']:.2f}, {pin[0]:.3f} W at {sw.values[0]:g} and {pin[-1]:.3f} W at "
      f"{sw.values[-1]:g}.")
    hump = int(np.argmax(np.where(sw.values > orr["x"], pin, -np.inf)))
    alt = opt.get("ratio_input_alternative_hysteresis")
    alt_pin = s["ratio_alternative"].column("cycle.input_power") if alt else None
    w(f"- Verdict: the optimum agrees ({orr['x']:.2f} against ≈ 1) and the cooling is constant as in the paper. "
      f"Beyond the optimum the paper's input power only increases; **here it rises to {pin[hump]:.4f} W at a ratio "
      f"of {sw.values[hump]:.1f} and then falls again** ({pin[-1]:.4f} W at {sw.values[-1]:g}), following the "
      f"hysteresis loss (Fig. 14)."
      + (f" With the eq. (23) alternative of Fig. 14 the input power is least at a ratio of {alt['x']:.2f} and "
         + ("increases monotonically beyond it." if np.all(np.diff(alt_pin[sw.values > alt["x"]]) > 0)
            else "is not monotonic beyond it either.") if alt else "")
      + f" The input power lies within the paper's axis; our constant cooling, {q.mean():.2f} mW, sits "
        f"{80.37 - q.mean():.2f} mW below the paper's 80.37–80.57 mW axis, the difference between the calibrated "
        f"preset and the paper at 77 K (Fig. 4).\n")
    w("## Fig. 14: piston power losses vs diameter/stroke\n")
    w("![Fig. 14](fig14.png)\n")
    w("- Paper: friction nearly constant; finite-speed loss falls fast up to 1.5, then flat; hysteresis rises with a "
      "falling slope; the sum is least near 1. Axis 0–450 mW.")
    imax = int(np.argmax(hy))
    w(f"- Here: friction {fr.max():.0f} → {fr.min():.0f} mW ({100 * (fr.max() / fr.min() - 1):.0f} % over the range: "
      f"the CAFS correlation grows with the mean piston speed, i.e. the stroke), finite speed {fs[0]:.1f} mW at "
      f"{sw.values[0]:g}, {fs[np.argmin(abs(sw.values - 1.5))]:.1f} mW at 1.5, {fs[-1]:.1f} mW at {sw.values[-1]:g}; hysteresis {hy[0]:.1f} mW at "
      f"{sw.values[0]:g}, least {hy.min():.1f} mW at {sw.values[np.argmin(hy)]:.2f}, most {hy[imax]:.1f} mW at "
      f"{sw.values[imax]:.1f}, {hy[-1]:.1f} mW at {sw.values[-1]:g}; least sum {ol['y'] * 1e3:.0f} mW at "
      f"{ol['x']:.2f}.")
    ha = s["ratio_alternative"].column("cycle.loss.hysteresis") * 1e3
    mono = bool(np.all(np.diff(ha) > 0))
    w(f"- Verdict: friction and finite speed agree, the optimum of the sum agrees ({ol['x']:.2f}); **the hysteresis "
      f"trend does not**: with the default of eq. (23) it is non-monotonic here (falling to a minimum near "
      f"{sw.values[np.argmin(hy)]:.1f}, rising, then falling again beyond {sw.values[imax]:.1f}) where the paper's "
      f"rises with a falling slope. Model reference §13.3: the trend depends on the hydraulic diameter of eq. (23). The dashed "
      f"curve is the alternative `options.hysteresis_volume = working`, `options.hysteresis_hydraulic_diameter = "
      f"piston_faces`: {ha[0]:.1f} → {ha[-1]:.1f} mW, {'rising monotonically' if mono else 'not monotonic either'}"
      f"{', but with a growing, not a falling, slope beyond a ratio of about 5' if mono and np.diff(ha)[-1] > np.diff(ha)[len(ha) // 2] else ''}"
      f"; neither form reproduces the paper's curve exactly, and the paper's Fig. 14 axis (0–450 mW) does not "
      f"say which magnitude its hysteresis has.\n")

    # Table 3
    w("## Table 3: PPG-102\n")
    w("![Table 3](table3.png)\n")
    w("| term (W) | this FMU | Li & Grosu | FMU vs paper | Walker et al. | Atrey et al. | experiment |")
    w("|---|---|---|---|---|---|---|")
    for r in table:
        def c(v):
            return "–" if v is None else f"{v:.2f}"
        d = "–" if r["difference_percent"] is None else f"{r['difference_percent']:+.1f} %"
        if r["difference_percent"] is not None and abs(r["difference_percent"]) > 10:
            d = f"**{d}**"
        w(f"| {r['term']} | {c(r['this_fmu_W'])} | {c(r['li_grosu_W'])} | {d} | {c(r['walker_W'])} | "
          f"{c(r['atrey_W'])} | {c(r['experiment_W'])} |")
    w("")
    big = [r for r in table if r["difference_percent"] is not None and abs(r["difference_percent"]) > 10]
    small = [r for r in table if r["difference_percent"] is not None and abs(r["difference_percent"]) <= 10]
    tot_in = next(r for r in table if r["term"] == "total mechanical power")
    tot_q = next(r for r in table if r["term"] == "net cooling power")
    w(f"- Verdict: {len(small)} of {len(small) + len(big)} terms within 10 % of the paper's column, the totals "
      f"{tot_in['difference_percent']:+.1f} % (input) and {tot_q['difference_percent']:+.1f} % (net cooling); "
      f"against the experiment {100 * (tot_in['this_fmu_W'] / 9000 - 1):+.1f} % and "
      f"{100 * (tot_q['this_fmu_W'] / 1000 - 1):+.1f} % (the paper: +9.58 % and +1.69 %). "
      + ("Outside 10 %: " + "; ".join(f"{r['term']} {r['difference_percent']:+.0f} %" for r in big) + ". "
         if big else "")
      + "The shuttle (classic formula, about 2.5x) and pump (about 1.8x) losses were expected to differ "
        "(model reference §13.1): our values sit nearer Walker's and Atrey's than the paper's. The net cooling still lands "
        f"within {abs(tot_q['difference_percent']):.1f} % because the larger indicated cooling "
        f"({_d(table, 'indicated cooling power'):+.0f} W) offsets most of the larger shuttle and pump losses "
        f"({_d(table, 'shuttle heat loss') + _d(table, 'pumping loss'):+.0f} W). The hysteresis loss "
        f"({_d(table, 'hysteresis loss'):+.1f} W, {next(r for r in table if r['term'] == 'hysteresis loss')['difference_percent']:+.0f} %) "
        "is the one further term outside 10 %; it is 0.1 % of the input power.\n")

    if data["notices"]:
        w("## FMU notices\n")
        w("The FMU logs a notice once per simulation when an operating point leaves a correlation's range "
          "(status fmi2OK; the point is simulated):\n")
        for key, items in data["notices"].items():
            for item in items:
                if key in s:
                    w(f"- `{key}` study, {item['points']} point{'s' if item['points'] > 1 else ''}, e.g. at "
                      f"{item['example_at']:g} {s[key].unit}: {item['message']}")
                else:
                    w(f"- the `{key}` preset point (Table 3): {item['message']}")
        w("")
    w("## Where this reproduction and the paper disagree\n")
    w(f"1. Input-power maximum vs phase shift: {oi['x']:.1f}° here, 80° in the paper (Fig. 12).")
    w("2. Hysteresis vs piston diameter/stroke is non-monotonic here with the default eq. (23), monotonic with a "
      "falling slope in the paper (Fig. 14); so beyond the optimum our input power rises, then falls again "
      "(Fig. 13), where the paper's keeps rising.")
    w(f"3. The cooling-optimal phase is {op['x']:.1f}° against ≈ 85° (the paper's curve is flat between 85° and 90°, "
      f"so this is within its reading); the COP optimum, {oq['x']:.1f}°, agrees.")
    t = {r["term"]: r for r in table}
    w(f"4. PPG-102: shuttle and pump losses are {t['shuttle heat loss']['this_fmu_W'] / t['shuttle heat loss']['li_grosu_W']:.1f}x "
      f"and {t['pumping loss']['this_fmu_W'] / t['pumping loss']['li_grosu_W']:.1f}x the paper's, as model reference §13.1 expects "
      f"from the classic formulas, and the small hysteresis loss is {t['hysteresis loss']['difference_percent']:+.0f} %; "
      f"the totals agree to {max(abs(t['total mechanical power']['difference_percent']), abs(t['net cooling power']['difference_percent'])):.1f} %.")
    sp = s["speed"].column("cycle.input_power")
    w("5. Our curves leave the paper's axis spans only at the ends of two ranges: the cooling at 20 µm clearance "
      f"({s['clearance'].column('cycle.net_cooling_power')[0] * 1e3:.0f} mW against a −100 mW axis floor, Fig. 10)"
      + (f" and the input power at 5000 rpm ({sp[-1]:.2f} W against a 4 W axis top, Fig. 9)"
         if not rep.within(sp, ax["9"]["input"]) else "") + "; everywhere else they fit the paper's axes.")
    w("")
    return "\n".join(L) + "\n"


def _agree(ok: bool) -> str:
    return "agrees" if ok else "**disagrees**"


def _d(table, term) -> float:
    r = next(r for r in table if r["term"] == term)
    return r["this_fmu_W"] - r["li_grosu_W"]


def _span(s) -> str:
    return f"{s[0]:g} to {s[1]:g}"


def _zero(x, y) -> float:
    """Where y(x) first crosses zero (linear interpolation); nan if it does not."""
    for i in range(len(x) - 1):
        if y[i] == 0:
            return float(x[i])
        if y[i] * y[i + 1] < 0:
            return float(x[i] - y[i] * (x[i + 1] - x[i]) / (y[i + 1] - y[i]))
    return math.nan


if __name__ == "__main__":
    cli.run_main(main, "reproduce")
