//! The drive's output quantities, apart from the model so that `outputs` can hold them.

use serde::{Deserialize, Serialize};

/// The drive's instantaneous outputs (FMU outputs `drive.*`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DriveOutputs {
    /// Motor current i \[A\].
    pub current: f64,
    /// Motor terminal voltage v \[V\].
    pub voltage: f64,
    /// Power drawn from the bus \[W\] (negative: returned to it).
    pub bus_power: f64,
    /// The drive's loss rates \[W\].
    pub loss: DriveLosses,
}

/// The drive's losses \[W\], each dissipated as heat where it arises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DriveLosses {
    /// Copper (Joule) loss of the winding R i² \[W\] (in the motor).
    pub copper: f64,
    /// Core and windage loss T_core ω \[W\] (in the motor).
    pub core: f64,
    /// Converter loss a + b|i| + c i², plus any regenerated power burned \[W\] (in the
    /// electronics).
    pub electronics: f64,
}

impl DriveLosses {
    /// Whether every loss is finite.
    pub fn all_finite(&self) -> bool {
        [self.copper, self.core, self.electronics]
            .iter()
            .all(|x| x.is_finite())
    }

    /// The sum of the three \[W\].
    pub fn total(&self) -> f64 {
        self.copper + self.core + self.electronics
    }
}
