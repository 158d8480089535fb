"""The matplotlib figures of scripts/reproduce (paper Figs. 4-14, Table 3) and scripts/sweep."""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

from . import description, fmu, units  # noqa: E402

INPUT = "tab:blue"
COOLING = "tab:red"
COP = "tab:green"
PAPER = "0.35"
DPI = 130

plt.rcParams.update({
    "font.size": 10, "axes.titlesize": 11, "axes.grid": True, "grid.alpha": 0.3,
    "legend.fontsize": 9, "legend.framealpha": 0.9, "savefig.bbox": "tight",
})



def loss_label(name: str) -> str:
    """The loss's label, from the model description."""
    return description.read().loss_label(name)


def _limits(data, span, pad=0.04):
    """The paper's axis span if the data fit in it, else the union with a margin."""
    lo, hi = float(np.nanmin(data)), float(np.nanmax(data))
    if span is None:
        m = pad * (hi - lo or abs(hi) or 1.0)
        return lo - m, hi + m
    if lo >= span[0] and hi <= span[1]:
        return span
    lo, hi = min(lo, span[0]), max(hi, span[1])
    m = pad * (hi - lo)
    return (lo - m if lo < span[0] else lo), (hi + m if hi > span[1] else hi)


def _span_bar(ax, span, color, right=False):
    """A thin bar along the y axis over the paper's axis span."""
    if span is None:
        return
    x0, x1 = (0.991, 1.0) if right else (0.0, 0.009)
    ax.axhspan(span[0], span[1], xmin=x0, xmax=x1, color=color, alpha=0.5, lw=0, zorder=0)


def _note(fig, text):
    """A footnote under the figure, wrapped by characters (matplotlib's wrap=True measures every
    word and was a third of the drawing time)."""
    width = int(fig.get_figwidth() * 72 / (8 * 0.52))
    fig.text(0.01, -0.01, textwrap.fill(text, width), fontsize=8, color="0.3", ha="left", va="top")


def paper_line(ax, x, text, y=0.5, side="right", style="--"):
    """A grey vertical line at a value the paper gives, labelled horizontally at axes height y."""
    ax.axvline(x, color=PAPER, ls=style, lw=1.1, zorder=1)
    ax.annotate(text, (x, y), xycoords=("data", "axes fraction"), xytext=(4 if side == "right" else -4, 0),
                textcoords="offset points", ha="left" if side == "right" else "right", va="center", fontsize=8,
                color=PAPER, bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85), zorder=6)


