"""Energy and exergy budgets and the Table 3 comparison, as text."""

from __future__ import annotations

from .fmu import HEAT_LOSSES, LOSSES, WORK_LOSSES
from .paper import TABLE3


def _w(x: float) -> str:
    return f"{x * 1e3:10.2f} mW" if abs(x) < 10 else f"{x:10.2f} W "


def energy_budget(row) -> str:
    """Eqs. (10)-(11): input power and net cooling, term by term."""
    lines = ["Energy budget (averages over the last revolution)",
             f"  indicated power            {_w(row['cycle.indicated_power'])}"]
    for name in WORK_LOSSES:
        lines.append(f"  + {name:<24} {_w(row[f'cycle.loss.{name}'])}")
    lines.append(f"  = input power              {_w(row['cycle.input_power'])}")
    lines.append(f"  indicated cooling power    {_w(row['cycle.indicated_cooling_power'])}")
    for name in HEAT_LOSSES:
        lines.append(f"  - {name:<24} {_w(row[f'cycle.loss.{name}'])}")
    lines.append(f"  = net cooling power        {_w(row['cycle.net_cooling_power'])}")
    lines.append(f"  heat rejected at hot end   {_w(row['cycle.heat_rejected'])}")
    lines.append(f"  COP {row['cycle.COP']:.4f}   Carnot fraction {row['cycle.carnot_fraction']:.4f}"
                 f"   mean pressure {row['cycle.mean_pressure'] / 1e5:.3f} bar")
    return "\n".join(lines)


def exergy_shares(row) -> dict[str, float]:
    """Share of the input exergy [%] of the cooling and of each loss."""
    total = row["cycle.input_power"]
    shares = {name: 100 * row[f"cycle.exergy_loss.{name}"] / total for name in LOSSES}
    shares["cooling"] = 100 * row["cycle.exergy_efficiency"]
    return shares


def exergy_budget(row) -> str:
    """Spec §9: where the input exergy goes."""
    shares = exergy_shares(row)
    lines = ["Exergy budget (share of the input exergy)"]
    for name in LOSSES:
        lines.append(f"  {name:<26} {_w(row[f'cycle.exergy_loss.{name}'])}  {shares[name]:6.2f} %")
    lines.append(f"  {'cooling exergy':<26} {_w(row['cycle.input_power'] * row['cycle.exergy_efficiency'])}"
                 f"  {shares['cooling']:6.2f} %")
    return "\n".join(lines)


def table3(row) -> str:
    """The paper's Table 3 with our column first."""
    def cell(x):
        return "-" if x is None else f"{x:.2f}"
    lines = [f"{'PPG-102 (W)':<31}{'this FMU':>10}{'Li&Grosu':>10}{'ours/paper':>11}{'Walker':>10}"
             f"{'Atrey':>10}{'exper.':>9}"]
    for term, name, paper, walker, atrey, experiment in TABLE3:
        ours = None if name is None else float(row[name])
        ratio = "-" if ours is None or paper is None else f"{100 * (ours / paper - 1):+.1f} %"
        lines.append(f"{term:<31}{cell(ours):>10}{cell(paper):>10}{ratio:>11}{cell(walker):>10}"
                     f"{cell(atrey):>10}{cell(experiment):>9}")
    return "\n".join(lines)
