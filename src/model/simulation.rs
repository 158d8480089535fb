//! Time marching of the model for the FMU: the shaft turns along the actual crank-angle path of
//! each step, the instantaneous quantities are integrated on the crank-angle grid (trapezoids
//! between grid points and the step ends), and each revolution is closed into cycle averages.
//!
//! The library's cycle totals ([`steady_cycle`]) come out of the same integration, so at constant
//! inputs the FMU's averages equal them to round-off.

use super::balance::{self, Balance, Energies};
use super::cycle::{CycleConstants, Instant, Model};
use super::envelope;
use super::outputs::{CycleAverages, EnergyTotals, Outputs};
use super::params::{CrankAngleSource, Inputs, ParameterError, Parameters};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::f64::consts::PI;
use std::fmt;

/// Why the model refused.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// An invalid parameter or input.
    Parameter(ParameterError),
    /// A step that cannot be taken.
    Step(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Parameter(e) => e.fmt(f),
            ModelError::Step(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for ModelError {}

impl From<ParameterError> for ModelError {
    fn from(e: ParameterError) -> Self {
        ModelError::Parameter(e)
    }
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

    fn angle(&self, k: i64) -> f64 {
        k as f64 * self.substep
    }
}

/// Integrates from `theta0` to `theta1` (> theta0) at speed `omega` > 0, calling `node` with each
/// segment's energies and whether the segment ends on a revolution boundary (a grid point whose
/// index is a multiple of the substeps). Returns the final instant.
///
/// The hot path of the FMU: the grid points in between are evaluated as their integrands only
/// ([`Model::rates`]), the final point as a whole [`Instant`] for the outputs; each segment is one
/// [`Energies::trapezoid`], and the boundary test follows the grid index without a division.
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
    let first = match grid.index_of(theta0) {
        Some(k) => k + 1,
        None => (theta0 / grid.substep).ceil() as i64,
    };
    let end = grid.index_of(theta1);
    let last = end
        .map(|k| k - 1)
        .unwrap_or((theta1 / grid.substep).floor() as i64);
    let segment = Energies::trapezoid;
    let mut a = start.rates();
    let mut theta_a = theta0;
    // k.rem_euclid(n) of the grid index k, stepped along with k.
    let mut phase = first.rem_euclid(n);
    for k in first..=last {
        let theta_b = grid.angle(k);
        let b = model.rates(c, theta_b);
        node(&segment(&a, &b, (theta_b - theta_a) / omega), phase == 0);
        phase += 1;
        if phase == n {
            phase = 0;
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
    if c.operating_point.speed > 0.0 {
        let start = model.instant(c, 0.0);
        march(model, c, &start, 0.0, 2.0 * PI, |e, _| {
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
    pending_warnings: Vec<String>,
    /// The key of each pending warning, in the same order (filled by `first_warning`). Not
    /// serialized: a state is saved between calls, when nothing is pending.
    #[serde(skip)]
    pending_keys: Vec<String>,
}

impl State {
    /// Records the warning `key` as raised; true the first time. No allocation once raised (the
    /// check comes every step a driven crank angle or an operating point outside a range does).
    fn first_warning(&mut self, key: &str) -> bool {
        let first = !self.warned.contains(key) && self.warned.insert(key.to_string());
        if first {
            self.pending_keys.push(key.to_string());
        }
        first
    }

    /// At a revolution boundary: the averages of the revolution just closed (when it began at a
    /// boundary), and a new revolution. Once a revolution, kept out of the marching loop.
    #[cold]
    #[inline(never)]
    fn close_revolution(&mut self) {
        if self.revolution_complete_from_start {
            let op = self.inputs.operating_point();
            self.averages = balance::averages(&self.revolution, &self.parameters, &op).0;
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
        let constants = model.cycle_constants(state.inputs.operating_point())?;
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
        finite("crank_angle", inputs.crank_angle)?;
        let model = Model::new(parameters)?;
        let constants = model.cycle_constants(inputs.operating_point())?;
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
            pending_warnings: Vec::new(),
            pending_keys: Vec::new(),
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
        if !inputs.crank_angle.is_finite() {
            return Err(ModelError::Parameter(ParameterError {
                name: "crank_angle",
                value: inputs.crank_angle,
                allowed: "a finite value".into(),
            }));
        }
        if inputs == self.state.inputs {
            return Ok(());
        }
        let integrated = self.state.parameters.crank_angle_source == CrankAngleSource::Integrated;
        if integrated
            && inputs.crank_angle.to_bits() != self.state.inputs.crank_angle.to_bits()
            && self.state.first_warning("crank_angle_ignored")
        {
            self.state.pending_warnings.push(
                "the crank_angle input is ignored with crank_angle_source = integrated (the shaft turns with speed from the start angle); set crank_angle_source = input to drive it".into(),
            );
        }
        let op = inputs.operating_point();
        if op != self.state.inputs.operating_point() {
            self.constants = self.model.cycle_constants(op)?;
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
        if self.state.first_warning("crank_angle_jump") {
            self.state.pending_warnings.push(format!(
                "the crank_angle input ({driven} rad) does not continue the shaft path ({reached} rad, modulo 2 pi): the revolution under way restarts; drive crank_angle as theta(t) or set crank_angle_source = integrated"
            ));
        }
        driven
    }

    /// Advances by `h` [s] (> 0) with the inputs in force.
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::Step(format!(
                "step size {h} s is invalid: allowed a finite value > 0"
            )));
        }
        let theta0 = self.continue_angle(self.step_start_angle());
        let omega = self.state.inputs.speed;
        // The instant at the step start is usually the one the last step ended on.
        let start = if theta0.to_bits() == self.instant_theta.to_bits() {
            self.instant
        } else {
            self.model.instant(&self.constants, theta0)
        };
        if omega > 0.0 {
            self.turn(&start, theta0, theta0 + omega * h);
        } else {
            self.rest(&start, theta0, h);
        }
        self.state.time += h;
        self.refresh_outputs();
        Ok(())
    }

    /// The shaft turns from θ0 to θ1.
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
        let theta_end = grid
            .index_of(theta1)
            .map(|k| grid.angle(k))
            .unwrap_or(theta1);
        self.state.turned += theta_end - theta0;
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
        state.averages =
            balance::averages(&e, &state.parameters, &state.inputs.operating_point()).0;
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

    /// Warnings raised since the last call (an operating point outside a correlation's range);
    /// each reason is raised once per simulation.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.state.pending_warnings)
    }

    fn check_envelope(&mut self) {
        for w in envelope::check(&self.model, &self.constants) {
            if self.state.first_warning(w.key) {
                self.state.pending_warnings.push(w.message);
            }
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

/// Additions for callers that bound and check the work (the FMU layer).
impl Simulation {
    /// The warnings raised since the last call, each with its key (what is out of range, or
    /// `crank_angle_ignored`, `crank_angle_jump`); each key is raised once per simulation. A
    /// warning without a recorded key (a restored state) has the key `""`.
    pub fn take_notices(&mut self) -> Vec<(String, String)> {
        let messages = std::mem::take(&mut self.state.pending_warnings);
        let mut keys = std::mem::take(&mut self.state.pending_keys).into_iter();
        messages
            .into_iter()
            .map(|m| (keys.next().unwrap_or_default(), m))
            .collect()
    }

    /// Whether warnings are waiting to be taken.
    pub fn has_pending_notices(&self) -> bool {
        !self.state.pending_warnings.is_empty()
    }

    /// The keys of the warnings raised so far.
    pub fn raised_notices(&self) -> impl Iterator<Item = &str> {
        self.state.warned.iter().map(String::as_str)
    }

    /// The crank-angle substep \[rad\] of the integration grid.
    pub fn substep_angle(&self) -> f64 {
        2.0 * PI / self.constants.substeps as f64
    }

    /// How many grid points a step of `h` \[s\] evaluates at the speed in force (an upper bound,
    /// in floating point so that it cannot overflow; 1, the end point, at rest).
    pub fn substeps_in(&self, h: f64) -> f64 {
        (self.state.inputs.speed.abs() * h / self.substep_angle()).ceil() + 1.0
    }

    /// The longest step \[s\] that crosses at most `n` grid substeps at the speed in force
    /// (infinite at rest).
    pub fn step_for_substeps(&self, n: f64) -> f64 {
        (n - 1.0).max(0.0) * self.substep_angle() / self.state.inputs.speed.abs()
    }

    /// Checks that the simulation's own numbers are finite and consistent: time, shaft angle and
    /// angle turned, the revolution under way, averages, totals and outputs. For restored states.
    pub fn check_numbers(&self) -> Result<(), String> {
        let s = &self.state;
        let r = &s.revolution;
        let scalars = [
            ("time", s.time),
            ("crank angle reached", s.theta),
            ("angle turned", s.turned),
            ("revolution duration", r.duration),
            ("revolution indicated work", r.indicated_work),
            ("revolution expansion heat", r.expansion_heat),
            ("revolution compression heat", r.compression_heat),
            ("revolution pressure time", r.pressure_time),
        ];
        if let Some((name, v)) = scalars.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!("{name} = {v} is not finite"));
        }
        if !r.loss.all_finite() {
            return Err("the losses of the revolution under way are not finite".into());
        }
        if r.duration < 0.0 {
            return Err(format!("revolution duration = {} is negative", r.duration));
        }
        if !s.averages.all_finite() {
            return Err("the cycle averages are not finite".into());
        }
        if !(s.totals.input.is_finite() && s.totals.net_cooling.is_finite()) {
            return Err("the energy totals are not finite".into());
        }
        if !self.outputs.all_finite() {
            return Err("the outputs at the restored angle are not finite".into());
        }
        Ok(())
    }
}
