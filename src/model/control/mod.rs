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

pub mod trend;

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
    /// Time constant τ of the cold-tip sensor's first-order filter \[s\] (0: unfiltered).
    pub sensor_time_constant: f64,
}

/// What limits the speed command (FMU output `control.limit`), in the order they are applied:
/// the speed range, then the supply, then the slew rate.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub enum ControlLimit {
    /// Nothing: the command is what the controller wants (always in `speed` mode unless the
    /// supply cannot drive the speed input).
    #[default]
    None,
    /// `control.speed_min`.
    SpeedMin,
    /// `control.speed_max`.
    SpeedMax,
    /// `control.slew_rate`.
    Slew,
    /// The bus voltage `drive.bus_voltage` (with the winding's and the converter's drops).
    Voltage,
    /// The converter's current limit `drive.current_limit`.
    Current,
}

/// The controller's outputs (FMU outputs `control.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControlOutputs {
    /// Whether a limit binds the command (`limit` is not `none`).
    pub saturated: bool,
    /// The limit that binds.
    pub limit: ControlLimit,
    /// The sensor's temperature: T_cold through the first-order filter of
    /// `control.sensor_time_constant` \[K\].
    pub sensor_temperature: f64,
}

/// The highest speed the supply can drive at the operating point in force, and which of its
/// limits sets it ([`crate::model::drive::Drive::supply_speed`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupplyBound {
    /// The speed [rad/s] (≥ 0).
    pub speed: f64,
    /// [`ControlLimit::Voltage`] or [`ControlLimit::Current`].
    pub limit: ControlLimit,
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
    /// The limit that bound at the last update.
    pub limit: ControlLimit,
    /// The `speed` input at the start [rad/s]: a later different one is ignored with a notice.
    pub start_input: f64,
    /// The filtered cold-tip temperature the PI controller reads \[K\].
    pub sensor: f64,
}

