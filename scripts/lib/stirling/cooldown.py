"""./scripts/cooldown: the OMEGA cooler FMU (fmpy) coupled with a model of the detector head it
cools, from 290 K down to 77 K, with a speed controller that holds 77 K once reached: by default
the one written here in Python; with --control cold_temperature --setpoint K the FMU's own
(control.mode = cold_temperature, model reference §16), with --control bus_power --power W the
FMU run at a commanded bus power. With the FMU's control the electrical drive is on
(drive.model = bldc) and the plot shows the bus power and when the speed limits bind.

The cold mass: copper and sapphire with Debye heat capacities, a radiative load from the 290 K
surroundings and a conductive load through supports and wiring. The coupling is energy-exact: over
each communication step the cold mass loses the net cooling the FMU delivered in that step (the
change of its `energy.net_cooling` total) and gains the parasitic load.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract
from fmpy.fmi2 import FMU2Slave

from . import cli
from .errors import UserError
from . import fmu

GAS_CONSTANT = 8.314462618  # J/(mol K)
STEFAN_BOLTZMANN = 5.670374419e-8  # W/(m² K⁴)
RPM = math.pi / 30.0  # rad/s per rpm
# The verb's communication step (s) in each time resolution. The march resolves the ripple within
# a revolution (0.1 s is 3 revolutions at full speed). The cycle-averaged model has no ripple and
# its cost is the master's calls per step, so it takes the longest step that keeps the cooldown
# within the tolerances of the 0.1 s march (energy totals 0.1 %, time to 80 K 1 %): at
# 1 s the input energy is 0.09 % off; at 2 s it is 0.19 % off (the speed controller's and the
# explicit coupling's discretization, not the FMU), so 1 s.
DEFAULT_STEP = {"crank_angle": 0.1, "cycle_average": 1.0}


def debye_heat_capacity(temperature: np.ndarray, debye_temperature: float, atoms: int,
                        molar_mass: float) -> np.ndarray:
    """Specific heat [J/(kg K)] of a Debye solid with `atoms` atoms per formula unit of molar
    mass `molar_mass` [kg/mol]: c = 9 n R/M (T/θ)³ ∫₀^{θ/T} x⁴eˣ/(eˣ−1)² dx."""
    temperature = np.atleast_1d(np.asarray(temperature, dtype=float))
    out = np.empty_like(temperature)
    for k, t in enumerate(temperature):
        upper = debye_temperature / t
        x = np.linspace(1e-9, upper, 2001)
        integrand = x**4 * np.exp(x) / np.expm1(x) ** 2
        integral = np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(x))
        out[k] = 9.0 * atoms * GAS_CONSTANT / molar_mass * (t / debye_temperature) ** 3 * integral
    return out


@dataclass
class Material:
    """A Debye solid: name, Debye temperature [K], atoms per formula unit, molar mass [kg/mol]."""
    name: str
    debye_temperature: float
    atoms: int
    molar_mass: float

    def specific_heat(self, temperature):
        """[J/(kg K)]"""
        return debye_heat_capacity(temperature, self.debye_temperature, self.atoms, self.molar_mass)


COPPER = Material("copper", 343.5, 1, 63.546e-3)
SAPPHIRE = Material("sapphire (Al2O3)", 1047.0, 5, 101.961e-3)


@dataclass
class DetectorHead:
    """The cold mass at the cold end and its parasitic loads (all SI)."""
    masses: list = field(default_factory=lambda: [(COPPER, 5.0e-3), (SAPPHIRE, 2.0e-3)])
    surroundings: float = 290.0        # K: the instrument around the cold head
    emissivity: float = 0.05           # gold-plated cold shield
    radiating_area: float = 4.0e-4     # m²
    support_conductance: float = 5.0e-5  # W/K: supports and wiring to the surroundings

    def __post_init__(self):
        # Enthalpy table H(T) = ∫ C dT from 20 K, for exact energy bookkeeping and its inverse.
        self.grid = np.linspace(20.0, 350.0, 3301)
        c = self.heat_capacity(self.grid)
        self.enthalpy_table = np.concatenate(([0.0], np.cumsum(0.5 * (c[1:] + c[:-1]) * np.diff(self.grid))))

    def heat_capacity(self, temperature):
        """Total heat capacity [J/K]."""
        return sum(m * material.specific_heat(temperature) for material, m in self.masses)

    def enthalpy(self, temperature: float) -> float:
        """[J] relative to 20 K."""
        return float(np.interp(temperature, self.grid, self.enthalpy_table))

    def temperature(self, enthalpy: float) -> float:
        """The temperature of an enthalpy [K]."""
        return float(np.interp(enthalpy, self.enthalpy_table, self.grid))

    def parasitic_load(self, temperature: float) -> float:
        """Heat flowing into the cold mass from the surroundings [W]."""
        radiation = self.emissivity * STEFAN_BOLTZMANN * self.radiating_area * (
            self.surroundings**4 - temperature**4)
        conduction = self.support_conductance * (self.surroundings - temperature)
        return radiation + conduction


@dataclass
class SpeedController:
    """Full speed (after a start-up ramp) until the set point is first reached, then a PI
    controller on the cold-end temperature, with anti-windup at the speed limits. The sensor is
    filtered (first order): the expansion-space heat flow reverses within each revolution, so the
    cold mass carries a ripple of some 10 mK at the revolution frequency that the loop should
    not chase."""
    set_point: float = 77.0            # K
    max_speed: float = 1800 * RPM      # rad/s
    min_speed: float = 300 * RPM
    ramp_time: float = 2.0             # s from rest to full speed
    gain: float = 800 * RPM            # rad/s per K
    integral_gain: float = 20 * RPM    # rad/s per (K s)
    sensor_time_constant: float = 2.0  # s
    holding: bool = False
    integral: float = 0.0
    measured: float | None = None

    def speed(self, t: float, temperature: float, h: float) -> float:
        if self.measured is None:
            self.measured = temperature
        self.measured += (temperature - self.measured) * min(1.0, h / self.sensor_time_constant)
        temperature = self.measured
        if not self.holding and temperature <= self.set_point:
            self.holding = True
            self.integral = self.max_speed / self.integral_gain  # bumpless from full speed
        if not self.holding:
            return self.max_speed * min(1.0, t / self.ramp_time)
        error = temperature - self.set_point
        candidate = self.integral + error * h
        command = self.gain * error + self.integral_gain * candidate
        if self.min_speed < command < self.max_speed:
            self.integral = candidate
        return min(self.max_speed, max(self.min_speed, command))


def fmu_control(mode: str, setpoint: float, power: float, controller: SpeedController) -> dict:
    """The FMU's values of a regulating mode (none for the Python controller): the same speed
    limits and start-up slew as the Python controller, the drive on."""
    if mode == "python":
        return {}
    values = {"control.mode": mode, "drive.model": "bldc", "control.speed_max": controller.max_speed,
              "control.speed_min": controller.min_speed,
              "control.slew_rate": controller.max_speed / controller.ramp_time}
    if mode == "cold_temperature":
        values["T_setpoint"] = setpoint
    else:
        values["bus_power_demand"] = power
    return values


def cooldown(stop_time: float = 1800.0, step: float = 0.1, t_hot: float = 300.0, t_start: float = 290.0,
             head: DetectorHead | None = None, controller: SpeedController | None = None,
             fmu_path: Path = fmu.FMU_PATH, time_resolution: str = "crank_angle", control: str = "python",
             setpoint: float = 77.0, power: float = 3.0) -> dict:
    """Runs the coupled cooldown; returns the time series, the energy check and the seconds spent
    in the FMU's calls (`fmu_seconds`: setReal, doStep and getReal of the stepping loop).
    `time_resolution` is the FMU parameter: `crank_angle` (the march) or `cycle_average`.
    `control`: `python` (the SpeedController here), or the FMU's `cold_temperature` (at
    `setpoint` K) or `bus_power` (at `power` W)."""
    head = head or DetectorHead()
    controller = controller or SpeedController()
    md = fmu.model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    overrides = {"charge_mode": "fixed_mass", "T_hot": t_hot, "T_cold": t_start, "speed": 0.0}
    overrides.update(fmu_control(control, setpoint, power, controller))
    own = control != "python"
    if time_resolution != "crank_angle":  # the default; an FMU before issue 12 runs the march only
        overrides["time_resolution"] = time_resolution
    values = fmu.start_values("omega", overrides, fmu_path)
    unzipped = extract(str(fmu_path))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cooldown")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    by_name = {v.name: v for v in md.modelVariables}
    for name, value in values.items():
        v = by_name[name]
        if v.type in ("Integer", "Enumeration"):
            slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            slave.setBoolean([v.valueReference], [bool(value)])
        else:
            slave.setReal([v.valueReference], [float(value)])
    slave.exitInitializationMode()
    names = ["energy.net_cooling", "energy.input", "cycle.net_cooling_power", "cycle.input_power",
             "cycle.mean_pressure"]
    if own:
        names += ["speed_command", "cycle.bus_power"]
    refs = [vr[n] for n in names]
    saturated_ref = vr.get("control.saturated")

    t, temperature = 0.0, t_start
    enthalpy = head.enthalpy(temperature)
    load_energy = 0.0
    rows = []
    e_net, e_in, q_net, p_in, p_mean, *drive = slave.getReal(refs)
    command, bus = drive if own else (0.0, 0.0)
    saturated = False
    n_steps = int(round(stop_time / step))
    clock = time.perf_counter
    fmu_seconds = 0.0
    for k in range(n_steps):
        t = k * step
        speed = command if own else controller.speed(t, temperature, step)
        rows.append((t, temperature, speed, p_in, q_net, p_mean, bus, saturated))
        load = head.parasitic_load(temperature)
        started = clock()
        if own:  # the FMU sets the speed itself
            slave.setReal([vr["T_cold"]], [temperature])
        else:
            slave.setReal([vr["T_cold"], vr["speed"]], [temperature, speed])
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        e_net_next, e_in, q_net, p_in, p_mean, *drive = slave.getReal(refs)
        if own:
            command, bus = drive
            saturated = bool(slave.getBoolean([saturated_ref])[0])
        fmu_seconds += clock() - started
        delivered = e_net_next - e_net
        e_net = e_net_next
        load_energy += load * step
        enthalpy += load * step - delivered
        temperature = head.temperature(enthalpy)
    t = n_steps * step
    rows.append((t, temperature, command if own else rows[-1][2], p_in, q_net, p_mean, bus, saturated))
    slave.terminate()
    slave.freeInstance()

    series = np.array(rows, dtype=[("time", float), ("T_cold", float), ("speed", float),
                                   ("input_power", float), ("net_cooling_power", float),
                                   ("mean_pressure", float), ("bus_power", float), ("saturated", bool)])
    enthalpy_change = head.enthalpy(temperature) - head.enthalpy(t_start)
    # The same energy along another route: the revolution averages the FMU reports, integrated by
    # the master, against the enthalpy change of the cold mass computed from its heat capacity.
    averages = series["net_cooling_power"][:-1]
    cooling_from_averages = float(np.sum(averages * np.diff(series["time"])))
    return {
        "series": series,
        "enthalpy_change": enthalpy_change,
        "load_energy": load_energy,
        "net_cooling_energy": e_net,
        "net_cooling_from_averages": cooling_from_averages,
        "input_energy": e_in,
        "controller": controller,
        "control": control,
        "setpoint": setpoint if control == "cold_temperature" else 77.0,
        "fmu_seconds": fmu_seconds,
    }


def time_to(series, temperature: float) -> float | None:
    """First time [s] the cold end reaches `temperature`."""
    below = np.nonzero(series["T_cold"] <= temperature)[0]
    return float(series["time"][below[0]]) if below.size else None


def steady_input_power(series, window: float = 120.0) -> float:
    """Mean input power over the last `window` seconds [W]."""
    last = series["time"] >= series["time"][-1] - window
    return float(np.mean(series["input_power"][last]))


def plot(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = result["series"]
    minutes = s["time"] / 60.0
    own = result.get("control", "python") != "python"
    fig, (ax1, ax2, ax3) = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    ax1.plot(minutes, s["T_cold"], color="tab:blue")
    ax1.axhline(result.get("setpoint", 77.0), color="tab:blue", ls=":", lw=1)
    ax1.set_ylabel("cold-end temperature (K)", color="tab:blue")
    reached = time_to(s, 80.0)
    if reached is not None:
        ax1.axvline(reached / 60.0, color="grey", ls="--", lw=1)
        ax1.annotate(f"80 K at {reached / 60:.1f} min", (reached / 60.0, 120), xytext=(5, 0),
                     textcoords="offset points", color="grey")
    twin = ax1.twinx()
    twin.plot(minutes, s["speed"] / RPM, color="tab:orange")
    twin.set_ylabel("speed (rpm)", color="tab:orange")
    how = {"python": "", "cold_temperature": ", the FMU's own T_cold control",
           "bus_power": ", the FMU at a commanded bus power"}[result.get("control", "python")]
    ax1.set_title("OMEGA cooler cooling its detector head (fixed gas charge, T_hot = "
                  f"{result.get('t_hot', 300):.0f} K{how})", fontsize=10)
    if own:
        bound = s["saturated"]
        twin.fill_between(minutes, 0, 1, where=bound, transform=twin.get_xaxis_transform(), color="tab:red",
                          alpha=0.12, lw=0, label="control.saturated (speed limit binds)")
        twin.legend(loc="upper right")
        ax2.plot(minutes, s["bus_power"], label="bus power (W)")
    ax2.plot(minutes, s["input_power"], label="input power (W)")
    ax2.plot(minutes, s["net_cooling_power"], label="net cooling power (W)")
    ax2.set_ylabel("power (W)")
    ax2.legend()
    ax2.grid(True, alpha=0.3)
    ax3.plot(minutes, s["mean_pressure"] / 1e5, color="tab:green")
    ax3.set_ylabel("mean pressure (bar)")
    ax3.set_xlabel("time (min)")
    ax3.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    parser = cli.parser("scripts/cooldown", __doc__)
    parser.add_argument("--stop-time", type=float, default=1800.0, help="simulated time (s), default 1800")
    parser.add_argument("--step", type=float, default=None,
                        help=f"communication step (s), default {DEFAULT_STEP['crank_angle']:g} with the crank-angle march "
                             f"(the cold mass sees the ripple within a revolution) and "
                             f"{DEFAULT_STEP['cycle_average']:g} with cycle_average (no ripple to resolve; the longest "
                             f"step whose energy totals and time to 80 K stay within 0.1 %% and 1 %% of the march at "
                             f"0.1 s, tests/python/test_cycle_average.py; at 2 s the input energy is 0.19 %% off)")
    parser.add_argument("--t-hot", type=float, default=300.0, help="hot-end (radiator) temperature (K)")
    parser.add_argument("--out", type=Path, default=fmu.ROOT / "report", help="output folder")
    parser.add_argument("--fmu", type=Path, default=fmu.FMU_PATH, help="the .fmu (default: $STIRLING_FMU, the linux64 package the verb built, target/fmu/linux64/)")
    parser.add_argument("--time-resolution", choices=["crank_angle", "cycle_average"], default="crank_angle",
                        help="the FMU's time_resolution: the crank-angle march (default) or the cycle-averaged model")
    parser.add_argument("--control", choices=["python", "cold_temperature", "bus_power"], default="python",
                        help="who sets the speed: the Python controller of this verb (default), the FMU's own PI "
                             "controller on T_cold (cold_temperature, with --setpoint) or the FMU at a commanded "
                             "bus power (bus_power, with --power); the last two switch the drive on")
    parser.add_argument("--setpoint", type=float, default=77.0, help="cold-end set point (K) of --control cold_temperature")
    parser.add_argument("--power", type=float, default=3.0, help="bus power (W) of --control bus_power")
    args = parser.parse_args()
    if args.step is None:
        args.step = DEFAULT_STEP[args.time_resolution]
    if not args.stop_time > 0 or not args.step > 0 or args.step > args.stop_time:
        raise UserError("--stop-time and --step must be positive times (s), the step no longer than the run")
    started = time.perf_counter()
    if not 1.0 <= args.setpoint <= 1000.0 or not 0.0 <= args.power <= 1e6:
        raise UserError("--setpoint must be within [1, 1000] K and --power within [0, 1e6] W (the FMU's ranges)")
    result = cooldown(args.stop_time, args.step, args.t_hot, fmu_path=args.fmu, time_resolution=args.time_resolution,
                      control=args.control, setpoint=args.setpoint, power=args.power)
    result["t_hot"] = args.t_hot
    wall = time.perf_counter() - started
    s = result["series"]
    args.out.mkdir(parents=True, exist_ok=True)
    csv = args.out / "cooldown.csv"
    header = ",".join(s.dtype.names)
    np.savetxt(csv, s, delimiter=",", header=header, comments="", fmt="%.10g")
    png = args.out / "cooldown.png"
    plot(result, png)

    reached = time_to(s, 80.0)
    balance = result["load_energy"] - result["net_cooling_energy"]
    error = abs(result["enthalpy_change"] - balance) / abs(result["enthalpy_change"])
    average_error = abs(result["net_cooling_from_averages"] - result["net_cooling_energy"]) / abs(
        result["net_cooling_energy"])
    print(f"cooldown of the OMEGA detector head, {args.stop_time:g} s simulated in {wall:.1f} s wall time "
          f"({result['fmu_seconds']:.3f} s in the FMU, time_resolution = {args.time_resolution})")
    print(f"  time to 80 K: {reached:.0f} s ({reached / 60:.1f} min)" if reached is not None
          else "  80 K not reached")
    print(f"  final T_cold: {s['T_cold'][-1]:.3f} K at {s['speed'][-1] / RPM:.0f} rpm")
    print(f"  steady-state input power (last 120 s): {steady_input_power(s):.4f} W")
    if args.control == "cold_temperature":
        near = time_to(s, args.setpoint + 0.05)
        print(f"  time to within 0.05 K of the {args.setpoint:g} K set point: {near:.0f} s" if near is not None
              else f"  the {args.setpoint:g} K set point not reached")
    if args.control != "python":
        last = s["time"] >= s["time"][-1] - 120.0
        print(f"  steady-state bus power (last 120 s): {float(np.mean(s['bus_power'][last])):.4f} W; speed limits "
              f"bound {100 * float(np.mean(s['saturated'])):.0f} % of the run (control.saturated)")
    print(f"  energy: cold-mass enthalpy change {result['enthalpy_change']:.3f} J = parasitic load "
          f"{result['load_energy']:.3f} J - net cooling {result['net_cooling_energy']:.3f} J "
          f"(closure {error:.2e}); net cooling from the revolution averages "
          f"{result['net_cooling_from_averages']:.3f} J ({average_error:.2e} from the FMU's total)")
    print(f"wrote {csv} and {png}")


if __name__ == "__main__":
    cli.run_main(main, "cooldown")
