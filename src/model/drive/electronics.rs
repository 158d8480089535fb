//! The drive electronics (the inverter that commutates the BLDC motor, with its housekeeping),
//! seen from the bus: its loss in the usual standby, proportional and resistive form, in the
//! motor (phase) current as the converter carries it:
//!
//! P_el = a + b |i| + c i²
//!
//! - a \[W\]: standby (controller, gate drivers, housekeeping), drawn whether or not the motor
//!   turns;
//! - b \[W/A\]: losses proportional to the current (switching losses at a fixed bus voltage, the
//!   forward drop of diodes and body diodes, b ≈ V_drop + V_bus (t_on + t_off) f_sw / 2);
//! - c \[W/A² = Ω\]: resistive losses (transistors' on-resistance, shunts, traces, filter
//!   inductors).
//!
//! In the current rather than the power because that is what the semiconductors see: a motor
//! that holds a torque at rest draws current, and loses in its switches, with no power out.
//! Regenerated power (the motor generating over the part of a revolution where the gas drives the
//! shaft) is either returned to the bus or burned in the electronics' brake resistor
//! ([`braking_loss`]).

/// Converter loss a + b |i| + c i² \[W\] at the motor current `current` \[A\].
pub fn converter_loss(standby: f64, proportional: f64, resistive: f64, current: f64) -> f64 {
    standby + proportional * current.abs() + resistive * current * current
}

/// Power dissipated in the brake resistor when the converter does not return regenerated power:
/// max(−P_motor, 0) \[W\] for the motor's electrical input `motor_power` \[W\] (negative when
/// generating). The bus then supplies max(P_motor, 0).
pub fn braking_loss(motor_power: f64) -> f64 {
    (-motor_power).max(0.0)
}
