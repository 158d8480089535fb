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
use crate::model::envelope::{self, Notice};
use crate::model::params::NoticeStatus;

/// The log category of a notice the model raised: its category, refined by its key for the
/// regimes and the inputs (each has its own log category).
pub fn category_of(notice: &Notice) -> Category {
    match (notice.category, notice.key.as_str()) {
        (envelope::Category::Validity, _) => Category::NoticeRange,
        (envelope::Category::Regime, "reversed_rotation") => Category::NoticeReversedRotation,
        (envelope::Category::Regime, _) => Category::NoticeRegime,
        (envelope::Category::Input, "crank_angle_jump") => Category::NoticeCrankAngleJump,
        (envelope::Category::Input, _) => Category::NoticeIgnoredInput,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::envelope::Category as Model;

    fn notice(category: Model, key: &str) -> Notice {
        Notice {
            category,
            key: key.into(),
            message: String::new(),
        }
    }

    #[test]
    fn model_notices_have_their_categories() {
        for (category, key, name) in [
            (Model::Input, "crank_angle_ignored", "logNoticeIgnoredInput"),
            (Model::Input, "crank_angle_jump", "logNoticeCrankAngleJump"),
            (Model::Regime, "T_cold_not_below_T_hot", "logNoticeRegime"),
            (
                Model::Regime,
                "reversed_rotation",
                "logNoticeReversedRotation",
            ),
            (Model::Validity, "T_cold", "logNoticeRange"),
            (Model::Validity, "pressure", "logNoticeRange"),
            (Model::Validity, "regenerator_reynolds", "logNoticeRange"),
            (Model::Validity, "hysteresis_peclet", "logNoticeRange"),
        ] {
            assert_eq!(category_of(&notice(category, key)).name(), name, "{key}");
        }
    }
}
