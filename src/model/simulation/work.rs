//! The work a bounded step may do and what it did ([`super::Simulation::advance_within`]).

/// The most work one call may do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkBound {
    /// Crank-angle substeps marched \[1\].
    pub substeps: f64,
    /// Control instants evaluated \[1\].
    pub instants: u64,
}

impl WorkBound {
    /// No bound: the whole step.
    pub const NONE: WorkBound = WorkBound {
        substeps: f64::INFINITY,
        instants: u64::MAX,
    };
}

/// What a bounded step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Work {
    /// Crank-angle substeps marched \[1\].
    pub substeps: f64,
    /// Control instants evaluated (not those passed as settled) \[1\].
    pub instants: u64,
    /// Parts of the internal grid taken (steps at constant inputs between its instants) \[1\].
    pub parts: u64,
    /// The time reached \[s\] when the bound stopped the step short of its end.
    pub stopped_at: Option<f64>,
}

impl Work {
    /// Whether another control instant fits in `bound`.
    pub(super) fn instant_fits(&self, bound: &WorkBound) -> bool {
        self.instants < bound.instants
    }
}
