//! One or two values at once: the instantaneous equations are written once, over a [`Real`],
//! and evaluated for one crank angle (`f64`) or for two grid points side by side ([`Pair`]),
//! which the compiler puts in SIMD lane pairs (SSE2 `mulpd`, `divpd`). A pair's operations are
//! the scalar ones lane by lane, so each lane is bit for bit the `f64` evaluation.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real number or a lane pair of them, with the operations the instantaneous equations use.
/// A mixed operation with an `f64` applies it to every lane.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// |x| lane by lane.
    fn abs(self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
}

/// Two values side by side: lane 0 and lane 1 (two grid points), aligned as an SSE2 register,
/// so that a pair in memory is an operand of the lane-pair instructions without a load.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(16))]
pub struct Pair(pub [f64; 2]);

impl Pair {
    /// The pair of `f` applied to lane 0's and lane 1's arguments.
    #[inline(always)]
    pub fn from_fn(f: impl Fn(usize) -> f64) -> Pair {
        Pair([f(0), f(1)])
    }

    /// √x lane by lane (correctly rounded, as `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> Pair {
        Pair(self.0.map(f64::sqrt))
    }

    /// The smaller of each lane, `other`'s where either is NaN (SSE2 `minpd`).
    #[inline(always)]
    pub fn min(self, other: Pair) -> Pair {
        Pair::from_fn(|k| {
            if self.0[k] < other.0[k] {
                self.0[k]
            } else {
                other.0[k]
            }
        })
    }

    /// Whether each lane is < `other`'s.
    #[inline(always)]
    pub fn less(self, other: Pair) -> [bool; 2] {
        [self.0[0] < other.0[0], self.0[1] < other.0[1]]
    }

    /// Whether both lanes are > 0.
    #[inline(always)]
    pub fn all_positive(self) -> bool {
        self.0[0] > 0.0 && self.0[1] > 0.0
    }
}

/// The binary operations lane by lane, and with an `f64` in each lane.
macro_rules! lane_by_lane {
    ($($op:ident $method:ident),*) => {$(
        impl $op for Pair {
            type Output = Pair;
            #[inline(always)]
            fn $method(self, other: Pair) -> Pair {
                Pair([self.0[0].$method(other.0[0]), self.0[1].$method(other.0[1])])
            }
        }
        impl $op<f64> for Pair {
            type Output = Pair;
            #[inline(always)]
            fn $method(self, other: f64) -> Pair {
                Pair([self.0[0].$method(other), self.0[1].$method(other)])
            }
        }
    )*};
}
lane_by_lane!(Add add, Sub sub, Mul mul, Div div);

impl Neg for Pair {
    type Output = Pair;
    #[inline(always)]
    fn neg(self) -> Pair {
        Pair([-self.0[0], -self.0[1]])
    }
}

impl Real for Pair {
    #[inline(always)]
    fn splat(x: f64) -> Pair {
        Pair([x, x])
    }
    #[inline(always)]
    fn abs(self) -> Pair {
        Pair([self.0[0].abs(), self.0[1].abs()])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane of each operation is the scalar operation, bit for bit (NaN, signed zeros,
    /// infinities and subnormals among the operands).
    #[test]
    fn a_pair_is_two_scalars() {
        let xs = [
            1.5,
            -0.0,
            0.0,
            f64::NAN,
            f64::INFINITY,
            -3.25e-310,
            7.0e300,
            -1.0 / 3.0,
        ];
        let bits = |p: Pair| p.0.map(f64::to_bits);
        for &a in &xs {
            for &b in &xs {
                let (p, q) = (Pair([a, b]), Pair([b, a]));
                let scalar = |f: fn(f64, f64) -> f64| [f(a, b), f(b, a)].map(f64::to_bits);
                assert_eq!(bits(p + q), scalar(|x, y| x + y));
                assert_eq!(bits(p - q), scalar(|x, y| x - y));
                assert_eq!(bits(p * q), scalar(|x, y| x * y));
                assert_eq!(bits(p / q), scalar(|x, y| x / y));
                assert_eq!(bits(p + b), [a + b, b + b].map(f64::to_bits));
                assert_eq!(bits(p * b), [a * b, b * b].map(f64::to_bits));
                assert_eq!(bits(-p), [-a, -b].map(f64::to_bits));
                assert_eq!(bits(p.abs()), [a.abs(), b.abs()].map(f64::to_bits));
                assert_eq!(bits(Pair::splat(a)), [a, a].map(f64::to_bits));
            }
        }
    }
}
