//! Where the shaft stands: an integer grid index and the fraction of a substep beyond it.
//!
//! The crank-angle grid has n points a revolution, one substep 2π/n apart. A position is the
//! grid index k at or behind the shaft (an `i64`: whole revolutions k div n, the grid point
//! k mod n within the revolution) and the fraction f of a substep past it (0 ≤ f < 1, exactly
//! 0 on a grid point). Grid points and revolution boundaries are integer facts, and everything
//! the model evaluates (the angle within the revolution) depends on k mod n and f only, so a
//! run far from 0 is bit for bit the run near 0: no tolerance depends on how far the shaft has
//! turned. Only a step's own turning ω h (in substeps) is rounded, and an end within the
//! round-off of that one number of a grid point is that grid point.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A step end within this many substeps of a grid point is that grid point (ω h computed in
/// floating point lands on the grid up to its round-off), unless the step's own turning is so
/// long that its round-off is larger: then [`END_SNAP_ULPS`] of it.
const SNAP: f64 = 1e-9;
/// The snap of a long step, in units of the round-off (ε |t|) of its end `t` in substeps.
const END_SNAP_ULPS: f64 = 16.0;

/// The largest |grid index| a position may reach: 2⁶² (4.6e18 substeps: 1.3e16 revolutions at
/// 360 substeps a revolution, 2.5 million years at the top speed of 1000 rad/s; 900 years with
/// the most substeps, 10⁶), far from `i64`'s limits so that no arithmetic on an index overflows.
/// A step that would pass it is refused.
pub const MAX_GRID_INDEX: f64 = 4_611_686_018_427_387_904.0;

/// A shaft position on the grid of `n` points a revolution (`n` is the simulation's, fixed).
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd, Serialize, Deserialize)]
pub struct ShaftPosition {
    /// The grid index at or behind the shaft (forwards), in substeps from θ = 0.
    pub index: i64,
    /// The fraction of a substep past `index`: 0 ≤ fraction < 1, 0 on a grid point.
    pub fraction: f64,
}

impl ShaftPosition {
    /// Grid point `k`.
    pub fn grid(k: i64) -> ShaftPosition {
        ShaftPosition {
            index: k,
            fraction: 0.0,
        }
    }

    /// `revolutions` whole revolutions of `n` substeps further on (None if it passes
    /// [`MAX_GRID_INDEX`]).
    pub fn plus_revolutions(self, revolutions: i64, n: usize) -> Option<ShaftPosition> {
        let index = revolutions
            .checked_mul(n as i64)
            .and_then(|k| k.checked_add(self.index))
            .filter(|k| (*k as f64).abs() <= MAX_GRID_INDEX)?;
        Some(ShaftPosition { index, ..self })
    }

    /// Whether the shaft is on a grid point.
    pub fn on_grid(self) -> bool {
        self.fraction == 0.0
    }

    /// The grid point within the revolution, 0 ≤ it < `n`.
    pub fn phase(self, n: usize) -> usize {
        self.index.rem_euclid(n as i64) as usize
    }

    /// Whether the shaft is on a revolution boundary (θ = 2πm).
    pub fn on_boundary(self, n: usize) -> bool {
        self.on_grid() && self.phase(n) == 0
    }

    /// Whole revolutions at or behind the shaft (θ div 2π).
    pub fn revolution(self, n: usize) -> i64 {
        self.index.div_euclid(n as i64)
    }

    /// The angle within the revolution \[rad\], 0 ≤ it < 2π: what the model evaluates.
    pub fn angle_in_revolution(self, n: usize) -> f64 {
        let substep = 2.0 * PI / n as f64;
        let p = self.phase(n) as f64;
        if self.on_grid() {
            p * substep
        } else {
            (p + self.fraction) * substep
        }
    }

    /// The unwrapped angle θ \[rad\], rounded once to a double: its precision is that of its
    /// magnitude (ε |θ|, 2e-7 rad at 1e9 rad), whereas the position itself is exact.
    pub fn angle(self, n: usize) -> f64 {
        self.revolution(n) as f64 * (2.0 * PI) + self.angle_in_revolution(n)
    }

    /// The turns from `self` to `to` in substeps (negative backwards).
    pub fn substeps_to(self, to: ShaftPosition) -> f64 {
        (to.index - self.index) as f64 + (to.fraction - self.fraction)
    }

    /// The position of an angle θ \[rad\] given as a double, None beyond [`MAX_GRID_INDEX`] or
    /// not finite. A double resolves θ only to its own round-off (ε |θ|), so θ within that, or
    /// within 1e-9 substeps, of a grid point is that grid point.
    pub fn of_angle(theta: f64, n: usize) -> Option<ShaftPosition> {
        let substep = 2.0 * PI / n as f64;
        if !(theta / substep).is_finite() || (theta / substep).abs() > MAX_GRID_INDEX {
            return None;
        }
        let revolutions = (theta / (2.0 * PI)).floor();
        // θ − 2π r with one rounding: the angle within the revolution, to θ's own precision.
        let within = (-revolutions).mul_add(2.0 * PI, theta);
        let x = within / substep;
        let tolerance = SNAP.max(2.0 * f64::EPSILON * theta.abs() / substep);
        let base = (revolutions as i64).checked_mul(n as i64)?;
        Self::split(x, tolerance).map(|p| ShaftPosition {
            index: base + p.index,
            ..p
        })
    }

