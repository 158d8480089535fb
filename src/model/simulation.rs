//! Time marching of the model for the FMU: the shaft turns along the actual crank-angle path of
//! each step, the instantaneous quantities are integrated on the crank-angle grid (trapezoids
//! between grid points and the step ends), and each revolution is closed into cycle averages.
//!
//! The library's cycle totals ([`steady_cycle`]) come out of the same integration, so at constant
//! inputs the FMU's averages equal them to round-off.

use super::balance::{self, Balance, Energies};
use super::cycle::{CycleConstants, Instant, Model};
use super::envelope::{self, Category, Notice};
use super::outputs::{CycleAverages, EnergyTotals, Outputs};
use super::params::{CrankAngleSource, Inputs, ParameterError, Parameters, CRANK_ANGLE_RANGE};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::f64::consts::PI;

/// Why the model refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// An invalid parameter or input.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A step that cannot be taken.
    #[error("{0}")]
    Step(String),
}

/// A crank angle within this fraction of a substep of a grid point is that grid point: step
/// ends computed as θ + ω h land on the grid up to round-off.
const SNAP: f64 = 1e-9;

/// Where a crank angle lies on the grid of `n` points a revolution.
struct Grid {
    substep: f64,
}

impl Grid {
    fn new(n: usize) -> Grid {
        Grid {
            substep: 2.0 * PI / n as f64,
        }
    }

    /// The grid index of θ when θ is (within [`SNAP`]) a grid point.
    fn index_of(&self, theta: f64) -> Option<i64> {
        let k = (theta / self.substep).round();
        ((theta / self.substep - k).abs() < SNAP).then_some(k as i64)
    }

    /// The nearest grid index beyond θ: above it (`up`) or below it.
    fn beyond(&self, theta: f64, up: bool) -> i64 {
        let x = theta / self.substep;
        (if up { x.ceil() } else { x.floor() }) as i64
    }

    fn angle(&self, k: i64) -> f64 {
        k as f64 * self.substep
    }

    /// Whether every grid index up to |θ| is exact (|θ|/substep ≤ [`MAX_GRID_INDEX`]).
    fn holds(&self, theta: f64) -> bool {
        (theta / self.substep).abs() <= MAX_GRID_INDEX
    }
}

/// The largest grid index a step may reach: 2⁵³, below which every integer is a double, far
/// from `i64`'s limits. The declared ranges keep the start of a step below 1.6e14; only a step
/// of more than about 1e15 substeps (years of computing) would reach it, and is refused.
pub const MAX_GRID_INDEX: f64 = 9_007_199_254_740_992.0;

/// Integrates from `theta0` to `theta1` along the direction of the speed `omega` (forwards,
/// θ1 > θ0, for ω > 0; backwards, θ1 < θ0, for ω < 0), calling `node` with each segment's energies
/// and whether the segment ends on a revolution boundary (a grid point whose index is a multiple
/// of the substeps). Returns the final instant. The caller keeps |θ|/substep within
/// [`MAX_GRID_INDEX`], so every index is exact and no arithmetic on it overflows.
///
/// The hot path of the FMU: the grid points in between are evaluated as their integrands only
/// ([`Model::rates`]), the final point as a whole [`Instant`] for the outputs; each segment is one
/// [`Energies::trapezoid`] (its duration Δθ/ω is positive in either direction), and the boundary
/// test follows the grid index without a division.
fn march(
    model: &Model,
    c: &CycleConstants,
    start: &Instant,
    theta0: f64,
    theta1: f64,
    mut node: impl FnMut(&Energies, bool),
) -> Instant {
    let grid = Grid::new(c.substeps);
    let n = c.substeps as i64;
    let omega = c.operating_point.speed;
    let forwards = theta1 >= theta0;
    let dir: i64 = if forwards { 1 } else { -1 };
    // The first grid point strictly after θ0 and the last strictly before θ1, along `dir`.
    let first = match grid.index_of(theta0) {
        Some(k) => k + dir,
        None => grid.beyond(theta0, forwards),
    };
    let end = grid.index_of(theta1);
    let last = end
        .map(|k| k - dir)
        .unwrap_or_else(|| grid.beyond(theta1, !forwards));
    let count = (last - first) * dir + 1;
    let segment = Energies::trapezoid;
    let mut a = start.rates();
    let mut theta_a = theta0;
    // k.rem_euclid(n) of the grid index k, stepped along with k.
    let mut k = first;
    let mut phase = first.rem_euclid(n);
    for _ in 0..count.max(0) {
        let theta_b = grid.angle(k);
        let b = model.rates(c, theta_b);
        node(&segment(&a, &b, (theta_b - theta_a) / omega), phase == 0);
        k += dir;
        phase += dir;
        if phase == n {
            phase = 0;
        } else if phase < 0 {
            phase = n - 1;
        }
        a = b;
        theta_a = theta_b;
    }
    let theta_end = end.map(|k| grid.angle(k)).unwrap_or(theta1);
    let b = model.instant(c, theta_end);
    let boundary = end.is_some_and(|k| k.rem_euclid(n) == 0);
    node(
        &segment(&a, &b.rates(), (theta_end - theta_a) / omega),
        boundary,
    );
    b
}

