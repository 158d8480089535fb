//! Time marching of the model for the FMU: the shaft turns along the actual crank-angle path of
//! each step, the instantaneous quantities are integrated on the crank-angle grid (trapezoids
//! between grid points and the step ends), and each revolution is closed into cycle averages.
//!
//! The library's cycle totals ([`steady_cycle`]) come out of the same integration, so at constant
//! inputs the FMU's averages equal them to round-off.

use super::balance::{self, Energies};
use super::cycle::pv_loop::{PvLoop, PV_LOOP_POINTS};
use super::cycle::{CycleConstants, Instant, Model};
use super::envelope::{self, Notice, NoticeKind};
use super::outputs::{CycleAverages, EnergyTotals, Outputs};
use super::params::{CrankAngleSource, Inputs, ParameterError, Parameters, TimeResolution};
use march::{accumulate, instant_at, march, CompensatedSum, Grid, RevolutionIntegral};
use pv_record::{backwards, sample_of, segment_of, PvRecord, Segment};
use serde::{Deserialize, Serialize};
use shaft::Turned;
use std::collections::BTreeSet;
use std::f64::consts::PI;

mod bound;
mod checks;
mod cold_head;
mod controlled;
pub mod electrical;
mod march;
mod pv_record;
mod revolution;
mod shaft;
mod span;
mod work;

pub use march::steady_cycle;
pub use shaft::{ShaftPosition, MAX_GRID_INDEX};
pub use work::{Work, WorkBound};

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

/// The state that a simulation is: everything else is derived from it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    parameters: Parameters,
    inputs: Inputs,
    time: f64,
    /// Shaft position reached.
    shaft: ShaftPosition,
    /// Energies of the revolution under way.
    revolution: Energies,
    averages: CycleAverages,
    /// Running totals and their compensations (the round-off a compensated sum carries).
    totals: EnergyTotals,
    totals_compensation: EnergyTotals,
    /// Substeps turned since the start.
    turned: Turned,
    /// The notices raised so far (each is raised once).
    warned: BTreeSet<NoticeKind>,
    pending_notices: Vec<Notice>,
    /// Which inputs were in force along the revolution shown by the pV outputs and along the
    /// one under way, if that began at a boundary (then it is a whole one when it closes).
    pv: PvRecord,
    /// The electrical drive's totals and state (zeros without a drive).
    drive: electrical::DriveState,
    /// The regulating modes' controller (its speed is the speed input in `speed` mode).
    control: crate::model::control::Controller,
    /// The lumped cold head (its energy and totals; unused with an input temperature).
    cold_head: cold_head::NodeState,
}

impl State {
    /// Adds the energies `input` and `net_cooling` \[J\] to the running totals, compensated.
    #[inline(always)]
    fn add_totals(&mut self, input: f64, net_cooling: f64) {
        let mut i = self.input_total();
        let mut q = self.net_cooling_total();
        i.add(input);
        q.add(net_cooling);
        self.set_totals(i, q);
    }

    /// The running totals shown: the shaft's work, the heat rejected as input + net cooling,
    /// the drive's.
    fn energy_totals(&self) -> EnergyTotals {
        let input = self.input_total().value();
        let net_cooling = self.net_cooling_total().value();
        let drive = self.drive.totals();
        EnergyTotals {
            input,
            net_cooling,
            heat_rejected: input + net_cooling,
            heat_load: self.cold_head.heat_load(),
            parasitic: self.cold_head.parasitic(),
            bus: drive.bus,
            motor_heat: drive.motor_heat,
            electronics_heat: drive.electronics_heat,
        }
    }

    fn input_total(&self) -> CompensatedSum {
        CompensatedSum {
            sum: self.totals.input,
            compensation: self.totals_compensation.input,
        }
    }

    fn net_cooling_total(&self) -> CompensatedSum {
        CompensatedSum {
            sum: self.totals.net_cooling,
            compensation: self.totals_compensation.net_cooling,
        }
    }

    fn set_totals(&mut self, input: CompensatedSum, net_cooling: CompensatedSum) {
        self.totals = EnergyTotals {
            input: input.sum,
            net_cooling: net_cooling.sum,
            ..EnergyTotals::default()
        };
        self.totals_compensation = EnergyTotals {
            input: input.compensation,
            net_cooling: net_cooling.compensation,
            ..EnergyTotals::default()
        };
    }

