"""Reference results of the FMU, as the FMI community exchanges them: for the OMEGA and PPG-102
presets the options (`StirlingCryocooler_ref.opt`: start and stop time, step, relative tolerance),
the inputs over time (`_in.csv`) and the outputs the FMU gave (`_ref.csv`), in the FMI cross-check
format. They are checked in (modelDescription/reference/PRESET/), so that a change of behaviour
is seen, not guessed: tests/python/test_reference_results.py re-simulates them through both FMUs
and compares within the .opt tolerance. scripts/build-fmu puts them into both FMUs
(extra/org.fmi-standard.fmi-ls-ref/) and writes the FMI 2 cross-check vendor layout
(target/cross-check/fmus/2.0/cs/PLATFORM/stirling-fmu/VERSION/StirlingCryocooler/) with the
OMEGA ones, the FMU's own start values.

    python -m stirling.reference --write      regenerate them from target/fmu/StirlingCryocooler.fmu
                                              (after a deliberate change of the physics; say why)
"""

from __future__ import annotations

import contextlib
import csv
import io
import math
from pathlib import Path

from . import cli, paths

np = cli.lazy("numpy")

MODEL = "StirlingCryocooler"
START, STOP, STEP = 0.0, 1.0, 1e-3
# The FMU itself is deterministic to the last bit on one platform; 1e-6 of each signal's range
# covers other platforms' libm (1e-9 apart) and leaves any change of the physics visible.
REL_TOL = 1e-6
OUTPUTS = ["pressure", "shaft_torque", "heat_flow_expansion", "cycle.net_cooling_power", "cycle.input_power",
           "cycle.mean_pressure", "energy.net_cooling", "energy.input", "revolutions"]
# Inputs over time: the preset's operating point, then the cold end warmer by 10 K from 0.4 s and
# the speed 20 % lower from 0.7 s (a row twice at one time is a step).
EXPERIMENTS = {
    "omega": {"T_cold": 77.0, "T_hot": 290.0, "speed": 1800 * math.pi / 30},
    "ppg102": {"T_cold": 77.0, "T_hot": 293.0, "speed": 151.84364492350667},
}
INPUTS = ["T_cold", "T_hot", "speed"]


def input_rows(point: dict) -> list[list[float]]:
    t_cold, t_hot, speed = (point[n] for n in INPUTS)
    return [[0.0, t_cold, t_hot, speed], [0.4, t_cold, t_hot, speed], [0.4, t_cold + 10, t_hot, speed],
            [0.7, t_cold + 10, t_hot, speed], [0.7, t_cold + 10, t_hot, 0.8 * speed],
            [STOP, t_cold + 10, t_hot, 0.8 * speed]]


def files(name: str) -> dict[str, str]:
    """The reference files of experiment `name` (file name -> text), from the checked-in folder."""
    folder = paths.REFERENCE / name
    return {p.name: p.read_text() for p in sorted(folder.glob(f"{MODEL}_*"))}


def options_text() -> str:
    return f"StartTime, {START}\nStopTime, {STOP}\nStepSize, {STEP}\nRelTol, {REL_TOL}\n"


def read_csv(path_or_text) -> dict[str, "np.ndarray"]:
    text = path_or_text if isinstance(path_or_text, str) and "\n" in path_or_text else Path(path_or_text).read_text()
    rows = list(csv.reader(text.splitlines()))
    return {h: np.array([float(r[k]) for r in rows[1:]]) for k, h in enumerate(rows[0])}


def simulate(name: str, fmu: Path) -> dict[str, "np.ndarray"]:
    """The experiment through fmpy on `fmu` (FMI 2 or 3): the preset's start values, the inputs
    of its _in.csv, one communication step every StepSize."""
    from .fmu import fmpy_simulate
    from .values import start_values

    start = {k: v for k, v in start_values(name, fmu=None).items() if k not in INPUTS}
    rows = input_rows(EXPERIMENTS[name])
    signals = np.array([tuple(r) for r in rows], dtype=[("time", float)] + [(n, float) for n in INPUTS])
    # fmpy prints a line for each input the table leaves out (crank_angle, unused here)
    with contextlib.redirect_stdout(io.StringIO()):
        result = fmpy_simulate(fmu, lambda *args: None, start_time=START, stop_time=STOP, output_interval=STEP,
                               start_values=start, input=signals, output=OUTPUTS)
    return {n: np.asarray(result[n], dtype=float) for n in result.dtype.names}


