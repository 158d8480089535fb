"""Energy and exergy budgets and the Table 3 comparison, as text, in the unit that suits the
machine (mW for a 1 W cooler, W for a 1 kW one)."""

from __future__ import annotations

from . import description as desc
from . import fmu, units
from .paper import TABLE3


def power_unit(row) -> units.Unit:
    """mW for a 1 W cooler, W for a 1 kW one: by the input power (the machine's size), or at rest
    by the parasitic leak."""
    size = row["cycle.input_power"] or row["cycle.net_cooling_power"]
    return units.for_magnitude("W", [size])


def _cell(u: units.Unit, x: float) -> str:
    return f"{u.show(x):12.2f} {u.label:<2}"


def energy_budget(row, d: desc.Description | None = None, fmu_path=fmu.FMU_PATH) -> str:
    """Eqs. (10)-(11): input power and net cooling, term by term."""
    d = d or desc.read()
    work, heat = fmu.split_losses(d)
    u = power_unit(row)
    width = max(len(d.loss_label(n)) for n in work + heat) + 2

    def line(sign, text, name):
        return f"  {sign}{text:<{width}} {_cell(u, row[name])}".rstrip()

    over = "the rates at rest" if row["cycle.indicated_power"] == 0 == row["cycle.input_power"] else \
        "averages over the last revolution"
    lines = [f"Energy budget ({over}, {u.label})",
             line("  ", "indicated power", "cycle.indicated_power")]
    lines += [line("+ ", d.loss_label(n), f"cycle.loss.{n}") for n in work]
    lines.append(line("= ", "input power", "cycle.input_power"))
    lines.append(line("  ", "indicated cooling power", "cycle.indicated_cooling_power"))
    lines += [line("- ", d.loss_label(n), f"cycle.loss.{n}") for n in heat]
    lines.append(line("= ", "net cooling power", "cycle.net_cooling_power"))
    lines.append(line("  ", "heat rejected at hot end", "cycle.heat_rejected"))
    lines.append(f"  COP {row['cycle.COP']:.4f}   Carnot fraction {row['cycle.carnot_fraction']:.4f}"
                 f"   mean pressure {row['cycle.mean_pressure'] / 1e5:.3f} bar")
    return "\n".join(lines)


def bus_budget(row) -> str:
    """The electrical drive's budget (model reference §15), when there is one (drive.model = bldc):
    from the bus to the shaft, where each loss becomes heat, and what the warm side rejects."""
    u = units.for_magnitude("W", [row["cycle.bus_power"]])
    rows = [("  ", "input (shaft) power", "cycle.input_power"),
            ("+ ", "copper loss R mean(i^2)", "cycle.drive_loss.copper"),
            ("+ ", "core and windage loss", "cycle.drive_loss.core"),
            ("+ ", "drive electronics loss", "cycle.drive_loss.electronics"),
            ("= ", "bus power", "cycle.bus_power"),
            ("  ", "heat in the motor", "cycle.motor_heat"),
            ("  ", "heat in the electronics", "cycle.electronics_heat"),
            ("  ", "heat rejected in total", "cycle.heat_rejected_total")]
    width = max(len(text) for _, text, _ in rows) + 2
    lines = [f"Bus-power budget (averages over the last revolution, {u.label})"]
    lines += [f"  {sign}{text:<{width}} {_cell(u, row[name])}" for sign, text, name in rows]
    lines.append(f"  COP_bus {row['cycle.COP_bus']:.4f}   bus exergy efficiency {row['cycle.exergy_efficiency_bus']:.4f}"
                 f"   motor current mean {row['cycle.current_mean']:.4g} A, rms {row['cycle.current_rms']:.4g} A")
    return "\n".join(lines)


def exergy_shares(row, d: desc.Description | None = None) -> dict[str, float]:
    """Share of the input exergy (%) of the cooling and of each loss."""
    total = row["cycle.input_power"]
    shares = {name: 100 * row[f"cycle.exergy_loss.{name}"] / total for name in fmu.losses(d)}
    shares["cooling"] = 100 * row["cycle.exergy_efficiency"]
    return shares


def exergy_budget(row, d: desc.Description | None = None) -> str:
    """Where the input exergy goes (model reference §9)."""
    d = d or desc.read()
    names = fmu.losses(d)
    shares = exergy_shares(row, d)
    cooling = row["cycle.input_power"] * row["cycle.exergy_efficiency"]
    u = power_unit(row)
    width = max(len(d.loss_label(n)) for n in names) + 2
    lines = [f"Exergy budget (share of the input exergy, {u.label})"]
    for name in names:
        lines.append(f"  {d.loss_label(name):<{width}} {_cell(u, row[f'cycle.exergy_loss.{name}'])}  {shares[name]:6.2f} %")
    lines.append(f"  {'cooling exergy':<{width}} {_cell(u, cooling)}  {shares['cooling']:6.2f} %")
    return "\n".join(lines)


def table3(row) -> str:
    """The paper's Table 3 with our column first (W: the PPG-102 is a 1 kW machine)."""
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