    /// Queues a notice the first time its kind is raised. No allocation once raised (the check
    /// comes every step a driven crank angle or an operating point outside a range does).
    fn notice(&mut self, kind: NoticeKind, message: impl FnOnce() -> String) {
        if self.warned.insert(kind) {
            self.pending_notices.push(Notice {
                kind,
                message: message(),
            });
        }
    }

    /// At a revolution boundary: the averages of the revolution just closed (when it began at a
    /// boundary), and a new revolution. Once a revolution, kept out of the marching loop.
    #[cold]
    #[inline(never)]
    fn close_revolution(&mut self) {
        if self.pv.under_way_from_boundary() {
            self.averages = balance::averages(&self.revolution, &self.parameters, &self.inputs).0;
            self.drive_means();
        }
        self.pv.close(self.inputs);
        self.revolution = Energies::default();
        self.drive.revolution = Default::default();
    }

    /// The revolution under way is no revolution (a crank-angle jump, a reversal, a rest): the
    /// next begins at the next boundary.
    fn restart_revolution(&mut self) {
        self.revolution = Energies::default();
        self.drive.revolution = Default::default();
        self.pv.restart();
    }
}

/// A running simulation.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(into = "State", try_from = "State")]
pub struct Simulation {
    state: State,
    model: Model,
    constants: CycleConstants,
    /// The instant at `instant_at` for `constants`: what the outputs show.
    instant: Instant,
    instant_at: ShaftPosition,
    outputs: Outputs,
    /// One revolution's integrals at `constants` (derived, rebuilt when first needed).
    revolution_cache: Option<RevolutionIntegral>,
    /// Whether whole revolutions come from the cache (off only to verify it against the march).
    use_revolution_cache: bool,
    /// The pV loop of the revolution shown, with the segments it was evaluated for (derived).
    pv_loop: Option<(Vec<Segment>, PvLoop)>,
    /// The drive at the operating point in force (derived; `electrical`).
    drive_table: Option<electrical::DriveTable>,
    /// What the regulating modes reuse between control instants (derived; `controlled`).
    regulation: controlled::Regulation,
    /// The grid's integrands and their running sums at `constants` (derived; `span`).
    span_table: Option<span::SpanTable>,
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
        state.pv.check().map_err(ModelError::Step)?;
        Ok(Simulation::assemble(state, model, constants))
    }
}

impl Simulation {
    /// A simulation of a state with its model and cycle constants already built.
    fn assemble(state: State, model: Model, constants: CycleConstants) -> Simulation {
        let instant = instant_at(&model, &constants, state.shaft);
        let mut s = Simulation {
            instant_at: state.shaft,
            state,
            model,
            constants,
            instant,
            outputs: Outputs::default(),
            revolution_cache: None,
            use_revolution_cache: true,
            pv_loop: None,
            drive_table: None,
            regulation: Default::default(),
            span_table: None,
        };
        s.refresh_outputs();
        s
    }

    /// Validates the parameters and inputs and starts at `start_time` \[s\]. Until a revolution
    /// completes, the cycle averages are those of the steady cycle at the current inputs.
    pub fn new(
        parameters: Parameters,
        inputs: Inputs,
        start_time: f64,
    ) -> Result<Simulation, ModelError> {
        Simulation::new_turned(parameters, inputs, start_time, 0)
    }

