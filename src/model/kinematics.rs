//! Piston and displacer motion and the two variable volumes, eqs. (1)–(2), with analytic
//! derivatives with respect to the crank angle θ (θ = 0: displacer at top dead centre).

use super::lanes::Pair;
use super::params::{Kinematics, Parameters};
use std::f64::consts::PI;

/// The variable volumes and the piston motion at one crank angle (or, as `Volumes<Pair>`, at two
/// grid points side by side: see [`super::lanes`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Volumes<T = f64> {
    /// Compression-space volume V_c \[m³\].
    pub compression: T,
    /// Expansion-space volume V_e \[m³\].
    pub expansion: T,
    /// dV_c/dθ [m³/rad].
    pub d_compression: T,
    /// dV_e/dθ [m³/rad].
    pub d_expansion: T,
    /// dx_p/dθ, piston travel per crank angle [m/rad].
    pub d_piston: T,
}

impl Volumes<Pair> {
    /// The volumes at two crank angles side by side: `a` in lane 0, `b` in lane 1.
    #[inline(always)]
    pub fn pair(a: &Volumes, b: &Volumes) -> Volumes<Pair> {
        let lanes = |f: fn(&Volumes) -> f64| Pair([f(a), f(b)]);
        Volumes {
            compression: lanes(|v| v.compression),
            expansion: lanes(|v| v.expansion),
            d_compression: lanes(|v| v.d_compression),
            d_expansion: lanes(|v| v.d_expansion),
            d_piston: lanes(|v| v.d_piston),
        }
    }
}

/// Position along a stroke and its derivative, from top dead centre.
#[derive(Clone, Copy, Debug)]
enum Motion {
    /// x = (Z/2)(1 − cos θ).
    Sinusoidal { half_stroke: f64 },
    /// Crank–slider: x = r(1 − cos θ) + l(1 − sqrt(1 − (r/l)² sin²θ)).
    CrankSlider { crank: f64, rod: f64 },
}

impl Motion {
    /// (x, dx/dθ) from sin θ and cos θ.
    #[inline]
    fn at(&self, sin: f64, cos: f64) -> (f64, f64) {
        match *self {
            Motion::Sinusoidal { half_stroke } => (half_stroke * (1.0 - cos), half_stroke * sin),
            Motion::CrankSlider { crank, rod } => {
                let lambda = crank / rod;
                let root = (1.0 - lambda * lambda * sin * sin).sqrt();
                let x = crank * (1.0 - cos) + rod * (1.0 - root);
                let dx = crank * sin + rod * lambda * lambda * sin * cos / root;
                (x, dx)
            }
        }
    }
}

/// How the two motions make the two volumes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Layout {
    /// Separate bores; the displacer's warm face sweeps the compression space too.
    Gamma,
    /// Separate bores, each space swept by its own element.
    Alpha,
    /// One bore: the compression space lies between displacer and piston.
    Beta,
}

/// The mechanism of one machine, with its constants computed once.
#[derive(Clone, Copy, Debug)]
pub struct Mechanism {
    layout: Layout,
    piston: Motion,
    displacer: Motion,
    /// cos φ and sin φ of the phase lead of the displacer.
    cos_phase: f64,
    sin_phase: f64,
    /// Piston area A_p \[m²\].
    pub piston_area: f64,
    /// Displacer area A_d \[m²\].
    pub displacer_area: f64,
    /// Displacer rod area \[m²\].
    pub rod_area: f64,
    /// Full displacer stroke Z_d [m].
    displacer_stroke: f64,
    /// Compression and expansion dead volumes [m³].
    dead_compression: f64,
    dead_expansion: f64,
    /// Beta machines: min over θ of (x_p − x_d) [m], so that min V_c = V_dc.
    beta_offset: f64,
}

