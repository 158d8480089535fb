"""./scripts/run: simulate a cooler with fmpy, print its budget, write CSV and a pV diagram."""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy.util import write_csv  # noqa: E402

from stirling import budget, fmu  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--preset", default="omega",
                        help="omega (calibrated, default), omega-uncalibrated, ppg102 or an .ssv file")
    parser.add_argument("--stop-time", type=float, default=1.0, help="simulated time [s] (default 1)")
    parser.add_argument("--steps-per-revolution", type=int, default=72,
                        help="communication steps per revolution (default 72)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="override a parameter or input start value (SI), e.g. T_cold=80")
    parser.add_argument("--out", type=Path, default=fmu.ROOT / "report" / "run",
                        help="folder for the CSV and the PNG (default report/run)")
    args = parser.parse_args()

    overrides = {}
    for item in args.set:
        name, _, text = item.partition("=")
        try:
            overrides[name] = float(text)
        except ValueError:
            overrides[name] = text
    started = time.perf_counter()
    result = fmu.simulate(args.preset, args.stop_time, args.steps_per_revolution, overrides)
    wall = time.perf_counter() - started
    last = result[-1]
    values = fmu.start_values(args.preset, overrides)
    print(f"StirlingCryocooler.fmu, preset '{args.preset}': {args.stop_time:g} s simulated "
          f"({last['revolutions']:.1f} revolutions at {fmu.speed(values) * 30 / math.pi:.0f} rpm, "
          f"T_cold {values['T_cold']:g} K, T_hot {values['T_hot']:g} K) in {wall:.2f} s wall time\n")
    print(f"net cooling power {last['cycle.net_cooling_power'] * 1e3:.2f} mW, input power "
          f"{last['cycle.input_power']:.4f} W, COP {last['cycle.COP']:.4f}\n")
    print(budget.energy_budget(last))
    print()
    print(budget.exergy_budget(last))
    if "ppg102" in args.preset:
        print()
        print(budget.table3(last))

    args.out.mkdir(parents=True, exist_ok=True)
    csv = args.out / f"{Path(args.preset).stem}.csv"
    write_csv(str(csv), result)
    png = args.out / f"{Path(args.preset).stem}-pv.png"
    pv_diagram(result, values, png, args.preset)
    print(f"\nwrote {csv.relative_to(fmu.ROOT) if csv.is_relative_to(fmu.ROOT) else csv}"
          f" and {png.relative_to(fmu.ROOT) if png.is_relative_to(fmu.ROOT) else png}")


def pv_diagram(result, values, path: Path, preset: str) -> None:
    """Pressure against the compression, expansion and total volume over the last revolution."""
    last_rev = result["time"] >= result["time"][-1] - fmu.period(values) * (1 + 1e-9)
    r = result[last_rev]
    fig, ax = plt.subplots(figsize=(7, 5))
    scale = 1e9  # mm³
    ax.plot(r["volume_compression"] * scale, r["pressure_compression"] / 1e5, label="compression space")
    ax.plot(r["volume_expansion"] * scale, r["pressure_expansion"] / 1e5, label="expansion space")
    total = (r["volume_compression"] + r["volume_expansion"]) * scale
    ax.plot(total, r["pressure"] / 1e5, "k--", label="compression + expansion (uniform p)")
    ax.set_xlabel("volume (mm³)")
    ax.set_ylabel("pressure (bar)")
    ax.set_title(f"pV diagram, last revolution ({preset})")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
