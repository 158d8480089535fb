//! The cooler's electronics as its users run them (model reference §16): what sets the speed.
//!
//! - `speed`: the `speed` input (default; nothing here runs).
//! - `cold_temperature`: a PI controller sets the speed so that the `T_cold` input follows the
//!   `T_setpoint` input, as the cooler's electronics do with the cold-tip sensor ([`Controller`]).
//! - `bus_power`: the speed at which the cycle's mean bus power equals the
//!   `bus_power_demand` input ([`solve_speed`]), as many space coolers are operated.
//!
//! Both regulating modes act at a fixed internal control period on an absolute time grid
//! t₀ + k Δ, whatever the communication step, hold the speed between control instants, and clip
//! it to [speed_min, speed_max]; `control.saturated` says when those limits bind.

use serde::{Deserialize, Serialize};

/// What sets the speed (FMU parameter `control.mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControlMode {
    /// The `speed` input (default).
    Speed,
    /// A PI controller holding `T_cold` at `T_setpoint`.
    ColdTemperature,
    /// The speed at which `cycle.bus_power` equals `bus_power_demand`.
    BusPower,
}

/// The controller's parameters (FMU parameters `control.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Control {
    /// Speed, cold-tip temperature or bus power.
    pub mode: ControlMode,
    /// Proportional gain K_p: speed per kelvin of T_cold above the set point [rad/(s K)].
    pub proportional_gain: f64,
    /// Integral gain K_i [rad/(s² K)].
    pub integral_gain: f64,
    /// Lowest speed the electronics command [rad/s].
    pub speed_min: f64,
    /// Highest speed the electronics command [rad/s].
    pub speed_max: f64,
    /// Largest rate of change of the commanded speed [rad/s²].
    pub slew_rate: f64,
    /// Control period Δ \[s\]: the command is updated at t₀ + k Δ.
    pub period: f64,
}

/// The controller's outputs (FMU outputs `control.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControlOutputs {
    /// Whether the speed limits bind (false in `speed` mode).
    pub saturated: bool,
}

/// The controller's state, part of the FMU state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// The commanded speed in force [rad/s].
    pub speed: f64,
    /// The PI controller's integral term [rad/s].
    pub integral: f64,
    /// Start time t₀ of the control grid \[s\].
    pub origin: f64,
    /// Control instants passed \[1\].
    pub updates: u64,
    /// Whether the speed limits bound at the last update.
    pub saturated: bool,
    /// The `speed` input at the start [rad/s]: a later different one is ignored with a notice.
    pub start_input: f64,
}

impl Controller {
    /// A controller that starts at `speed` [rad/s] (clipped to the limits: the start is bumpless
    /// from there) at `origin` \[s\].
    pub fn new(c: &Control, speed: f64, origin: f64) -> Controller {
        let speed_input = speed;
        let speed = match c.mode {
            ControlMode::Speed => speed,
            _ => speed.clamp(c.speed_min, c.speed_max),
        };
        Controller {
            speed,
            integral: 0.0,
            origin,
            updates: 0,
            saturated: false,
            start_input: speed_input,
        }
    }

    /// The time of the next control instant \[s\].
    pub fn next_update(&self, c: &Control) -> f64 {
        self.origin + self.updates as f64 * c.period
    }

    /// One PI update with the error e = T_cold − T_setpoint `error` \[K\] (positive: too warm,
    /// faster):
    ///
    /// - I ← I + K_i e Δ; wanted ω* = K_p e + I;
    /// - ω* clipped to [speed_min, speed_max], then moved from the speed in force by at most
    ///   slew_rate × Δ: the speed applied;
    /// - anti-windup by back-calculation (Åström and Hägglund): while a speed limit binds, the
    ///   integral is pulled towards the limit, I ← I + (ω_limited − ω*) Δ/T_t, with the tracking
    ///   time T_t = ½ K_p/K_i (half the integral time): in saturation it settles at
    ///   ω_max − ½ K_p e, above what a held measurement's step in K_p e takes away (so a long
    ///   communication step does not drop the speed off the limit at every step), and far enough
    ///   below ω_max that recovery has no windup overshoot. The slew limit, a transient, does not
    ///   pull it (the ramp is then the slew rate's whatever the sampling);
    /// - bumpless start: at the first update I = ω_start − K_p e, so the command starts at the
    ///   speed the machine turns at.
    pub fn update_pi(&mut self, c: &Control, error: f64) {
        let kp_e = c.proportional_gain * error;
        if self.updates == 0 {
            self.integral = self.speed - kp_e;
        }
        let mut integral = self.integral + c.integral_gain * error * c.period;
        let wanted = kp_e + integral;
        let limited = wanted.clamp(c.speed_min, c.speed_max);
        let slew = c.slew_rate * c.period;
        let applied = limited.clamp(self.speed - slew, self.speed + slew);
        self.saturated = wanted != limited;
        if self.saturated {
            let pull = if c.integral_gain > 0.0 {
                (c.period * 2.0 * c.integral_gain / c.proportional_gain.max(f64::MIN_POSITIVE))
                    .min(1.0)
            } else {
                1.0
            };
            integral += (limited - wanted) * pull;
        }
        self.integral = integral;
        self.speed = applied;
        self.updates += 1;
    }

    /// Records the speed a bus-power solve chose ([`solve_speed`]) and whether it was clipped.
    pub fn set_solved(&mut self, speed: f64, saturated: bool) {
        self.speed = speed;
        self.saturated = saturated;
        self.updates += 1;
    }
}