def write(name: str, fmu: Path, folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    result = simulate(name, fmu)
    with (folder / f"{MODEL}_ref.csv").open("w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["time"] + OUTPUTS)
        for k in range(len(result["time"])):
            w.writerow([repr(float(result[n][k])) for n in ["time"] + OUTPUTS])
    with (folder / f"{MODEL}_in.csv").open("w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["time"] + INPUTS)
        w.writerows([[repr(x) for x in r] for r in input_rows(EXPERIMENTS[name])])
    (folder / f"{MODEL}_ref.opt").write_text(options_text())


def differences(result: dict, reference: dict, rel_tol: float = REL_TOL) -> list[str]:
    """Where `result` leaves the reference by more than rel_tol of the signal's range."""
    out = []
    if len(result["time"]) != len(reference["time"]) or np.max(np.abs(result["time"] - reference["time"])) > 1e-12:
        return [f"the times differ ({len(result['time'])} samples against {len(reference['time'])})"]
    for n in reference:
        if n == "time":
            continue
        scale = max(float(np.max(np.abs(reference[n]))), 1e-300)
        worst = float(np.max(np.abs(result[n] - reference[n]))) / scale
        if not worst <= rel_tol:
            out.append(f"{n}: {worst:.2e} of its range from the reference (tolerance {rel_tol:g})")
    return out


LS_REF = "extra/org.fmi-standard.fmi-ls-ref"


def manifest() -> str:
    """The layered standard's manifest (FMI 3.0 section 2.5's fmi-ls-manifest.xml), naming each
    experiment's files."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             '<fmiLayeredStandardManifest xmlns:fmi-ls="http://fmi-standard.org/fmi3.0/layeredStandard"',
             '    fmi-ls:fmi-ls-name="org.fmi-standard.fmi-ls-ref" fmi-ls:fmi-ls-version="1.0.0-alpha.1"',
             '    fmi-ls:fmi-ls-description="Reference results of the OMEGA and PPG-102 presets: options, '
             'inputs and outputs in the FMI cross-check format">']
    for name in EXPERIMENTS:
        lines.append(f'  <Experiment name="{name}" parameters="resources/{name}.ssv" '
                     f'options="{name}/{MODEL}_ref.opt" inputs="{name}/{MODEL}_in.csv" '
                     f'reference="{name}/{MODEL}_ref.csv"/>')
    lines.append("</fmiLayeredStandardManifest>")
    return "\n".join(lines) + "\n"


def fmu_entries() -> list[tuple[str, bytes]]:
    """What both FMUs carry under extra/org.fmi-standard.fmi-ls-ref/: the manifest and each
    experiment's files."""
    entries = [(f"{LS_REF}/fmi-ls-manifest.xml", manifest().encode())]
    for name in EXPERIMENTS:
        entries += [(f"{LS_REF}/{name}/{f}", text.encode()) for f, text in files(name).items()]
    return entries


def write_cross_check(root: Path, fmus: dict[str, Path], version: str) -> list[Path]:
    """The FMI 2 cross-check vendor layout: fmus/2.0/cs/PLATFORM/stirling-fmu/VERSION/MODEL/ with
    the .fmu, the OMEGA reference (the FMU's start values) and a ReadMe.md, for each platform."""
    written = []
    for platform, fmu in fmus.items():
        folder = root / "fmus" / "2.0" / "cs" / platform / "stirling-fmu" / version / MODEL
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{MODEL}.fmu").write_bytes(fmu.read_bytes())
        for f, text in files("omega").items():
            (folder / f).write_text(text)
        (folder / "ReadMe.md").write_text(readme(version))
        written.append(folder)
    return written


def readme(version: str) -> str:
    return (f"# {MODEL} (stirling-fmu {version})\n\n"
            "An FMI 2.0 co-simulation FMU of a Stirling cryocooler (the isothermal model with losses of "
            "Li & Grosu 2017), exported by stirling-fmu's own Rust code. The reference result is the OMEGA "
            "cooler, the FMU's start values, with the inputs of `_in.csv` (T_cold stepped by 10 K at 0.4 s, "
            "the speed 20 % lower from 0.7 s), recorded every StepSize by fmpy; every output is compared "
            f"within RelTol ({REL_TOL:g}) of its range.\n")


def main(argv=None) -> None:
    p = cli.parser("python -m stirling.reference", __doc__)
    p.add_argument("--write", action="store_true", help="regenerate modelDescription/reference/ from the FMU")
    p.add_argument("--fmu", type=Path, default=paths.FMU_PATH, help="the FMI 2 .fmu (default target/fmu/)")
    args = p.parse_args(argv)
    for name in EXPERIMENTS:
        if args.write:
            write(name, args.fmu, paths.REFERENCE / name)
            print(f"wrote {paths.REFERENCE / name}")
        else:
            problems = differences(simulate(name, args.fmu), read_csv(paths.REFERENCE / name / f"{MODEL}_ref.csv"))
            print(f"{name}: " + ("; ".join(problems) if problems else "within the tolerance"))


if __name__ == "__main__":
    cli.run_main(main, "reference")