impl Mechanism {
    /// The mechanism of validated parameters.
    pub fn new(p: &Parameters) -> Mechanism {
        let area = |d: f64| PI * d * d / 4.0;
        let motion = |stroke: f64| match p.kinematics {
            Kinematics::BetaCrank | Kinematics::AlphaCrank => Motion::CrankSlider {
                crank: stroke / 2.0,
                rod: p.crank.rod_length,
            },
            _ => Motion::Sinusoidal {
                half_stroke: stroke / 2.0,
            },
        };
        let layout = match p.kinematics {
            Kinematics::GammaSin => Layout::Gamma,
            Kinematics::AlphaSin | Kinematics::AlphaCrank => Layout::Alpha,
            Kinematics::BetaSin | Kinematics::BetaCrank => Layout::Beta,
        };
        let mut mechanism = Mechanism {
            layout,
            piston: motion(p.piston.stroke),
            displacer: motion(p.displacer.stroke),
            cos_phase: p.phase_shift.cos(),
            sin_phase: p.phase_shift.sin(),
            piston_area: area(p.piston.diameter),
            displacer_area: area(p.displacer.diameter),
            rod_area: area(p.displacer.rod_diameter),
            displacer_stroke: p.displacer.stroke,
            dead_compression: p.dead_volume.compression,
            dead_expansion: p.dead_volume.expansion,
            beta_offset: 0.0,
        };
        if layout == Layout::Beta {
            mechanism.beta_offset = mechanism.min_beta_separation();
        }
        mechanism
    }

    /// Piston swept volume V_c0 = A_p Z_p \[m³\].
    pub fn piston_swept_volume(&self, piston_stroke: f64) -> f64 {
        self.piston_area * piston_stroke
    }

    /// Displacer swept volume V_e0 = A_d Z_d \[m³\].
    pub fn displacer_swept_volume(&self) -> f64 {
        self.displacer_area * self.displacer_stroke
    }

    /// (x_p − x_d, its θ-derivative) of a beta machine.
    fn beta_separation(&self, theta: f64) -> (f64, f64) {
        let (sin, cos) = theta.sin_cos();
        let (sin_p, cos_p) = self.piston_trig(sin, cos);
        let (xp, dxp) = self.piston.at(sin_p, cos_p);
        let (xd, dxd) = self.displacer.at(sin, cos);
        (xp - xd, dxp - dxd)
    }

    /// The smallest piston–displacer separation over a revolution, by a scan and bisection on the
    /// analytic derivative.
    fn min_beta_separation(&self) -> f64 {
        const SCAN: usize = 720;
        let step = 2.0 * PI / SCAN as f64;
        let k_min = (0..SCAN)
            .min_by(|&a, &b| {
                let ga = self.beta_separation(a as f64 * step).0;
                let gb = self.beta_separation(b as f64 * step).0;
                ga.total_cmp(&gb)
            })
            .unwrap_or(0);
        let (mut lo, mut hi) = ((k_min as f64 - 1.0) * step, (k_min as f64 + 1.0) * step);
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if self.beta_separation(mid).1 > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let at_root = self.beta_separation(0.5 * (lo + hi)).0;
        at_root.min(self.beta_separation(k_min as f64 * step).0)
    }

    /// sin and cos of θ − φ from those of θ.
    #[inline]
    fn piston_trig(&self, sin: f64, cos: f64) -> (f64, f64) {
        (
            sin * self.cos_phase - cos * self.sin_phase,
            cos * self.cos_phase + sin * self.sin_phase,
        )
    }

    /// Volumes and derivatives at crank angle `theta` \[rad\].
    #[inline]
    pub fn at(&self, theta: f64) -> Volumes {
        let (sin, cos) = theta.sin_cos();
        self.at_trig(sin, cos)
    }

    /// Volumes and derivatives from sin θ and cos θ.
    #[inline]
    pub fn at_trig(&self, sin: f64, cos: f64) -> Volumes {
        let (sin_p, cos_p) = self.piston_trig(sin, cos);
        let (xp, dxp) = self.piston.at(sin_p, cos_p);
        let (xd, dxd) = self.displacer.at(sin, cos);
        let expansion = self.dead_expansion + self.displacer_area * xd;
        let d_expansion = self.displacer_area * dxd;
        let warm_face = self.displacer_area - self.rod_area;
        let (compression, d_compression) = match self.layout {
            Layout::Gamma => (
                self.dead_compression
                    + warm_face * (self.displacer_stroke - xd)
                    + self.piston_area * xp,
                -warm_face * dxd + self.piston_area * dxp,
            ),
            Layout::Alpha => (
                self.dead_compression + self.piston_area * xp,
                self.piston_area * dxp,
            ),
            Layout::Beta => (
                self.dead_compression + warm_face * (xp - xd - self.beta_offset),
                warm_face * (dxp - dxd),
            ),
        };
        Volumes {
            compression,
            expansion,
            d_compression,
            d_expansion,
            d_piston: dxp,
        }
    }
}