/// The speed in [speed_min, speed_max] at which `bus_power(ω)` \[W\] equals `demand` \[W\], and
/// whether a limit binds (the demand is out of reach: the nearer limit), starting from `guess`
/// [rad/s] (the speed in force: between control instants the demand and the temperatures move
/// little). Secant steps from the guess while they stay within the limits and shrink (typically
/// 3 or 4 evaluations); otherwise regula falsi with the Illinois modification on the bracket of
/// the limits, which cannot fail on a monotonic curve. Converged at |P − demand| ≤ 1e-12 ×
/// demand or a step of 1e-14 ω.
pub fn solve_speed<E>(
    c: &Control,
    demand: f64,
    guess: f64,
    mut bus_power: impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, bool), E> {
    let tolerance = 1e-12 * demand.abs().max(1e-300);
    let (lo, hi) = (c.speed_min, c.speed_max);
    let x0 = guess.clamp(lo, hi);
    let mut f0 = bus_power(x0)? - demand;
    if f0.abs() <= tolerance {
        return Ok((x0, false));
    }
    let mut x1 = if x0 < hi {
        x0 + 1e-3 * x0.max(1.0)
    } else {
        x0 - 1e-3 * x0.max(1.0)
    };
    x1 = x1.clamp(lo, hi);
    let mut f1 = bus_power(x1)? - demand;
    let mut x0 = x0;
    for _ in 0..8 {
        if f1.abs() <= tolerance {
            return Ok((x1, false));
        }
        if f1 == f0 {
            break;
        }
        let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        if !(x2 > lo && x2 < hi) || (x2 - x1).abs() > (x1 - x0).abs().max(1e-3 * x1) {
            break;
        }
        if (x2 - x1).abs() <= 1e-14 * x2 {
            return Ok((x2, false));
        }
        (x0, f0) = (x1, f1);
        x1 = x2;
        f1 = bus_power(x1)? - demand;
    }
    bracketed(lo, hi, demand, tolerance, bus_power)
}

/// Regula falsi with the Illinois modification on [lo, hi]; the nearer limit when the demand is
/// out of reach (and true).
fn bracketed<E>(
    lo: f64,
    hi: f64,
    demand: f64,
    tolerance: f64,
    mut bus_power: impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, bool), E> {
    let (mut a, mut b) = (lo, hi);
    let mut fa = bus_power(a)? - demand;
    if fa >= 0.0 {
        return Ok((a, fa > 0.0));
    }
    let mut fb = bus_power(b)? - demand;
    if fb <= 0.0 {
        return Ok((b, fb < 0.0));
    }
    let mut side = 0;
    for _ in 0..200 {
        let x = (a * fb - b * fa) / (fb - fa);
        let x = if x > a && x < b { x } else { 0.5 * (a + b) };
        let fx = bus_power(x)? - demand;
        if fx.abs() <= tolerance || (b - a) <= 1e-14 * b {
            return Ok((x, false));
        }
        if (fx < 0.0) == (fa < 0.0) {
            (a, fa) = (x, fx);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            (b, fb) = (x, fx);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    Ok((0.5 * (a + b), false))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn control() -> Control {
        Control {
            mode: ControlMode::ColdTemperature,
            proportional_gain: 10.0,
            integral_gain: 1.0,
            speed_min: 50.0,
            speed_max: 400.0,
            slew_rate: 1000.0,
            period: 0.1,
        }
    }

    /// The first update starts from the speed in force (bumpless): with a zero error the speed
    /// does not move.
    #[test]
    fn the_start_is_bumpless() {
        let c = control();
        let mut k = Controller::new(&c, 188.0, 0.0);
        k.update_pi(&c, 0.0);
        assert_eq!(k.speed, 188.0);
        k.update_pi(&c, 0.0);
        assert_eq!(k.speed, 188.0);
    }

    /// A long positive error saturates at the maximum without winding the integral up: one
    /// update of negative error brings the command back below the limit.
    #[test]
    fn no_windup_at_the_limit() {
        let c = control();
        let mut k = Controller::new(&c, 188.0, 0.0);
        for _ in 0..10_000 {
            k.update_pi(&c, 5.0);
        }
        assert!(k.saturated && k.speed == 400.0);
        k.update_pi(&c, -0.5);
        assert!(!k.saturated && k.speed < 400.0);
    }

    /// The slew limit bounds each update's change of speed.
    #[test]
    fn the_slew_rate_bounds_the_change() {
        let mut c = control();
        c.slew_rate = 20.0;
        let mut k = Controller::new(&c, 100.0, 0.0);
        k.update_pi(&c, 0.0);
        k.update_pi(&c, 100.0);
        assert!((k.speed - 102.0).abs() < 1e-12);
    }

    /// The solve finds the root of a monotonic power curve to 1e-12, and clips out of reach.
    #[test]
    fn solve_finds_the_demand_or_clips() {
        let c = control();
        let p = |w: f64| -> Result<f64, ()> { Ok(0.5 + 1e-3 * w + 2e-5 * w * w) };
        for guess in [50.0, 188.0, 400.0] {
            let (w, sat) = solve_speed(&c, 2.0, guess, p).unwrap();
            assert!(!sat && (p(w).unwrap() / 2.0 - 1.0).abs() < 1e-12);
            assert_eq!(solve_speed(&c, 0.1, guess, p).unwrap(), (50.0, true));
            assert_eq!(solve_speed(&c, 100.0, guess, p).unwrap(), (400.0, true));
        }
    }
}