def dual_axis(path: Path, number: str, x, input_w, cooling_mw, xlabel: str, title: str, axes: dict,
              marks=(), inset=None, note_extra: str = "", cooling_digits: int | None = None, coarse=None,
              legend_loc="best"):
    """Input power [W] on the left and cooling power [mW] on the right, as the paper's figures
    (markers on the `coarse` points only, where a grid is refined near an optimum)."""
    fig, ax = plt.subplots(figsize=(7.6, 4.8))
    ax2 = ax.twinx()
    ax2.grid(False)
    every = _markevery(coarse)
    l1, = ax.plot(x, input_w, "-o", color=INPUT, ms=3.5, lw=1.6, label="Input power", markevery=every)
    l2, = ax2.plot(x, cooling_mw, "-s", color=COOLING, ms=3.5, lw=1.6, label="Cooling power", markevery=every)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("Input power (W)", color=INPUT)
    ax2.set_ylabel("Cooling power (mW)", color=COOLING)
    ax.tick_params(axis="y", colors=INPUT)
    ax2.tick_params(axis="y", colors=COOLING)
    if "x" in axes:
        ax.set_xlim(*axes["x"])
    ax.set_ylim(*_limits(input_w, axes.get("input")))
    ax2.set_ylim(*_limits(cooling_mw, axes.get("cooling")))
    _span_bar(ax, axes.get("input"), INPUT)
    _span_bar(ax2, axes.get("cooling"), COOLING, right=True)
    if cooling_digits is not None:
        ax2.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.{cooling_digits}f}"))
    for m in marks:
        m(ax, ax2)
    _legend(ax, legend_loc, handles=[l1, l2])
    ax.set_title(f"Fig. {number}: {title}")
    if inset is not None:
        inset(ax, ax2)
    _note(fig, "OMEGA cooler (calibrated preset), Table 1 conditions otherwise; StirlingCryocooler.fmu through fmpy. "
               f"x range and the y spans marked by the bars on the axes: the paper's Fig. {number}. " + note_extra)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def losses_plot(path: Path, number: str, x, series: list[tuple[str, np.ndarray, str, str]], xlabel: str,
                title: str, axes: dict, marks=(), ylabel="Heat loss (mW)", note_extra="", coarse=None,
                legend_loc="best"):
    fig, ax = plt.subplots(figsize=(7.6, 4.8))
    every = _markevery(coarse)
    for label, y, color, style in series:
        ax.plot(x, y, style, color=color, ms=3.5, lw=1.6, label=label, markevery=every)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if "x" in axes:
        ax.set_xlim(*axes["x"])
    ax.set_ylim(*_limits(np.concatenate([s[1] for s in series]), axes.get("loss")))
    _span_bar(ax, axes.get("loss"), PAPER)
    for m in marks:
        m(ax)
    _legend(ax, legend_loc)
    ax.set_title(f"Fig. {number}: {title}")
    _note(fig, "OMEGA cooler (calibrated preset), Table 1 conditions otherwise; StirlingCryocooler.fmu through fmpy. "
               f"x range and the y span marked by the grey bar on the axis: the paper's Fig. {number}. " + note_extra)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def optimum_marker(ax, x, y, text, color, text_at=(0.5, 0.5)):
    """A star at an optimum of ours, labelled at axes fraction text_at with an arrow."""
    ax.plot([x], [y], marker="*", ms=13, color=color, mec="k", mew=0.6, zorder=7, ls="none")
    ax.annotate(text, (x, y), xytext=text_at, textcoords="axes fraction", fontsize=8.5, color=color,
                ha="center", va="center", fontweight="bold", zorder=8,
                bbox=dict(boxstyle="round,pad=0.25", fc="white", ec=color, lw=0.6, alpha=0.9),
                arrowprops=dict(arrowstyle="-|>", color=color, lw=0.8, shrinkB=6))


def _legend(ax, loc, **kwargs):
    """loc: a matplotlib location or (location, bbox_to_anchor)."""
    if isinstance(loc, tuple):
        ax.legend(loc=loc[0], bbox_to_anchor=loc[1], **kwargs)
    else:
        ax.legend(loc=loc, **kwargs)


def _markevery(mask):
    return None if mask is None else [i for i, m in enumerate(mask) if m]