    /// As [`Simulation::new`], with the shaft starting `revolutions` whole revolutions beyond the
    /// `crank_angle` input: at θ = 2π `revolutions` + `crank_angle`, which may lie far beyond
    /// the input's declared range (the position is exact however far: a run started whole
    /// revolutions away gives the same outputs bit for bit).
    pub fn new_turned(
        parameters: Parameters,
        inputs: Inputs,
        start_time: f64,
        revolutions: i64,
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
        let given = inputs;
        let mut inputs = inputs;
        inputs.T_cold = cold_head::NodeState::start_temperature(&parameters, &given);
        inputs.validate()?;
        let model = Model::new(parameters)?;
        let constants = model.cycle_constants(inputs)?;
        let (_, averages, _) = steady_cycle(&model, &constants);
        let n = constants.substeps;
        let shaft = ShaftPosition::of_angle(inputs.crank_angle, n)
            .and_then(|p| p.plus_revolutions(revolutions, n))
            .ok_or_else(|| {
                ModelError::Step(format!(
                    "a start {revolutions} revolutions beyond {} rad passes the {MAX_GRID_INDEX:e} substeps a shaft position holds",
                    inputs.crank_angle
                ))
            })?;
        // Starting on a revolution boundary, the first revolution is a whole one.
        let on_boundary = shaft.on_boundary(n);
        let state = State {
            parameters,
            inputs,
            time: start_time,
            shaft,
            revolution: Energies::default(),
            averages,
            totals: EnergyTotals::default(),
            totals_compensation: EnergyTotals::default(),
            turned: Turned::default(),
            warned: BTreeSet::new(),
            pending_notices: Vec::new(),
            pv: PvRecord::new(inputs, on_boundary),
            drive: electrical::DriveState::new(&parameters.drive, inputs.T_hot),
            control: crate::model::control::Controller::new(
                &parameters.control,
                inputs.speed,
                cold_head::NodeState::start_temperature(&parameters, &inputs),
                start_time,
            ),
            cold_head: cold_head::NodeState::new(&parameters, &given),
        };
        let mut s = Simulation::assemble(state, model, constants);
        s.start_drive();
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

    /// Sets the next step's inputs (those in force at once); invalid ones refused, nothing changed.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), ModelError> {
        if inputs == self.state.inputs {
            return Ok(());
        }
        inputs.validate()?;
        // Everything that can fail comes before the first change.
        let constants = if inputs.same_operating_point(&self.state.inputs) {
            None
        } else {
            Some(self.constants_for(&inputs)?)
        };
        let integrated = self.state.parameters.crank_angle_source == CrankAngleSource::Integrated;
        if integrated && inputs.crank_angle.to_bits() != self.state.inputs.crank_angle.to_bits() {
            self.state.notice(NoticeKind::CrankAngleIgnored, || {
                "the crank_angle input is ignored with crank_angle_source = integrated (the shaft turns with speed from the start angle); set crank_angle_source = input to drive it".into()
            });
        }
        if let Some((constants, sums)) = constants {
            self.constants = constants;
            // Constants that needed the grid sums (efficiency friction) bring the revolution.
            self.revolution_cache = sums
                .filter(|_| inputs.speed != 0.0)
                .map(|s| RevolutionIntegral::from_rate_sums(&constants, &s));
            self.state.inputs = inputs;
            self.check_envelope();
        }
        self.state.inputs = inputs;
        self.instant_at = self.step_start().0;
        self.instant = instant_at(&self.model, &self.constants, self.instant_at);
        self.refresh_outputs();
        Ok(())
    }

    /// Sets `inputs` and advances by `h` \[s\], or refuses with nothing changed: the inputs and
    /// the step are both checked before either takes effect (what an FMU's step needs, so that a
    /// refused step leaves no trace).
    pub fn advance(&mut self, inputs: Inputs, h: f64) -> Result<(), ModelError> {
        if self.on_grid() {
            return self.advance_on_grid(inputs, h, WorkBound::NONE).map(|_| ());
        }
        inputs.validate()?;
        let (start, _) = self.start_for(&inputs);
        self.check_step(start, inputs.speed, h)?;
        self.set_inputs(inputs)?;
        self.step(h)
    }

