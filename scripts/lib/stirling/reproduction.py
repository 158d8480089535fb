"""The parameter studies of Li & Grosu 2017 (model reference §13.3, Figs. 6-14), the OMEGA budgets (Figs. 4,
5) and the PPG-102 comparison (Table 3), evaluated through the FMU (study.Runner), with the optima
and what the paper shows to compare them with."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from . import fmu, study
from .paper import OMEGA, TABLE3

OUTPUTS = fmu.cycle_names()
PRESET = "omega"

# OMEGA piston swept volume (Table 1: 307.8 mm3), kept constant in Figs. 13-14.
SWEPT_VOLUME = math.pi * 0.014 ** 2 / 4 * 0.002


def piston(ratio: float, swept_volume: float = SWEPT_VOLUME) -> dict:
    """Piston bore and stroke of a diameter/stroke ratio at a constant swept volume."""
    d = (4 * swept_volume * ratio / math.pi) ** (1 / 3)
    return {"piston.diameter": d, "piston.stroke": d / ratio}


@dataclass
class Sweep:
    key: str                      # e.g. "clearance"
    figures: tuple[str, ...]      # paper figures drawn from it
    label: str                    # x-axis label
    unit: str                     # unit of `values`
    values: np.ndarray            # swept values in `unit`
    overrides: Callable[[float], dict]
    coarse: np.ndarray | None = None  # the points of the even grid (markers), where refined
    rows: list[dict] = field(default_factory=list)

    def column(self, name: str) -> np.ndarray:
        return np.array([r[name] for r in self.rows], float)


def _refined(lo, hi, n, fine_lo, fine_hi, n_fine):
    """An even grid refined near an optimum, and which points belong to the even grid."""
    values = study.refined_grid(lo, hi, n, fine_lo, fine_hi, n_fine)
    return values, np.isclose(values[:, None], np.linspace(lo, hi, n)[None, :]).any(axis=1)


# eq. (23) alternative of model reference §13.3 (hysteresis of the working volume, piston-face hydraulic diameter)
HYSTERESIS_ALTERNATIVE = {"options.hysteresis_volume": "working", "options.hysteresis_hydraulic_diameter": "piston_faces"}


def sweeps(quick: bool = False) -> list[Sweep]:
    """The studies of Figs. 6-14 over the paper's ranges, finer near the optima (quick: just the
    three optimum studies, coarser, for tests)."""
    rpm = math.pi / 30

    def gap(v):
        return {"displacer.gap": v * 1e-6}

    def phase(v):
        return {"phase_shift": math.radians(v)}

    if quick:
        return [
            Sweep("clearance", ("10", "11"), "Displacer clearance size", "µm",
                  study.refined_grid(20, 200, 10, 140, 180, 9), gap),
            Sweep("phase", ("12",), "Phase shift", "deg", study.refined_grid(40, 130, 10, 80, 96, 9), phase),
            Sweep("ratio", ("13", "14"), "Ratio between diameter and stroke of piston", "",
                  np.unique(np.concatenate([np.geomspace(0.1, 10, 9), np.linspace(0.6, 2.0, 8)])), piston),
        ]
    clearance, clearance_coarse = _refined(20, 200, 37, 130, 180, 51)
    phases, phases_coarse = _refined(40, 130, 37, 78, 96, 73)
    coarse_ratios = np.concatenate([np.geomspace(0.07, 2.5, 25), np.linspace(3, 15, 25)])
    ratios = np.unique(np.round(np.concatenate([coarse_ratios, np.linspace(0.5, 2.5, 41)]), 10))
    ratios_coarse = np.isclose(ratios[:, None], coarse_ratios[None, :]).any(axis=1)
    return [
        Sweep("cold_end", ("6",), "Cold end temperature", "K", np.linspace(60, 90, 31), lambda v: {"T_cold": v}),
        Sweep("hot_end", ("7",), "Hot end temperature", "K", np.linspace(280, 305, 26), lambda v: {"T_hot": v}),
        Sweep("pressure", ("8",), "Average pressure", "MPa", np.linspace(0.4, 1.4, 41),
              lambda v: {"mean_pressure": v * 1e6}),
        Sweep("speed", ("9",), "Rotation speed", "rpm", np.linspace(500, 5000, 46), lambda v: {"speed": v * rpm}),
        Sweep("clearance", ("10", "11"), "Displacer clearance size", "µm", clearance, gap, clearance_coarse),
        Sweep("phase", ("12",), "Phase shift", "deg", phases, phase, phases_coarse),
        Sweep("ratio", ("13", "14"), "Ratio between diameter and stroke of piston", "", ratios, piston, ratios_coarse),
        Sweep("ratio_alternative", ("14",), "Ratio between diameter and stroke of piston", "", ratios,
              lambda v: {**piston(v), **HYSTERESIS_ALTERNATIVE}, ratios_coarse),
    ]


def run(runner: study.Runner, quick: bool = False, progress: bool | None = None) -> dict:
    """Every study in one submission (the workers stay busy): {"sweeps": {key: Sweep},
    "omega": row, "ppg102": row, "points": n}."""
    todo = sweeps(quick)
    values, owners = [], []
    for s in todo:
        pts = study.points(PRESET, [s.overrides(float(v)) for v in s.values], fmu_path=runner.fmu_path)
        values += pts
        owners += [s.key] * len(pts)
    values += study.points(PRESET, [{}], fmu_path=runner.fmu_path)
    values += study.points("ppg102", [{}], fmu_path=runner.fmu_path)
    rows = runner.evaluate(values, OUTPUTS, progress=progress, desc="paper studies")
    by_key = {s.key: s for s in todo}
    for key, row in zip(owners, rows):
        by_key[key].rows.append(row)
    failed = [(k, r["error"]) for k, r in zip(owners + ["omega", "ppg102"], rows) if "error" in r]
    if failed:
        raise RuntimeError(f"the FMU refused {len(failed)} points, e.g. {failed[0]}")
    notices = {}
    for s in todo:
        for _, count, first in study.notices_summary(s.rows):
            at = next(float(v) for v, r in zip(s.values, s.rows) if first in r.get("notices", ()))
            notices.setdefault(s.key, []).append({"points": count, "example_at": at, "message": first})
    for key, row in (("omega", rows[-2]), ("ppg102", rows[-1])):
        if row.get("notices"):
            notices[key] = [{"points": 1, "message": m} for m in row["notices"]]
    return {"sweeps": by_key, "omega": rows[-2], "ppg102": rows[-1], "points": len(rows), "notices": notices}


# --- optima ------------------------------------------------------------------------------------

def optima(sweeps_by_key: dict) -> dict:
    """The refined optima (parabola through the best sample and its neighbours)."""
    out = {}
    c = sweeps_by_key["clearance"]
    out["clearance_cooling"] = study.extremum(c.values, c.column("cycle.net_cooling_power"), "max")
    out["clearance_heat_loss"] = study.extremum(
        c.values, c.column("cycle.loss.shuttle") + c.column("cycle.loss.pump"), "min")
    p = sweeps_by_key["phase"]
    out["phase_cooling"] = study.extremum(p.values, p.column("cycle.net_cooling_power"), "max")
    out["phase_cop"] = study.extremum(p.values, p.column("cycle.COP"), "max")
    out["phase_input"] = study.extremum(p.values, p.column("cycle.input_power"), "max")
    r = sweeps_by_key["ratio"]
    out["ratio_input"] = study.extremum(r.values, r.column("cycle.input_power"), "min")
    out["ratio_losses"] = study.extremum(r.values, sum(r.column(f"cycle.loss.{n}") for n in
                                                       ("mechanical_friction", "finite_speed", "hysteresis")), "min")
    if "ratio_alternative" in sweeps_by_key:
        a = sweeps_by_key["ratio_alternative"]
        out["ratio_input_alternative_hysteresis"] = study.extremum(a.values, a.column("cycle.input_power"), "min")
    out["phase_indicated_power"] = study.extremum(p.values, p.column("cycle.indicated_power"), "max")
    return out


def summary_optima(opt: dict) -> dict:
    return {
        "optimum_clearance_um": round(opt["clearance_cooling"]["x"], 2),
        "optimum_clearance_shuttle_plus_pump_um": round(opt["clearance_heat_loss"]["x"], 2),
        "optimum_phase_cooling_deg": round(opt["phase_cooling"]["x"], 2),
        "optimum_phase_cop_deg": round(opt["phase_cop"]["x"], 2),
        "max_input_phase_deg": round(opt["phase_input"]["x"], 2),
        "optimum_diameter_stroke_ratio": round(opt["ratio_input"]["x"], 3),
        "optimum_diameter_stroke_ratio_three_losses": round(opt["ratio_losses"]["x"], 3),
        **({"optimum_diameter_stroke_ratio_alternative_hysteresis": round(opt["ratio_input_alternative_hysteresis"]["x"], 3)}
           if "ratio_input_alternative_hysteresis" in opt else {}),
    }


# --- what the paper shows ----------------------------------------------------------------------

# Axis spans of the paper's figures (as the paper prints them), in the units plotted here:
# x, input power [W], cooling power [mW], loss [mW].
PAPER_AXES = {
    "6": {"x": (60, 90), "input": (1.2, 1.6), "cooling": (20, 120)},
    "7": {"x": (280, 305), "input": (1.3, 1.45), "cooling": (40, 100)},
    "8": {"x": (0.4, 1.4), "input": (1.0, 3.0), "cooling": (-100, 700)},
    "9": {"x": (500, 5000), "input": (0.0, 4.0), "cooling": (-200, 600)},
    "10": {"x": (20, 200), "input": (0.0, 4.0), "cooling": (-100, 100)},
    "11": {"x": (20, 200), "loss": (0, 250)},
    "12": {},
    "13": {"x": (0, 15), "input": (1.25, 1.45), "cooling": (80.37, 80.57)},
    "14": {"x": (0, 15), "loss": (0, 450)},
}
PAPER_OPTIMA = {
    "optimum_clearance_um": 160.0,
    "optimum_clearance_shuttle_plus_pump_um": 160.0,
    "optimum_phase_cooling_deg": 85.0,
    "optimum_phase_cop_deg": "85-90",
    "max_input_phase_deg": 80.0,
    "optimum_diameter_stroke_ratio": 1.0,
    "optimum_diameter_stroke_ratio_three_losses": 1.0,
}
# model reference §13.3: where a careful implementation of the defaults puts them
SPEC_OPTIMA = {
    "optimum_clearance_um": "about 155",
    "optimum_phase_cooling_deg": "87-88",
    "optimum_phase_cop_deg": "87-88",
    "max_input_phase_deg": "about 91",
}


# --- budgets -----------------------------------------------------------------------------------

def omega_budget(row: dict) -> dict:
    """Energy terms [W] and exergy shares [%] of OMEGA at the Table 1 conditions, with the
    paper's groups (Fig. 5)."""
    energy = {name: row[name] for name in OUTPUTS if not name.startswith("cycle.exergy_loss.")}
    total = row["cycle.input_power"]
    names = fmu.losses()
    work, heat = fmu.split_losses()
    shares = {name: 100 * row[f"cycle.exergy_loss.{name}"] / total for name in names}
    cooling = 100 * row["cycle.exergy_efficiency"]
    groups = {
        "conduction": shares["conduction"],
        "mechanical_friction": shares["mechanical_friction"],
        "others": sum(v for k, v in shares.items() if k not in ("conduction", "mechanical_friction")),
        "cooling": cooling,
    }
    paper = {k: OMEGA[f"exergy_share_{k}"] for k in groups}
    return {
        "energy_W": energy,
        "work_losses": work,
        "heat_losses": heat,
        "exergy_share_percent": {**shares, "cooling": cooling},
        "exergy_groups_percent": groups,
        "paper_exergy_groups_percent": paper,
        "paper_net_cooling_power_W": OMEGA["net_cooling_power"],
        "paper_input_power_W": OMEGA["input_power"],
        "closure_input_exergy_W": total - total * row["cycle.exergy_efficiency"]
        - sum(row[f"cycle.exergy_loss.{n}"] for n in names),
    }


def table3(row: dict) -> list[dict]:
    out = []
    for term, name, paper, walker, atrey, experiment in TABLE3:
        ours = None if name is None else float(row[name])
        out.append({
            "term": term, "output": name, "this_fmu_W": ours, "li_grosu_W": paper,
            "difference_percent": None if ours is None or paper is None else 100 * (ours / paper - 1),
            "walker_W": walker, "atrey_W": atrey, "experiment_W": experiment,
        })
    return out


# --- trend checks used by the report -----------------------------------------------------------

def linearity(x, y) -> float:
    """R² of the straight line through y(x)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    fit = np.polyval(np.polyfit(x, y, 1), x)
    return float(1 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2))


def within(values, span) -> bool:
    v = np.asarray(values, float)
    return bool(v.min() >= span[0] - 1e-12 and v.max() <= span[1] + 1e-12)