impl Controller {
    /// A controller that starts at `speed` [rad/s] (clipped to the limits: the start is bumpless
    /// from there) at `origin` \[s\], its sensor at `temperature` \[K\].
    pub fn new(c: &Control, speed: f64, temperature: f64, origin: f64) -> Controller {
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
            limit: ControlLimit::None,
            start_input: speed_input,
            sensor: temperature,
        }
    }

    /// Whether a limit bound at the last update.
    pub fn saturated(&self) -> bool {
        self.limit != ControlLimit::None
    }

    /// The time of the next control instant \[s\].
    pub fn next_update(&self, c: &Control) -> f64 {
        self.origin + self.updates as f64 * c.period
    }

    /// The sensor over `dt` \[s\] with the cold tip at `temperature` \[K\] throughout: the exact
    /// response of the first-order filter τ dT_s/dt = T − T_s, T_s ← T + (T_s − T) e^(−dt/τ)
    /// (τ = 0: T_s = T). Exact for a temperature held over each interval, so the sensor at a
    /// control instant does not depend on how the time up to it was split into steps; and it
    /// filters the cycle's ripple before the control instants sample it (no aliasing).
    ///
    /// Once the update rounds back to T_s (the decay of |T_s − T| is below half an ulp) with
    /// T_s within 1e-12 of T, the sensor takes T: a change at round-off, without which it would
    /// stall some ulps short for good (ten at Δ = 0.05 s and τ = 1 s), the error T_s − T_setpoint
    /// would never reach 0 and the PI's integral would creep by an ulp or two at every instant,
    /// a new operating point each time, where the cold tip is held at the set point.
    pub fn sense(&mut self, c: &Control, temperature: f64, dt: f64) {
        if c.sensor_time_constant <= 0.0 {
            self.sensor = temperature;
            return;
        }
        let exact =
            temperature + (self.sensor - temperature) * (-dt / c.sensor_time_constant).exp();
        let stalled =
            exact == self.sensor && (self.sensor - temperature).abs() <= 1e-12 * temperature.abs();
        self.sensor = if stalled { temperature } else { exact };
    }

    /// The command `wanted` [rad/s] within the limits, in their order: the speed range, the
    /// supply (`supply`, with a drive), then the slew rate from the speed in force; and the limit
    /// that set it.
    pub fn limited(
        &self,
        c: &Control,
        wanted: f64,
        supply: Option<SupplyBound>,
    ) -> (f64, ControlLimit) {
        let (mut speed, mut limit) = if wanted > c.speed_max {
            (c.speed_max, ControlLimit::SpeedMax)
        } else if wanted < c.speed_min {
            (c.speed_min, ControlLimit::SpeedMin)
        } else {
            (wanted, ControlLimit::None)
        };
        if let Some(s) = supply.filter(|s| speed > s.speed) {
            (speed, limit) = (s.speed, s.limit);
        }
        let slew = c.slew_rate * c.period;
        if speed > self.speed + slew {
            (speed, limit) = (self.speed + slew, ControlLimit::Slew);
        } else if speed < self.speed - slew {
            (speed, limit) = (self.speed - slew, ControlLimit::Slew);
        }
        (speed, limit)
    }

    /// One PI update with the error e = T_s − T_setpoint `error` \[K\] of the sensor (positive:
    /// too warm, faster), within the limits ([`Controller::limited`]):
    ///
    /// - I ← I + K_i e Δ; wanted ω* = K_p e + I;
    /// - the speed applied ω is ω* within the limits;
    /// - anti-windup by back-calculation against whichever limit binds (speed range, supply or
    ///   slew): I ← ω − K_p e, the integral for which the PI gives the speed applied. The
    ///   controller is then the velocity form of the PI, dω = K_p de + K_i e Δ, clipped: it never
    ///   winds up, so it leaves a limit as soon as the error asks, and a slew limit delays the
    ///   ramp without an overshoot behind it;
    /// - bumpless start: at the first update I = ω_start − K_p e, so the command starts at the
    ///   speed the machine turns at.
    pub fn update_pi(&mut self, c: &Control, error: f64, supply: Option<SupplyBound>) {
        let kp_e = c.proportional_gain * error;
        if self.updates == 0 {
            self.integral = self.speed - kp_e;
        }
        let integral = self.integral + c.integral_gain * error * c.period;
        let (applied, limit) = self.limited(c, kp_e + integral, supply);
        self.integral = if limit == ControlLimit::None {
            integral
        } else {
            applied - kp_e
        };
        self.speed = applied;
        self.limit = limit;
        self.updates += 1;
    }

    /// Records the speed a bus-power solve chose ([`solve_speed`]; `clipped`: the limit that
    /// bound it there), within the supply and the slew rate.
    pub fn set_solved(
        &mut self,
        c: &Control,
        speed: f64,
        clipped: ControlLimit,
        supply: Option<SupplyBound>,
    ) {
        let (applied, limit) = self.limited(c, speed, supply);
        self.limit = if limit == ControlLimit::None {
            clipped
        } else {
            limit
        };
        self.speed = applied;
        self.updates += 1;
    }

    /// The controller's own numbers finite and within their ranges (for restored states).
    pub fn check(&self, c: &Control) -> Result<(), String> {
        let finite = [
            ("speed command", self.speed),
            ("integral", self.integral),
            ("control grid origin", self.origin),
            ("start speed input", self.start_input),
            ("sensor temperature", self.sensor),
        ];
        if let Some((name, v)) = finite.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!("the controller's {name} = {v} is not finite"));
        }
        if c.mode != ControlMode::Speed && !(self.speed >= 0.0 && self.speed <= c.speed_max) {
            return Err(format!(
                "the controller's speed command {} rad/s is outside [0, control.speed_max = {}]",
                self.speed, c.speed_max
            ));
        }
        if self.sensor <= 0.0 {
            return Err(format!(
                "the controller's sensor temperature {} K is not positive",
                self.sensor
            ));
        }
        Ok(())
    }
}

/// The speed in [speed_min, speed_max] at which `bus_power(ω)` \[W\] equals `demand` \[W\], and
/// whether a limit binds (the demand is out of reach: the nearer limit), starting from `guess`
/// [rad/s] (the speed in force, or where the root is expected: between control instants the
/// demand and the temperatures move little). Secant steps from the guess while they stay within
/// the limits and shrink (typically 3 or 4 evaluations); otherwise regula falsi with the
/// Illinois modification on the bracket of the limits, which cannot fail on a monotonic curve.
/// Converged at |P − demand| ≤ 1e-13 × demand or a step of 1e-14 ω: ten times inside the
/// 1e-12 two solves from different guesses must agree to (ω dP/dω ≈ 0.6 P, so 1e-12 of the
/// demand would be ~1.7e-12 of the speed), and some ten times above the round-off of P.
pub fn solve_speed<E>(
    c: &Control,
    demand: f64,
    guess: f64,
    bus_power: impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, bool), E> {
    solve_speed_with_slope(c, demand, guess, None, bus_power).map(|(x, clipped, _)| (x, clipped))
}

