"""CoolProp reference data for the working gases of src/model/gas.rs.

    scripts/gas-tables            write tests/data/gas/{helium,hydrogen,nitrogen}.csv
    scripts/gas-tables --fit      fit hydrogen and nitrogen, print Rust-ready coefficients
    scripts/gas-tables --fit helium hydrogen nitrogen   (any subset)

Model form (model reference, modelDescription/documentation/model.md §1): y = exp(c0 + c1 x + c2 x^2 + c3 x^3) (1 + a1 rho + a2 rho^2)
for viscosity and conductivity, cp/r = d0 + d1 x + d2 x^2 + d3 x^3, with x = ln(T / 100 K) and
the ideal-gas density rho = p / (r T), r = R / M (R = CODATA 2018, M = CoolProp's molar mass).
The six transport coefficients are fitted by least squares on the relative error (Levenberg-
Marquardt) and cp/r by linear least squares on the relative error of CoolProp's ideal-gas cp
(CP0MASS), all over a 60 x 12 grid (geometric in T and in p) of the gas's range below.

Ranges (T in K, p in Pa); every grid point is checked to be single-phase gas or supercritical:
  helium    40-350 K, 0.1-3 MPa  (model reference §1)
  hydrogen  60-350 K, 0.1-3 MPa  (normal hydrogen; supercritical above Tc = 33.1 K, but below
            about 60 K the form cannot follow CoolProp within 3 %: the dilute-gas conductivity
            bends with the onset of rotational heat capacity, and at 3 MPa the fluid is dense,
            Z = 0.49 at 40 K; at 40 K the fit would be 20 % off)
  nitrogen  160-350 K, 0.1-3 MPa (Tc = 126.2 K, pc = 3.40 MPa: near the critical point the
            real-gas density and the critical enhancement of conductivity are far from the
            ideal-gas form, 13 % off at 130 K and 3 MPa, 3.5 % at 150 K; from 160 K, T/Tc = 1.27
            and Z >= 0.85, the fit holds within 2.4 %)

"""

import os

from . import cli

CoolProp = cli.lazy("CoolProp")
np = cli.lazy("numpy")
from .paths import ROOT

# Universal gas constant [J/(mol K)], CODATA 2018 (exact); the model's value.
R_UNIVERSAL = 8.314462618

# name: (CoolProp fluid, T_min [K], T_max [K], p_min [Pa], p_max [Pa])
GASES = {
    "helium": ("Helium", 40.0, 350.0, 1.0e5, 3.0e6),
    "hydrogen": ("Hydrogen", 60.0, 350.0, 1.0e5, 3.0e6),
    "nitrogen": ("Nitrogen", 160.0, 350.0, 1.0e5, 3.0e6),
}

# Reference tables: 15 temperatures (geometric, rounded to 0.1 K) x these 6 pressures.
TABLE_TEMPERATURES = 15
TABLE_PRESSURES = [1.0e5, 3.0e5, 6.0e5, 1.0e6, 2.0e6, 3.0e6]

# Fit grid.
FIT_TEMPERATURES = 60
FIT_PRESSURES = 12

SINGLE_PHASE = {"gas", "supercritical_gas", "supercritical"}


def gas_constant(fluid):
    """The model's specific gas constant r = R / M [J/(kg K)]."""
    return R_UNIVERSAL / CoolProp.CoolProp.PropsSI("M", fluid)


def coolprop_point(fluid, T, p):
    """(rho, cp0, mu, k) from CoolProp at T, p; fails if the point is not single-phase gas."""
    phase = CoolProp.CoolProp.PhaseSI("T", T, "P", p, fluid)
    if phase not in SINGLE_PHASE:
        raise SystemExit(f"{fluid} at {T} K, {p} Pa is {phase}, not a gas: fix the range")
    return tuple(
        CoolProp.CoolProp.PropsSI(key, "T", T, "P", p, fluid) for key in ("Dmass", "CP0MASS", "V", "L")
    )