/// One revolution at constant inputs from θ = 0 on the grid: the library's cycle totals.
pub fn steady_cycle(model: &Model, c: &CycleConstants) -> (Energies, CycleAverages, Balance) {
    let mut total = Energies::default();
    let speed = c.operating_point.speed;
    if speed != 0.0 {
        // One revolution in the direction of rotation.
        let start = model.instant(c, 0.0);
        march(model, c, &start, 0.0, (2.0 * PI).copysign(speed), |e, _| {
            accumulate(&mut total, e)
        });
    } else {
        // At rest nothing turns: the constant rates over one second.
        let i = model.instant(c, 0.0);
        total.add_trapezoid(&i, &i, 1.0);
    }
    let (averages, balance) = balance::averages(&total, &model.parameters, &c.operating_point);
    (total, averages, balance)
}

fn accumulate(total: &mut Energies, e: &Energies) {
    total.duration += e.duration;
    total.indicated_work += e.indicated_work;
    total.expansion_heat += e.expansion_heat;
    total.compression_heat += e.compression_heat;
    total.pressure_time += e.pressure_time;
    total.loss.add_scaled(&e.loss, 1.0);
}

/// The state that a simulation is: everything else is derived from it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    parameters: Parameters,
    inputs: Inputs,
    time: f64,
    /// Crank angle reached [rad].
    theta: f64,
    /// Energies of the revolution under way, and whether it began at a revolution boundary.
    revolution: Energies,
    revolution_complete_from_start: bool,
    averages: CycleAverages,
    totals: EnergyTotals,
    /// Shaft angle turned since the start [rad].
    turned: f64,
    warned: BTreeSet<String>,
    pending_notices: Vec<Notice>,
}

impl State {
    /// Records the warning `key` as raised; true the first time. No allocation once raised (the
    /// check comes every step a driven crank angle or an operating point outside a range does).
    fn first_warning(&mut self, key: &str) -> bool {
        !self.warned.contains(key) && self.warned.insert(key.to_string())
    }

    /// Queues a notice the first time its key is raised.
    fn notice(&mut self, category: Category, key: &str, message: impl FnOnce() -> String) {
        if self.first_warning(key) {
            self.pending_notices.push(Notice {
                category,
                key: key.to_string(),
                message: message(),
            });
        }
    }

    /// At a revolution boundary: the averages of the revolution just closed (when it began at a
    /// boundary), and a new revolution. Once a revolution, kept out of the marching loop.
    #[cold]
    #[inline(never)]
    fn close_revolution(&mut self) {
        if self.revolution_complete_from_start {
            self.averages = balance::averages(&self.revolution, &self.parameters, &self.inputs).0;
        }
        self.revolution = Energies::default();
        self.revolution_complete_from_start = true;
    }
}

/// A running simulation.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(into = "State", try_from = "State")]
pub struct Simulation {
    state: State,
    model: Model,
    constants: CycleConstants,
    /// The instant at `instant_theta` for `constants`: what the outputs show.
    instant: Instant,
    instant_theta: f64,
    outputs: Outputs,
}

impl From<Simulation> for State {
    fn from(s: Simulation) -> State {
        s.state
    }
}

impl TryFrom<State> for Simulation {
    type Error = ModelError;
    fn try_from(state: State) -> Result<Simulation, ModelError> {
        let model = Model::new(state.parameters)?;
        let constants = model.cycle_constants(state.inputs)?;
        Ok(Simulation::assemble(state, model, constants))
    }
}

impl Simulation {
    /// A simulation of a state with its model and cycle constants already built.
    fn assemble(state: State, model: Model, constants: CycleConstants) -> Simulation {
        let instant = model.instant(&constants, state.theta);
        let mut s = Simulation {
            instant_theta: state.theta,
            state,
            model,
            constants,
            instant,
            outputs: Outputs::default(),
        };
        s.refresh_outputs();
        s
    }