/// [`solve_speed`] with the slope dP/dω [W/(rad/s)] of an earlier solve nearby (`slope`): the
/// second point is the Newton step from the guess with that slope instead of a step of 1e-3 ω,
/// which saves about one evaluation when the demand or the temperatures moved a little. Also
/// returns the slope this solve measured: the last secant across a change of P of at least
/// 1e-9 of the demand (P's round-off, ~1e-14 of it, then moves the slope by ≤ 1e-5 of itself;
/// a secant across the last few ulps before the root would be noise), None without one.
pub fn solve_speed_with_slope<E>(
    c: &Control,
    demand: f64,
    guess: f64,
    slope: Option<f64>,
    mut bus_power: impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, bool, Option<f64>), E> {
    let tolerance = 1e-13 * demand.abs().max(1e-300);
    let conditioned = |df: f64| df.abs() >= 1e-9 * demand.abs();
    let (lo, hi) = (c.speed_min, c.speed_max);
    let x0 = guess.clamp(lo, hi);
    let mut f0 = bus_power(x0)? - demand;
    if f0.abs() <= tolerance {
        return Ok((x0, false, None));
    }
    let newton = slope
        .filter(|s| s.is_finite() && *s > 0.0)
        .map(|s| x0 - f0 / s)
        // Within the limits, and a step of more than a few ulps (two points for the secant; a
        // start predicted to 1e-12 needs a step of about that).
        .filter(|x| {
            let step = (x - x0).abs();
            *x > lo && *x < hi && step <= 0.1 * x0.max(1.0) && step > 1e-15 * x0.max(1.0)
        });
    let mut x1 = newton.unwrap_or(if x0 < hi {
        x0 + 1e-3 * x0.max(1.0)
    } else {
        x0 - 1e-3 * x0.max(1.0)
    });
    x1 = x1.clamp(lo, hi);
    let mut f1 = bus_power(x1)? - demand;
    let mut x0 = x0;
    let mut measured = None;
    for _ in 0..8 {
        let secant = (f1 - f0) / (x1 - x0);
        if conditioned(f1 - f0) && secant.is_finite() {
            measured = Some(secant);
        }
        if f1.abs() <= tolerance {
            return Ok((x1, false, measured));
        }
        if f1 == f0 {
            break;
        }
        let x2 = x1 - f1 / secant;
        if !(x2 > lo && x2 < hi) || (x2 - x1).abs() > (x1 - x0).abs().max(1e-3 * x1) {
            break;
        }
        if (x2 - x1).abs() <= 1e-14 * x2 {
            return Ok((x2, false, measured));
        }
        (x0, f0) = (x1, f1);
        x1 = x2;
        f1 = bus_power(x1)? - demand;
    }
    bracketed(lo, hi, demand, tolerance, bus_power).map(|(x, clipped)| (x, clipped, None))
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
            sensor_time_constant: 0.0,
        }
    }

    /// The first update starts from the speed in force (bumpless): with a zero error the speed
    /// does not move.
    #[test]
    fn the_start_is_bumpless() {
        let c = control();
        let mut k = Controller::new(&c, 188.0, 80.0, 0.0);
        k.update_pi(&c, 0.0, None);
        assert_eq!(k.speed, 188.0);
        k.update_pi(&c, 0.0, None);
        assert_eq!(k.speed, 188.0);
    }

    /// A long positive error saturates at the maximum without winding the integral up: one
    /// update of negative error brings the command back below the limit.
    #[test]
    fn no_windup_at_the_limit() {
        let c = control();
        let mut k = Controller::new(&c, 188.0, 80.0, 0.0);
        for _ in 0..10_000 {
            k.update_pi(&c, 5.0, None);
        }
        assert!(k.saturated() && k.speed == 400.0);
        k.update_pi(&c, -0.5, None);
        assert!(!k.saturated() && k.speed < 400.0);
    }

    /// Against the slew limit the integral does not wind up: after a long ramp towards a far
    /// target, one update of negative error turns the command down at once (the old
    /// back-calculation against the speed range only kept ramping up).
    #[test]
    fn no_windup_against_the_slew_limit() {
        let mut c = control();
        c.slew_rate = 2.0;
        let mut k = Controller::new(&c, 100.0, 80.0, 0.0);
        for _ in 0..100 {
            k.update_pi(&c, 5.0, None);
            assert_eq!(k.limit, ControlLimit::Slew);
        }
        let top = k.speed;
        k.update_pi(&c, -0.01, None);
        assert!(k.speed < top, "{} after {top}", k.speed);
    }

    /// The supply bound clips the command and is named; below it nothing binds.
    #[test]
    fn the_supply_bound_clips_and_is_named() {
        let c = control();
        let mut k = Controller::new(&c, 300.0, 80.0, 0.0);
        let supply = SupplyBound {
            speed: 320.0,
            limit: ControlLimit::Voltage,
        };
        for _ in 0..100 {
            k.update_pi(&c, 5.0, Some(supply));
        }
        assert_eq!((k.speed, k.limit), (320.0, ControlLimit::Voltage));
        k.update_pi(&c, -5.0, Some(supply));
        assert!(k.speed < 320.0 && k.limit != ControlLimit::Voltage);
    }

    /// The sensor is the exact first-order response: e^-1 of a step left after one time
    /// constant however the time is split, and no filter at τ = 0.
    #[test]
    fn the_sensor_filter_is_exact_and_split_independent() {
        let mut c = control();
        c.sensor_time_constant = 2.0;
        let (mut one, mut many) = (
            Controller::new(&c, 100.0, 90.0, 0.0),
            Controller::new(&c, 100.0, 90.0, 0.0),
        );
        one.sense(&c, 80.0, 2.0);
        for _ in 0..64 {
            many.sense(&c, 80.0, 2.0 / 64.0);
        }
        let expected = 80.0 + 10.0 * (-1.0f64).exp();
        assert!((one.sensor - expected).abs() < 1e-13);
        assert!((many.sensor - expected).abs() < 1e-12);
        c.sensor_time_constant = 0.0;
        one.sense(&c, 81.5, 1e-3);
        assert_eq!(one.sensor, 81.5);
    }

    /// Held at T, the sensor reaches T bit for bit (the exact update alone stalls ten ulps
    /// short at Δ/τ = 0.05); a tiny step far from T still moves it by the exact update only.
    #[test]
    fn the_sensor_reaches_a_held_temperature() {
        let mut c = control();
        c.sensor_time_constant = 1.0;
        let mut k = Controller::new(&c, 100.0, 85.0, 0.0);
        for _ in 0..2000 {
            k.sense(&c, 80.0, 0.05);
        }
        assert_eq!(k.sensor, 80.0);
        let mut far = Controller::new(&c, 100.0, 80.001, 0.0);
        far.sense(&c, 80.0, 1e-15);
        assert_eq!(far.sensor, 80.001);
        let mut near = Controller::new(&c, 100.0, 80.0 + 1e-10, 0.0);
        near.sense(&c, 80.0, 1e-12);
        assert_eq!(near.sensor, 80.0 + 1e-10);
    }

    /// The slew limit bounds each update's change of speed.
    #[test]
    fn the_slew_rate_bounds_the_change() {
        let mut c = control();
        c.slew_rate = 20.0;
        let mut k = Controller::new(&c, 100.0, 80.0, 0.0);
        k.update_pi(&c, 0.0, None);
        k.update_pi(&c, 100.0, None);
        assert!((k.speed - 102.0).abs() < 1e-12);
    }

    /// With the slope of a solve nearby, the solve finds the same root to 1e-12 in fewer
    /// evaluations; a useless slope (0, negative, NaN, far off) costs nothing but the hint.
    #[test]
    fn a_slope_hint_saves_evaluations() {
        let c = control();
        let p = |w: f64| 0.5 + 1e-3 * w + 2e-5 * w * w;
        let count = |demand: f64, guess: f64, slope: Option<f64>| {
            let mut n = 0;
            let (w, sat, s) = solve_speed_with_slope(&c, demand, guess, slope, |w| {
                n += 1;
                Ok::<_, ()>(p(w))
            })
            .unwrap();
            assert!(!sat && (p(w) / demand - 1.0).abs() < 1e-12, "{slope:?}");
            (n, w, s)
        };
        // The first solve from afar; the next from its root with the demand moved by 1e-4.
        let (_, root, slope) = count(1.3, 176.4, None);
        assert!(slope.is_some());
        let (hinted, ..) = count(1.3001, root, slope);
        let (plain, ..) = count(1.3001, root, None);
        assert!(hinted < plain, "{hinted} with the slope, {plain} without");
        for useless in [0.0, -1.0, f64::NAN, 1e-9, 1e9] {
            count(1.3001, root, Some(useless));
        }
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