def grid(name, n_T, pressures):
    fluid, T0, T1, p0, p1 = GASES[name]
    rows = []
    for T in np.geomspace(T0, T1, n_T):
        for p in pressures:
            rows.append((T, p) + coolprop_point(fluid, T, p))
    return np.array(rows)


def table_temperatures(name):
    _, T0, T1, _, _ = GASES[name]
    Ts = np.round(np.geomspace(T0, T1, TABLE_TEMPERATURES), 1)
    Ts[0], Ts[-1] = T0, T1
    return Ts


def write_tables():
    out_dir = os.path.join(ROOT, "tests", "data", "gas")
    os.makedirs(out_dir, exist_ok=True)
    for name, (fluid, T0, T1, p0, p1) in GASES.items():
        path = os.path.join(out_dir, name + ".csv")
        with open(path, "w") as f:
            f.write(f"# CoolProp {CoolProp.__version__}, fluid {fluid}, written by scripts/gas-tables\n")
            f.write(f"# range {T0:g}-{T1:g} K, {p0 / 1e6:g}-{p1 / 1e6:g} MPa; rho is CoolProp's real density\n")
            f.write(f"# molar_mass_kg_mol={CoolProp.CoolProp.PropsSI('M', fluid)!r}\n")
            f.write(f"# gas_constant_J_molK={CoolProp.CoolProp.PropsSI('gas_constant', fluid)!r}\n")
            f.write("T_K,p_Pa,rho_kg_m3,cp0_J_kgK,mu_Pa_s,k_W_mK\n")
            for T in table_temperatures(name):
                for p in TABLE_PRESSURES:
                    rho, cp0, mu, k = coolprop_point(fluid, T, p)
                    f.write(f"{T:g},{p:g},{rho:.10g},{cp0:.10g},{mu:.10g},{k:.10g}\n")
        print("wrote", os.path.relpath(path, ROOT))


def transport_model(theta, x, rho):
    c, a = theta[:4], theta[4:]
    return np.exp(c[0] + x * (c[1] + x * (c[2] + x * c[3]))) * (1 + a[0] * rho + a[1] * rho**2)


def fit_transport(T, rho, y):
    """Least squares on y_model / y - 1 over (c0, c1, c2, c3, a1, a2); Levenberg-Marquardt."""
    x = np.log(T / 100.0)
    basis = np.column_stack([np.ones_like(x), x, x**2, x**3])
    # Start: linear fit of ln y with ln(1 + a1 rho + a2 rho^2) ~ a1 rho + a2 rho^2.
    theta = np.linalg.lstsq(np.column_stack([basis, rho, rho**2]), np.log(y), rcond=None)[0]

    def residual(th):
        return transport_model(th, x, rho) / y - 1

    lam = 1e-3
    for _ in range(500):
        f = residual(theta)
        c, a = theta[:4], theta[4:]
        dilute = np.exp(basis @ c)
        factor = 1 + a[0] * rho + a[1] * rho**2
        J = np.column_stack(
            [basis * (dilute * factor / y)[:, None], (dilute / y * rho)[:, None],
             (dilute / y * rho**2)[:, None]]
        )
        H, g = J.T @ J, J.T @ f
        improved = False
        while lam < 1e12:
            step = np.linalg.solve(H + lam * np.diag(np.diag(H)), -g)
            f_new = residual(theta + step)
            if f_new @ f_new < f @ f:
                theta, lam, improved = theta + step, max(lam / 3, 1e-12), True
                break
            lam *= 4
        if not improved or np.max(np.abs(step) / (np.abs(theta) + 1e-30)) < 1e-12:
            break
    return theta


def fit_cp(T, cp0, r):
    """cp/r polynomial by linear least squares on the relative error of cp."""
    x = np.log(T / 100.0)
    y = cp0 / r
    basis = np.column_stack([np.ones_like(x), x, x**2, x**3])
    return np.linalg.lstsq(basis / y[:, None], np.ones_like(y), rcond=None)[0]


def cp_model(d, T, r):
    x = np.log(T / 100.0)
    return r * (d[0] + x * (d[1] + x * (d[2] + x * d[3])))