def phase_plot(path: Path, x, input_w, cooling_mw, cop, opt: dict, coarse=None):
    fig, axs = plt.subplots(3, 1, figsize=(7.6, 8.4), sharex=True)
    every = _markevery(coarse)
    specs = [
        (axs[0], input_w, "Input power (W)", INPUT, "o", opt["phase_input"], 80.0, "paper: highest ≈ 80°",
         lambda o: f"this FMU: highest {o['y']:.4f} W at {o['x']:.1f}°"),
        (axs[1], cooling_mw, "Cooling power (mW)", COOLING, "s", opt["phase_cooling"], 85.0, "paper: highest ≈ 85°",
         lambda o: f"this FMU: highest {o['y'] * 1e3:.1f} mW at {o['x']:.1f}°"),
        (axs[2], cop, "COP (-)", COP, "^", opt["phase_cop"], None, "paper: highest at 85°–90°",
         lambda o: f"this FMU: highest {o['y']:.4f} at {o['x']:.1f}°"),
    ]
    for ax, y, label, color, marker, o, paper_x, paper_text, ours in specs:
        ax.plot(x, y, "-", marker=marker, color=color, ms=3, lw=1.6, markevery=every)
        ax.set_ylabel(label, color=color)
        ax.tick_params(axis="y", colors=color)
        if paper_x is not None:
            paper_line(ax, paper_x, paper_text, y=0.22, side="left")
        else:
            ax.axvspan(85, 90, color=PAPER, alpha=0.18, lw=0)
            ax.annotate(paper_text, (85, 0.22), xycoords=("data", "axes fraction"), xytext=(-4, 0),
                        textcoords="offset points", ha="right", va="center", fontsize=8, color=PAPER,
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))
        yo = o["y"] * (1e3 if color == COOLING else 1)
        optimum_marker(ax, o["x"], yo, ours(o), color, text_at=(0.77, 0.30))
        lo, hi = float(np.min(y)), float(np.max(y))
        ax.set_ylim(lo - 0.06 * (hi - lo), hi + 0.14 * (hi - lo))
    axs[0].set_title("Fig. 12: input power, cooling power and COP vs phase shift between displacer and piston")
    axs[-1].set_xlabel("Phase shift (°), displacer leading the piston")
    axs[-1].set_xlim(x.min(), x.max())
    _note(fig, "OMEGA cooler (calibrated preset), Table 1 conditions otherwise; StirlingCryocooler.fmu through fmpy. "
               "The paper's Fig. 12 has no legible axis values: the optima its text gives are marked in grey. "
               "2.5° steps, 0.25° between 78° and 96°.")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def energy_budget(path: Path, row: dict):
    """Fig. 4: the input power (eq. 10) and the net cooling (eq. 11) term by term, as waterfalls."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11.5, 5.2), gridspec_kw={"width_ratios": [1.25, 1]})

    def waterfall(ax, start_label, start, terms, end_label, sign, color_loss, title):
        labels, bottoms, heights, colors = [start_label], [0.0], [start], ["0.55"]
        level = start
        for name, value in terms:
            if value == 0:
                continue
            labels.append(("+ " if sign > 0 else "− ") + loss_label(name))
            new = level + sign * value
            bottoms.append(min(level, new))
            heights.append(abs(value))
            colors.append(color_loss)
            level = new
        labels.append(end_label)
        bottoms.append(0.0)
        heights.append(level)
        colors.append(INPUT if sign > 0 else COOLING)
        y = np.arange(len(labels))[::-1]
        ax.barh(y, heights, left=bottoms, color=colors, edgecolor="k", lw=0.5, height=0.62)
        top = max(b + h for b, h in zip(bottoms, heights))
        for yi, bo, h in zip(y, bottoms, heights):
            ax.text(bo + h + 0.01 * top, yi, f"{h:.1f}", va="center", fontsize=8.5)
        ax.set_yticks(y, labels)
        ax.set_xlim(0, top * 1.14)
        ax.set_xlabel(f"Power ({u.label})")
        ax.set_title(title)
        ax.grid(axis="y", visible=False)

    work, heat = fmu.split_losses()
    u = units.for_magnitude("W", [row["cycle.indicated_power"], row["cycle.input_power"]])
    mw = {k: u.show(v) for k, v in row.items() if isinstance(v, float)}
    waterfall(a, "indicated power", mw["cycle.indicated_power"],
              [(n, mw[f"cycle.loss.{n}"]) for n in work], "input power", +1, "tab:orange",
              f"Input power, eq. (10): {mw['cycle.input_power']:.1f} {u.label}")
    waterfall(b, "indicated cooling power", mw["cycle.indicated_cooling_power"],
              [(n, mw[f"cycle.loss.{n}"]) for n in heat], "net cooling power", -1, "tab:purple",
              f"Net cooling power, eq. (11): {mw['cycle.net_cooling_power']:.1f} {u.label}")
    fig.suptitle("Fig. 4: energy balance of the OMEGA cryocooler (77 K / 290 K, 6 bar, 1800 rpm, 90°)")
    zero = [loss_label(n) for n in work + heat if row[f"cycle.loss.{n}"] == 0]
    _note(fig, f"Calibrated OMEGA preset through fmpy; paper: 80.5 mW for 1.35 W (model reference §13.2). "
               f"COP {row['cycle.COP']:.4f}, {100 * row['cycle.carnot_fraction']:.1f} % of Carnot. "
               + (f"Zero for OMEGA (no such part): {', '.join(zero)}." if zero else ""))
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def exergy_budget(path: Path, budget: dict):
    """Fig. 5: where the input exergy goes; the paper's four shares beside ours."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11.5, 5.0), gridspec_kw={"width_ratios": [1, 1.2]})
    groups = ["conduction", "mechanical_friction", "others", "cooling"]
    names = ["conduction", "mechanical\nfriction", "all other\nlosses", "cooling\nexergy"]
    ours = [budget["exergy_groups_percent"][g] for g in groups]
    paper = [budget["paper_exergy_groups_percent"][g] for g in groups]
    x = np.arange(len(groups))
    b1 = a.bar(x - 0.2, paper, 0.4, color="0.7", edgecolor="k", lw=0.5, label="Li & Grosu, Fig. 5")
    b2 = a.bar(x + 0.2, ours, 0.4, color="tab:cyan", edgecolor="k", lw=0.5, label="this FMU")
    for bars in (b1, b2):
        for r in bars:
            a.text(r.get_x() + r.get_width() / 2, r.get_height() + 0.5, f"{r.get_height():.1f}", ha="center", fontsize=8.5)
    a.set_xticks(x, names)
    a.set_ylabel("Share of the input exergy (%)")
    a.set_ylim(0, max(ours + paper) * 1.15)
    a.legend(loc="upper right")
    a.set_title("The paper's groups")
    a.grid(axis="x", visible=False)

    shares = {k: v for k, v in budget["exergy_share_percent"].items() if k != "cooling" and v > 0}
    order = sorted(shares, key=shares.get)
    labels = [loss_label(k) for k in order] + ["cooling exergy"]
    values = [shares[k] for k in order] + [budget["exergy_share_percent"]["cooling"]]
    colors = ["tab:orange" if k in budget["work_losses"] else "tab:purple" for k in order] + [COOLING]
    y = np.arange(len(values))
    b.barh(y, values, color=colors, edgecolor="k", lw=0.5, height=0.65)
    for yi, v in zip(y, values):
        b.text(v + 0.4, yi, f"{v:.1f} %", va="center", fontsize=8.5)
    b.set_yticks(y, labels)
    b.set_xlim(0, max(values) * 1.18)
    b.set_xlabel("Share of the input exergy (%)")
    b.set_title("Every term (orange: work losses, purple: heat losses)")
    b.grid(axis="y", visible=False)
    fig.suptitle("Fig. 5: exergy distribution of the input power (OMEGA, Table 1 conditions, T0 = T_hot)")
    _note(fig, "Cooling exergy = Q_net (T_hot/T_cold − 1); exergy of a heat loss at T_cold = loss × (T_hot/T_cold − 1); "
               f"work losses count in full. The balance closes to {abs(budget['closure_input_exergy_W']):.1e} W.")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def table3_plot(path: Path, table: list[dict]):
    rows = [r for r in table if r["this_fmu_W"] is not None or r["li_grosu_W"] is not None]
    fig, ax = plt.subplots(figsize=(9.5, 7))
    y = np.arange(len(rows))[::-1]
    ours = [r["this_fmu_W"] or np.nan for r in rows]
    paper = [r["li_grosu_W"] or np.nan for r in rows]
    ax.barh(y + 0.18, paper, 0.36, color="0.7", edgecolor="k", lw=0.4, label="Li & Grosu (paper)")
    ax.barh(y - 0.18, ours, 0.36, color="tab:cyan", edgecolor="k", lw=0.4, label="this FMU")
    for key, marker, color, label in [("walker_W", "D", "tab:brown", "Walker et al."),
                                      ("atrey_W", "v", "tab:olive", "Atrey et al."),
                                      ("experiment_W", "*", "k", "experiment")]:
        vals = [r[key] if r[key] is not None else np.nan for r in rows]
        ax.plot(vals, y, marker, color=color, ms=7 if marker != "*" else 11, ls="none", label=label, zorder=4)
    for yi, r in zip(y, rows):
        if r["difference_percent"] is not None:
            ax.text(2.6e4, yi, f"{r['difference_percent']:+.1f} %", va="center", ha="right", fontsize=8.5,
                    color="tab:red" if abs(r["difference_percent"]) > 10 else "k")
    ax.set_xscale("log")
    ax.set_xlim(1, 3e4)
    ax.set_yticks(y, [r["term"] for r in rows])
    ax.set_xlabel("Power (W), log scale", labelpad=2)
    ax.set_title("Table 3: PPG-102 (77 K / 293 K, 2.5 MPa, 1450 rpm, 72°): this FMU vs the paper")
    handles, labels = ax.get_legend_handles_labels()
    order = [labels.index(n) for n in ("this FMU", "Li & Grosu (paper)", "Walker et al.", "Atrey et al.", "experiment")]
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="upper center",
              bbox_to_anchor=(0.45, -0.07), ncol=5, fontsize=8.5, frameon=False)
    ax.grid(axis="y", visible=False)
    ax.text(2.6e4, y[0] + 0.75, "FMU vs paper", ha="right", fontsize=8.5, fontweight="bold")
    _note(fig, "ppg102 preset through fmpy; red: more than 10 % from the paper's column "
               "(model reference §13.1: the classic shuttle and pump formulas give about 2.5x and 1.8x the paper's values).")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