    /// Whether a step of `h` \[s\] at `omega` \[rad/s\] from `start` can be taken: `h` finite
    /// and positive, and the step's end a shaft position (within [`MAX_GRID_INDEX`]); returns
    /// that end.
    fn check_step(
        &self,
        start: ShaftPosition,
        omega: f64,
        h: f64,
    ) -> Result<ShaftPosition, ModelError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::Step(format!(
                "step size {h} s is invalid: allowed a finite value > 0"
            )));
        }
        let turning = Grid::new(self.constants.substeps).substeps(omega * h);
        start.advanced(turning).ok_or_else(|| {
            ModelError::Step(format!(
                "a step of {h} s at {omega} rad/s turns the shaft by {:e} rad, beyond the {MAX_GRID_INDEX:e} substeps a shaft position holds: take shorter steps",
                omega * h
            ))
        })
    }

    /// Where the next step starts, and whether that continues the shaft path.
    fn step_start(&self) -> (ShaftPosition, bool) {
        self.start_for(&self.state.inputs)
    }

    /// Where a step with `inputs` starts: the position reached, or with a driven crank angle
    /// that angle; a driven angle that equals the reached one modulo 2π continues the path
    /// (wrapped angle signals work), true in the second place. An angle beyond what a position
    /// holds (refused by the input's range before) stays at the reached position.
    fn start_for(&self, inputs: &Inputs) -> (ShaftPosition, bool) {
        let reached = self.state.shaft;
        if self.state.parameters.crank_angle_source == CrankAngleSource::Integrated {
            return (reached, true);
        }
        let n = self.constants.substeps;
        let driven = inputs.crank_angle;
        let Some(at) = ShaftPosition::of_angle(driven, n) else {
            return (reached, true);
        };
        let offset = (at.angle_in_revolution(n) - reached.angle_in_revolution(n) + PI)
            .rem_euclid(2.0 * PI)
            - PI;
        // A driven angle within its own round-off (or 1e-6 substep) of the path continues it.
        let tolerance = (1e-6 * Grid::new(n).substep).max(4.0 * f64::EPSILON * driven.abs());
        if offset.abs() <= tolerance {
            (reached, true)
        } else {
            (at, false)
        }
    }

    /// The step's start position: a driven angle that does not continue the shaft path restarts
    /// the revolution under way and is warned about once.
    fn continue_angle(&mut self) -> ShaftPosition {
        let (start, continues) = self.step_start();
        if continues {
            return start;
        }
        self.state.restart_revolution();
        let (driven, reached) = (
            self.state.inputs.crank_angle,
            self.state.shaft.angle(self.constants.substeps),
        );
        self.state.notice(NoticeKind::CrankAngleJump, || format!(
            "the crank_angle input ({driven} rad) does not continue the shaft path ({reached} rad, modulo 2 pi): the revolution under way restarts; drive crank_angle as theta(t) or set crank_angle_source = integrated"
        ));
        start
    }

    /// Whether whole revolutions at constant inputs come from one cached revolution (the
    /// default) or are marched one substep at a time: the same results to round-off
    /// (1e-12 relative, tested); off only to verify the cache and to benchmark the march.
    pub fn set_revolution_cache(&mut self, on: bool) {
        self.use_revolution_cache = on;
    }

    /// Advances by `h` \[s\] (> 0) with the inputs in force: forwards for a positive speed,
    /// backwards (the crank angle decreasing) for a negative one, at rest for 0. Refused, with
    /// nothing changed, for an invalid `h` or a step whose end would pass [`MAX_GRID_INDEX`].
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        let omega = self.state.inputs.speed;
        let to = self.check_step(self.step_start().0, omega, h)?;
        let averaged = self.state.parameters.time_resolution == TimeResolution::CycleAverage;
        let drive_before = self.state.drive.totals();
        let from = self.continue_angle();
        // The instant at the step start is usually the one the last step ended on.
        let start = if from == self.instant_at {
            self.instant
        } else {
            instant_at(&self.model, &self.constants, from)
        };
        if averaged {
            self.average_step(from, to, h);
        } else if omega != 0.0 {
            self.turn(&start, from, to);
        } else {
            self.rest(&start, from, h);
        }
        self.state.time += h;
        // The node's own temperature: a kept operating point may hold one a few ulps away.
        let sensed = self.held_cold_temperature(&self.state.inputs);
        self.state
            .control
            .sense(&self.state.parameters.control, sensed, h);
        self.after_drive_step(&drive_before, h);
        self.refresh_outputs();
        Ok(())
    }

    /// Marches from `from` to `to` with the inputs in force, into the revolution and the
    /// totals (the drive's too, at each segment's ends); returns the instant at `to`.
    fn march_span(&mut self, start: &Instant, from: ShaftPosition, to: ShaftPosition) -> Instant {
        self.ensure_drive_table();
        let drive = self.state.parameters.drive;
        let table = self.drive_table.as_ref();
        let mut drive_at = table.map(|t| t.point(&drive, start.shaft_torque));
        let state = &mut self.state;
        march(
            &self.model,
            &self.constants,
            start,
            from,
            to,
            |e, end, boundary| {
                accumulate(&mut state.revolution, e);
                // The shaft's work: the cycle's and the buffer's (0 over a revolution).
                state.add_totals(e.input() + e.buffer_work, e.net_cooling());
                if let (Some(t), Some(a)) = (table, drive_at.as_mut()) {
                    let b = t.point(&drive, end.shaft_torque);
                    state.drive.add_segment(a, &b, e.duration);
                    *a = b;
                }
                if boundary {
                    state.close_revolution();
                }
            },
        )
    }

    /// The shaft has reached `to` from `from` (the instant there is `end`).
    fn reach(&mut self, from: ShaftPosition, to: ShaftPosition, end: Instant) {
        self.state.turned.add(from, to);
        self.state.shaft = to;
        self.instant = end;
        self.instant_at = to;
    }

    /// The constant (parasitic) rates at rest over `h` \[s\], as energies.
    fn rest_energies(start: &Instant, h: f64) -> Energies {
        let mut e = Energies::default();
        e.add_trapezoid(start, start, h);
        e
    }

    /// The shaft stands still for `h`: the constant (parasitic) rates, reported as the averages.
    fn rest(&mut self, start: &Instant, at: ShaftPosition, h: f64) {
        let e = Self::rest_energies(start, h);
        let held = self.drive_at_rest(start.shaft_torque, h);
        let state = &mut self.state;
        state.add_totals(e.input(), e.net_cooling());
        state.averages = balance::averages(&e, &state.parameters, &state.inputs).0;
        if let Some(d) = held {
            state.drive.add_span(&d);
            state.drive.revolution = d;
            state.drive_means();
        }
        state.restart_revolution();
        self.state.shaft = at;
        self.instant = *start;
        self.instant_at = at;
    }

    /// The pV loop of the last completed revolution on [`PV_LOOP_POINTS`] crank angles
    /// θ_k = k·2π/360 (increasing whatever the rotation): each p(θ_k) at the inputs in force as
    /// the shaft left θ_k, V_c and V_e from the mechanism. Before the first completed revolution,
    /// the steady revolution at the start inputs; in `cycle_average` mode, the steady revolution
    /// at the inputs in force; at rest, the last revolution turned. The revolution the cycle
    /// averages come from. Evaluated when first read after it changes (a few µs per operating
    /// point it ran at); refused only when a recorded operating point no longer has valid
    /// cycle constants (a restored state).
    pub fn pv_loop(&mut self) -> Result<&PvLoop, ModelError> {
        let cached = match self.pv_loop.take() {
            Some(c) if c.0 == self.state.pv.shown() => c,
            _ => (self.state.pv.shown().to_vec(), self.evaluate_pv_loop()?),
        };
        Ok(&self.pv_loop.insert(cached).1)
    }

    /// The pV loop of the revolution shown: the cycle constants of each segment, once.
    fn evaluate_pv_loop(&self) -> Result<PvLoop, ModelError> {
        let shown = self.state.pv.shown();
        let constants = shown
            .iter()
            .map(|s| {
                if s.inputs.same_operating_point(&self.state.inputs) {
                    Ok(self.constants)
                } else {
                    self.model.cycle_constants(s.inputs)
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        let forwards = !backwards(shown);
        Ok(self.model.pv_loop_with(PV_LOOP_POINTS, |k| {
            &constants[segment_of(shown, sample_of(k, forwards))]
        }))
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Crank angle reached, unwrapped \[rad\]: as a double, precise to its own magnitude
    /// (ε |θ|); the position it is rounded from ([`Simulation::shaft`]) is exact.
    pub fn crank_angle(&self) -> f64 {
        self.state.shaft.angle(self.constants.substeps)
    }

    /// Shaft position reached on the crank-angle grid.
    pub fn shaft(&self) -> ShaftPosition {
        self.state.shaft
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Notices raised since the last call, oldest first: a correlation's or the gas fits' range
    /// left, a regime entered (T_cold ≥ T_hot, reversed rotation), an input ignored. Each kind is
    /// raised once per simulation; none of them is an error.
    pub fn take_notices(&mut self) -> Vec<Notice> {
        std::mem::take(&mut self.state.pending_notices)
    }

    /// The messages of [`Simulation::take_notices`].
    pub fn take_warnings(&mut self) -> Vec<String> {
        self.take_notices().into_iter().map(|n| n.message).collect()
    }

    fn check_envelope(&mut self) {
        for n in envelope::check(&self.model, &self.constants) {
            self.state.notice(n.kind, || n.message);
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
            energy: self.state.energy_totals(),
            drive: Default::default(),
            speed_command: self.state.inputs.speed,
            control: crate::model::outputs::ControlOutputs {
                saturated: self.state.control.saturated(),
                limit: self.state.control.limit,
                sensor_temperature: self.state.control.sensor,
            },
            revolutions: self.state.turned.revolutions(self.constants.substeps),
            gas_mass: self.constants.gas_mass,
            cold_head: crate::model::outputs::ColdHeadOutputs {
                temperature: self.cold_head_temperature(),
            },
        };
        self.apply_drive();
    }
}

#[cfg(test)]
mod tests;