    /// `substeps` (ω h over the substep, either sign) further on: the step's end, snapped to the
    /// grid within `SNAP` or its own round-off. None beyond [`MAX_GRID_INDEX`] or not finite.
    pub fn advanced(self, substeps: f64) -> Option<ShaftPosition> {
        let t = self.fraction + substeps;
        let tolerance = SNAP.max(END_SNAP_ULPS * f64::EPSILON * t.abs());
        let p = Self::split(t, tolerance)?;
        let index = self.index.checked_add(p.index)?;
        ((index as f64).abs() <= MAX_GRID_INDEX).then_some(ShaftPosition { index, ..p })
    }

    /// `x` substeps from grid point 0 as a position, a grid point when within `tolerance`.
    fn split(x: f64, tolerance: f64) -> Option<ShaftPosition> {
        if !(x.is_finite() && x.abs() <= MAX_GRID_INDEX) {
            return None;
        }
        let k = x.round();
        if (x - k).abs() <= tolerance {
            return Some(ShaftPosition::grid(k as i64));
        }
        let k = x.floor();
        // In (0, 1): a rounding to 0 or 1 would have been within the tolerance of a grid point.
        Some(ShaftPosition {
            index: k as i64,
            fraction: x - k,
        })
    }

    /// Whether a restored position is one a simulation can be at.
    pub fn check(self) -> Result<(), String> {
        if !((0.0..1.0).contains(&self.fraction) && (self.index as f64).abs() <= MAX_GRID_INDEX) {
            return Err(format!(
                "a shaft position of grid index {} plus {} substep, outside 0 <= fraction < 1 or beyond {MAX_GRID_INDEX:e} substeps",
                self.index, self.fraction
            ));
        }
        Ok(())
    }
}

/// A running count of substeps turned (either sign), kept as an integer and a fraction like a
/// position, so that it grows by each step's turning to the round-off of one fraction.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Turned(ShaftPosition);

impl Turned {
    /// Adds the turning from `from` to `to`.
    pub fn add(&mut self, from: ShaftPosition, to: ShaftPosition) {
        let f = self.0.fraction + (to.fraction - from.fraction);
        let whole = f.floor();
        let mut fraction = f - whole;
        let mut index = self.0.index + (to.index - from.index) + whole as i64;
        if fraction >= 1.0 {
            // f − floor(f) rounded up to 1 (f a tiny negative number).
            fraction = 0.0;
            index += 1;
        }
        self.0 = ShaftPosition { index, fraction };
    }

    /// Revolutions turned (negative backwards), exact on a boundary, else rounded once.
    pub fn revolutions(self, n: usize) -> f64 {
        let whole = self.0.revolution(n) as f64;
        let part = self.0.phase(n) as f64 + self.0.fraction;
        if part == 0.0 {
            whole
        } else {
            whole + part / n as f64
        }
    }

    /// Whether a restored count is one a simulation can hold.
    pub fn check(self) -> Result<(), String> {
        self.0.check().map_err(|e| format!("turned: {e}"))
    }
}

#[cfg(test)]
mod tests {
    // By the crate path: `super::` would read as the parent module to the architecture test.
    use crate::model::simulation::shaft::{ShaftPosition, Turned};
    use std::f64::consts::PI;

    #[test]
    fn angles_far_out_keep_their_grid_points() {
        let n = 360;
        for m in [0_i64, 1, 41_724, 1 << 30, -(1 << 30), 159_154_943] {
            let p = ShaftPosition::grid(m * 360 + 90);
            let theta = p.angle(n);
            assert_eq!(ShaftPosition::of_angle(theta, n), Some(p), "{m}");
            assert_eq!(p.angle_in_revolution(n), PI / 2.0);
        }
        assert_eq!(
            ShaftPosition::of_angle(-1e-3, n).unwrap().phase(n),
            n - 1,
            "just below 0"
        );
        assert!(ShaftPosition::of_angle(f64::NAN, n).is_none());
        assert!(ShaftPosition::of_angle(1e300, n).is_none());
    }

    #[test]
    fn steps_land_on_the_grid_at_any_distance() {
        let n = 360;
        let substep = 2.0 * PI / n as f64;
        let omega = 1800.0 * 2.0 * PI / 60.0;
        for start in [0_i64, 41_723 * 360, 1 << 40] {
            let p = ShaftPosition::grid(start);
            let q = p.advanced(omega * 0.1 / substep).unwrap();
            assert_eq!(q, ShaftPosition::grid(start + 1080));
            let back = q.advanced(-omega * 0.1 / substep).unwrap();
            assert_eq!(back, p);
        }
        let q = ShaftPosition::grid(7).advanced(-0.25).unwrap();
        assert_eq!((q.index, q.fraction), (6, 0.75));
        assert!(ShaftPosition::grid(0).advanced(1e300).is_none());
    }

    #[test]
    fn turned_counts_exact_revolutions() {
        let n = 360;
        let mut t = Turned::default();
        let a = ShaftPosition::grid(0);
        let b = a.advanced(1080.0).unwrap();
        for _ in 0..1000 {
            t.add(a, b);
        }
        assert_eq!(t.revolutions(n), 3000.0);
        t.add(b, a.advanced(1079.5).unwrap());
        assert_eq!(t.revolutions(n), 3000.0 - 0.5 / 360.0);
    }
}
