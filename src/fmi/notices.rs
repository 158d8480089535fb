//! Notices: what a call tells the user about the validity of the results without refusing
//! anything. Each kind has its own log category and is logged once per simulation (until
//! fmi2Reset):
//!
//! | category | notice |
//! |---|---|
//! | `logNoticeRange` | the operating point left the range of a correlation or of the gas property fits |
//! | `logNoticeIgnoredInput` | a `crank_angle` input is ignored (`crank_angle_source = integrated`) |
//! | `logNoticeCrankAngleJump` | a driven `crank_angle` does not continue the shaft path |
//! | `logNoticeRegime` | `T_cold` ≥ `T_hot`: the "cold" end is heated |
//! | `logNoticeReversedRotation` | a negative `speed` turns the machine backwards |
//!
//! The call that logs a notice returns the status the `notice_status` parameter chooses: fmi2OK
//! by default (notices inform, they do not stop an importer), or fmi2Warning, fmi2Discard or
//! fmi2Error for strict users. Either way the call's work is done and kept: a notice is not a
//! refusal.

use super::logger::{Category, Status};
use crate::model::params::{Inputs, NoticeStatus};
use serde::{Deserialize, Serialize};

/// One notice to log.
pub type Notice = (Category, String);

/// The category of a notice the model raised under `key`.
pub fn category_of_key(key: &str) -> Category {
    match key {
        "crank_angle_ignored" => Category::NoticeIgnoredInput,
        "crank_angle_jump" => Category::NoticeCrankAngleJump,
        k if k.contains("regime") => Category::NoticeRegime,
        k if k.contains("revers") => Category::NoticeReversedRotation,
        _ => Category::NoticeRange,
    }
}

/// The status of a call that logs a notice.
pub fn status_of(notice_status: NoticeStatus) -> Status {
    match notice_status {
        NoticeStatus::Ok => Status::Ok,
        NoticeStatus::Warning => Status::Warning,
        NoticeStatus::Discard => Status::Discard,
        NoticeStatus::Error => Status::Error,
    }
}

/// The notices the FMU layer raises from the inputs in force, and whether each was raised.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputNotices {
    /// `T_cold` ≥ `T_hot` was noticed.
    pub regime: bool,
    /// A negative speed was noticed.
    pub reversed: bool,
}

impl InputNotices {
    /// The notices that `inputs` raise for the first time (and records them).
    pub fn check(&mut self, inputs: &Inputs) -> Vec<Notice> {
        let mut out = Vec::new();
        if !self.regime && inputs.T_cold >= inputs.T_hot {
            self.regime = true;
            out.push((
                Category::NoticeRegime,
                format!(
                    "T_cold = {} K is at or above T_hot = {} K: the machine no longer lifts heat from the cold end, it is heated there (net cooling negative); COP, Carnot fraction and exergy efficiency follow the documented convention",
                    inputs.T_cold, inputs.T_hot
                ),
            ));
        }
        if !self.reversed && inputs.speed < 0.0 {
            self.reversed = true;
            out.push((
                Category::NoticeReversedRotation,
                format!(
                    "speed = {} rad/s is negative: the machine turns backwards, the phase relation reverses and the expansion end is heated",
                    inputs.speed
                ),
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_keys_have_their_categories() {
        assert_eq!(
            category_of_key("crank_angle_ignored").name(),
            "logNoticeIgnoredInput"
        );
        assert_eq!(
            category_of_key("crank_angle_jump").name(),
            "logNoticeCrankAngleJump"
        );
        for range in [
            "T_cold",
            "T_hot",
            "pressure",
            "regenerator_reynolds",
            "hysteresis_peclet",
        ] {
            assert_eq!(category_of_key(range), Category::NoticeRange, "{range}");
        }
    }

    #[test]
    fn input_notices_are_raised_once() {
        let mut n = InputNotices::default();
        let mut i = crate::variables::start_inputs();
        assert!(n.check(&i).is_empty());
        i.T_cold = i.T_hot;
        i.speed = -1.0;
        let raised: Vec<_> = n.check(&i).into_iter().map(|(c, _)| c).collect();
        assert_eq!(
            raised,
            [Category::NoticeRegime, Category::NoticeReversedRotation]
        );
        assert!(n.check(&i).is_empty(), "once");
    }
}