    /// Validates the parameters and inputs and starts at `start_time` [s]. Until a revolution
    /// completes, the cycle averages are those of the steady cycle at the current inputs.
    pub fn new(
        parameters: Parameters,
        inputs: Inputs,
        start_time: f64,
    ) -> Result<Simulation, ModelError> {
        let finite = |name: &'static str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ParameterError {
                    name,
                    value: v,
                    allowed: "a finite value".into(),
                })
            }
        };
        finite("time", start_time)?;
        inputs.validate()?;
        let model = Model::new(parameters)?;
        let constants = model.cycle_constants(inputs)?;
        let (_, averages, _) = steady_cycle(&model, &constants);
        let n = constants.substeps;
        let state = State {
            parameters,
            inputs,
            time: start_time,
            theta: inputs.crank_angle,
            revolution: Energies::default(),
            // Starting on a revolution boundary, the first revolution is a whole one.
            revolution_complete_from_start: Grid::new(n)
                .index_of(inputs.crank_angle)
                .is_some_and(|k| k.rem_euclid(n as i64) == 0),
            averages,
            totals: EnergyTotals::default(),
            turned: 0.0,
            warned: BTreeSet::new(),
            pending_notices: Vec::new(),
        };
        let mut s = Simulation::assemble(state, model, constants);
        s.check_envelope();
        Ok(s)
    }

    /// The parameters.
    pub fn parameters(&self) -> &Parameters {
        &self.state.parameters
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The cycle constants at the inputs in force.
    pub fn constants(&self) -> &CycleConstants {
        &self.constants
    }

    /// The inputs in force.
    pub fn inputs(&self) -> &Inputs {
        &self.state.inputs
    }

    /// Sets the inputs for the next step; refused (and nothing changed) when invalid.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), ModelError> {
        inputs.validate()?;
        if inputs == self.state.inputs {
            return Ok(());
        }
        let integrated = self.state.parameters.crank_angle_source == CrankAngleSource::Integrated;
        if integrated && inputs.crank_angle.to_bits() != self.state.inputs.crank_angle.to_bits() {
            self.state.notice(Category::Input, "crank_angle_ignored", || {
                "the crank_angle input is ignored with crank_angle_source = integrated (the shaft turns with speed from the start angle); set crank_angle_source = input to drive it".into()
            });
        }
        if !inputs.same_operating_point(&self.state.inputs) {
            self.constants = self.model.cycle_constants(inputs)?;
            if inputs.speed * self.state.inputs.speed < 0.0 {
                // Reversed: the revolution under way is no revolution; the next starts at the
                // next boundary (at rest, `rest` does the same).
                self.state.revolution = Energies::default();
                self.state.revolution_complete_from_start = false;
            }
            self.state.inputs = inputs;
            self.check_envelope();
        }
        self.state.inputs = inputs;
        self.instant_theta = self.step_start_angle();
        self.instant = self.model.instant(&self.constants, self.instant_theta);
        self.refresh_outputs();
        Ok(())
    }

    fn step_start_angle(&self) -> f64 {
        match self.state.parameters.crank_angle_source {
            CrankAngleSource::Input => self.state.inputs.crank_angle,
            CrankAngleSource::Integrated => self.state.theta,
        }
    }

    /// The step's start angle on the unwrapped path: a driven angle that equals the reached one
    /// modulo 2π continues it (wrapped angle signals work); any other jump restarts the revolution
    /// under way and is warned about once.
    fn continue_angle(&mut self, driven: f64) -> f64 {
        let reached = self.state.theta;
        let offset = (driven - reached + PI).rem_euclid(2.0 * PI) - PI;
        let tolerance = 1e-6 * Grid::new(self.constants.substeps).substep;
        if offset.abs() <= tolerance {
            return reached + offset;
        }
        self.state.revolution = Energies::default();
        self.state.revolution_complete_from_start = false;
        self.state.notice(Category::Input, "crank_angle_jump", || format!(
            "the crank_angle input ({driven} rad) does not continue the shaft path ({reached} rad, modulo 2 pi): the revolution under way restarts; drive crank_angle as theta(t) or set crank_angle_source = integrated"
        ));
        driven
    }

    /// Grid segments a step of `h` \[s\] marches at the inputs in force: |ω| h over the substep
    /// (plus the partial segments at its ends), the work a [`Simulation::step`] does (about 55 ns
    /// each); infinite or NaN for an invalid `h`. A caller that bounds its work per call splits
    /// a step by it.
    pub fn substeps_in(&self, h: f64) -> f64 {
        let substep = Grid::new(self.constants.substeps).substep;
        (self.state.inputs.speed.abs() * h / substep).ceil() + 1.0
    }

    /// Advances by `h` \[s\] (> 0) with the inputs in force: forwards for a positive speed,
    /// backwards (the crank angle decreasing) for a negative one, at rest for 0. Refused, with
    /// nothing changed, for an invalid `h` or a step whose grid index would pass
    /// [`MAX_GRID_INDEX`].
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::Step(format!(
                "step size {h} s is invalid: allowed a finite value > 0"
            )));
        }
        let omega = self.state.inputs.speed;
        let grid = Grid::new(self.constants.substeps);
        let farthest = self.state.theta.abs().max(self.step_start_angle().abs()) + 2.0 * PI;
        if !grid.holds(farthest + (omega * h).abs()) {
            return Err(ModelError::Step(format!(
                "a step of {h} s at {omega} rad/s turns the shaft by {:e} rad, more than the crank-angle grid can index ({MAX_GRID_INDEX:e} substeps): take shorter steps",
                omega * h
            )));
        }
        let theta0 = self.continue_angle(self.step_start_angle());
        // The instant at the step start is usually the one the last step ended on.
        let start = if theta0.to_bits() == self.instant_theta.to_bits() {
            self.instant
        } else {
            self.model.instant(&self.constants, theta0)
        };
        if omega != 0.0 {
            self.turn(&start, theta0, theta0 + omega * h);
        } else {
            self.rest(&start, theta0, h);
        }
        self.state.time += h;
        self.refresh_outputs();
        Ok(())
    }

    /// The shaft turns from θ0 to θ1 (either direction). An angle reached outside
    /// [`CRANK_ANGLE_RANGE`] wraps by whole revolutions (the mechanism is 2π-periodic), so the
    /// angle keeps its precision and the grid index stays small however long the run.
    fn turn(&mut self, start: &Instant, theta0: f64, theta1: f64) {
        let state = &mut self.state;
        let (model, c) = (&self.model, &self.constants);
        let end = march(model, c, start, theta0, theta1, |e, boundary| {
            accumulate(&mut state.revolution, e);
            state.totals.input += e.input();
            state.totals.net_cooling += e.net_cooling();
            if boundary {
                state.close_revolution();
            }
        });
        let grid = Grid::new(c.substeps);
        let mut theta_end = grid
            .index_of(theta1)
            .map(|k| grid.angle(k))
            .unwrap_or(theta1);
        self.state.turned += theta_end - theta0;
        if theta_end.abs() > CRANK_ANGLE_RANGE.1 {
            theta_end = theta_end.rem_euclid(2.0 * PI);
        }
        self.state.theta = theta_end;
        self.instant = end;
        self.instant_theta = theta_end;
    }

    /// The shaft stands still for `h`: the constant (parasitic) rates, reported as the averages.
    fn rest(&mut self, start: &Instant, start_theta: f64, h: f64) {
        let mut e = Energies::default();
        e.add_trapezoid(start, start, h);
        let state = &mut self.state;
        state.totals.input += e.input();
        state.totals.net_cooling += e.net_cooling();
        state.averages = balance::averages(&e, &state.parameters, &state.inputs).0;
        state.revolution = Energies::default();
        state.revolution_complete_from_start = false;
        self.instant = *start;
        self.instant_theta = start_theta;
    }

    /// Current time [s].
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Crank angle reached [rad].
    pub fn crank_angle(&self) -> f64 {
        self.state.theta
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Notices raised since the last call, oldest first: a correlation's or the gas fits' range
    /// left, a regime entered (T_cold ≥ T_hot, reversed rotation), an input ignored. Each key is
    /// raised once per simulation; none of them is an error.
    pub fn take_notices(&mut self) -> Vec<Notice> {
        std::mem::take(&mut self.state.pending_notices)
    }

    /// The messages of [`Simulation::take_notices`].
    pub fn take_warnings(&mut self) -> Vec<String> {
        self.take_notices().into_iter().map(|n| n.message).collect()
    }

    fn check_envelope(&mut self) {
        for w in envelope::check(&self.model, &self.constants) {
            self.state.notice(w.category, w.key, || w.message);
        }
    }

    fn refresh_outputs(&mut self) {
        let i = &self.instant;
        self.outputs = Outputs {
            pressure: i.pressure,
            pressure_compression: i.pressure_compression,
            pressure_expansion: i.pressure_expansion,
            volume_compression: i.volumes.compression,
            volume_expansion: i.volumes.expansion,
            mass_flow_regenerator: i.flow_regenerator,
            heat_flow_expansion: i.heat_flow_expansion,
            heat_flow_compression: i.heat_flow_compression,
            shaft_torque: i.shaft_torque,
            loss: i.loss,
            cycle: self.state.averages,
            energy: self.state.totals,
            revolutions: self.state.turned / (2.0 * PI),
            gas_mass: self.constants.gas_mass,
        };
    }
}