def rust_float(v, trim=False):
    """9 significant digits in the style of gas.rs: -1.154_411_40e1 (trim: drop trailing zeros)."""
    mantissa, exponent = f"{v:.8e}".split("e")
    if trim:
        mantissa = mantissa.rstrip("0").rstrip(".") if "." in mantissa else mantissa
        if "." not in mantissa:
            mantissa += ".0"
    sign = "-" if mantissa.startswith("-") else ""
    whole, frac = mantissa.lstrip("-").split(".")
    frac = "_".join(frac[i : i + 3] for i in range(0, len(frac), 3))
    exponent = int(exponent)
    return f"{sign}{whole}.{frac}" + (f"e{exponent}" if exponent else "")


def report(label, rel):
    i = np.argmax(np.abs(rel))
    return f"max {100 * abs(rel[i]):.3f} % (rms {100 * np.sqrt(np.mean(rel**2)):.3f} %)", i


def fit(names):
    for name in names:
        fluid, T0, T1, p0, p1 = GASES[name]
        r = gas_constant(fluid)
        fit_grid = grid(name, FIT_TEMPERATURES, np.geomspace(p0, p1, FIT_PRESSURES))
        check = np.array(
            [(T, p) + coolprop_point(fluid, T, p) for T in table_temperatures(name) for p in TABLE_PRESSURES]
        )
        T, p, _, cp0, mu, k = fit_grid.T
        rho = p / (r * T)  # the model's ideal-gas density
        theta_mu = fit_transport(T, rho, mu)
        theta_k = fit_transport(T, rho, k)
        d = fit_cp(T, cp0, r)

        print(f"// {name} ({fluid}), CoolProp {CoolProp.__version__}, {T0:g}-{T1:g} K, "
              f"{p0 / 1e6:g}-{p1 / 1e6:g} MPa; r = {r:.6f} J/(kg K)")
        Tc, pcheck, _, cp0c, muc, kc = check.T
        rhoc = pcheck / (r * Tc)
        for label, theta, y, yc in (("viscosity", theta_mu, mu, muc), ("conductivity", theta_k, k, kc)):
            on_fit, i = report(label, transport_model(theta, np.log(T / 100), rho) / y - 1)
            on_tab, j = report(label, transport_model(theta, np.log(Tc / 100), rhoc) / yc - 1)
            print(f"//   {label}: fit grid {on_fit} at {T[i]:.1f} K, {p[i]:.3g} Pa; "
                  f"tables {on_tab} at {Tc[j]:g} K, {pcheck[j]:g} Pa")
        on_fit, i = report("cp", cp_model(d, T, r) / cp0 - 1)
        on_tab, j = report("cp", cp_model(d, Tc, r) / cp0c - 1)
        print(f"//   cp: fit grid {on_fit} at {T[i]:.1f} K; tables {on_tab} at {Tc[j]:g} K")
        print(f"molar_mass: {rust_float(CoolProp.CoolProp.PropsSI('M', fluid), trim=True)},")
        print("cp_over_r: [" + ", ".join(rust_float(v) for v in d) + "],")
        for label, theta in (("viscosity", theta_mu), ("conductivity", theta_k)):
            print(f"{label}: TransportFit {{")
            print("    c: [" + ", ".join(rust_float(v) for v in theta[:4]) + "],")
            print("    a: [" + ", ".join(rust_float(v) for v in theta[4:]) + "],")
            print("},")
        print(f"range: ValidityRange {{ temperature_min: {T0:.1f}, temperature_max: {T1:.1f}, "
              f"pressure_min: {rust_float(p0, True)}, "
              f"pressure_max: {rust_float(p1, True)} }},")
        print()


def main():
    parser = cli.parser("scripts/gas-tables", __doc__.splitlines()[0])
    parser.add_argument("--fit", nargs="*", metavar="GAS", choices=sorted(GASES),
                        help="fit the given gases (default: hydrogen nitrogen) instead of writing tables")
    args = parser.parse_args()
    if args.fit is None:
        write_tables()
    else:
        fit(args.fit or ["hydrogen", "nitrogen"])


if __name__ == "__main__":
    from .cli import run_main

    run_main(main, "gas-tables")
