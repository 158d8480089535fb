//! The instance's logger: a sink for the importer's logger callback (made by the shell), the log categories of
//! `modelDescription.xml` and which of them are switched on.
//!
//! - Categories (exactly the description's `<LogCategories>`, checked by a test):
//!   `logStatusWarning`, `logStatusDiscard`, `logStatusError`, `logStatusFatal`, `logFmiCalls`,
//!   one category per kind of notice (`logNoticeRange`, `logNoticeIgnoredInput`,
//!   `logNoticeCrankAngleJump`, `logNoticeRegime`, `logNoticeReversedRotation`), and `logAll`
//!   (all of them). A message always carries one of them: never a NULL category.
//! - At `fmi2Instantiate` the status and notice categories are on (a non-OK status always comes
//!   with its reason, a notice is always told) and `logFmiCalls` is on exactly when `loggingOn` is
//!   true.
//!   `fmi2SetDebugLogging(c, on, 0, NULL)` switches every category to `on`; with a list, only the
//!   listed ones (`logAll`: all). An unknown name refuses the whole call and changes nothing.
//!   `fmi2Reset` keeps these settings: they belong to the importer, not to the model.
//! - Messages are formatted in Rust and passed as the format string with no varargs: `%` is
//!   written `%%` (importers run `vsnprintf` on it) and `#` is written `##` (FMI 2.0 §2.1.5:
//!   `#r<vr>#` references a variable). Status `fmi2Pending` is never logged.

/// The statuses an FMI function returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The C value, the same in FMI 2 (`fmi2OK` = 0 … `fmi2Fatal` = 4) and FMI 3 (`fmi3OK` …).
    pub fn to_c(self) -> u32 {
        self as u32
    }
}

/// A log category of the model description (other than `logAll`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    FmiCalls,
    NoticeRange,
    NoticeIgnoredInput,
    NoticeCrankAngleJump,
    NoticeRegime,
    NoticeReversedRotation,
}

/// How many categories there are (other than `logAll`).
const COUNT: usize = 10;

impl Category {
    pub const ALL: [Category; COUNT] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::FmiCalls,
        Category::NoticeRange,
        Category::NoticeIgnoredInput,
        Category::NoticeCrankAngleJump,
        Category::NoticeRegime,
        Category::NoticeReversedRotation,
    ];

    /// The name in `<LogCategories>`.
    pub fn name(self) -> &'static str {
        match self {
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::FmiCalls => "logFmiCalls",
            Category::NoticeRange => "logNoticeRange",
            Category::NoticeIgnoredInput => "logNoticeIgnoredInput",
            Category::NoticeCrankAngleJump => "logNoticeCrankAngleJump",
            Category::NoticeRegime => "logNoticeRegime",
            Category::NoticeReversedRotation => "logNoticeReversedRotation",
        }
    }

    /// The category a message of this status is logged under.
    pub fn of(status: Status) -> Category {
        match status {
            Status::Ok => Category::FmiCalls,
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The name that switches every category.
pub const LOG_ALL: &str = "logAll";

/// Every name `fmi2SetDebugLogging` accepts, in the description's order.
pub const DECLARED_CATEGORIES: [&str; COUNT + 1] = [
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logFmiCalls",
    "logNoticeRange",
    "logNoticeIgnoredInput",
    "logNoticeCrankAngleJump",
    "logNoticeRegime",
    "logNoticeReversedRotation",
    LOG_ALL,
];

/// Where messages go: (status, category name, message already escaped for printf).
pub type Sink = Box<dyn FnMut(Status, &'static str, &str) + Send>;

/// `s` as a printf format string that prints `s`, with `#` escaped as FMI requires.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for ch in s.chars() {
        match ch {
            '%' => out.push_str("%%"),
            '#' => out.push_str("##"),
            c => out.push(c),
        }
    }
    out
}

/// The logger of one instance.
pub struct Logger {
    sink: Sink,
    enabled: [bool; COUNT],
}

impl Logger {
    /// A logger with the categories of `fmi2Instantiate(…, loggingOn)`.
    pub fn new(sink: Sink, logging_on: bool) -> Logger {
        let mut enabled = [true; COUNT];
        enabled[Category::FmiCalls.index()] = logging_on;
        Logger { sink, enabled }
    }

    /// Whether messages of a category are delivered.
    pub fn enabled(&self, category: Category) -> bool {
        self.enabled[category.index()]
    }

    /// Logs `message` with `status` under the status's category, if that category is on.
    pub fn log(&mut self, status: Status, message: &str) {
        self.log_in(Category::of(status), status, message);
    }

    /// Logs `message` with `status` under `category`, if that category is on.
    pub fn log_in(&mut self, category: Category, status: Status, message: &str) {
        if self.enabled(category) {
            (self.sink)(status, category.name(), &escape(message));
        }
    }

    /// `fmi2SetDebugLogging`: an empty list sets every category; an unknown name changes nothing
    /// and is returned.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        if let Some(unknown) = categories
            .iter()
            .find(|c| !DECLARED_CATEGORIES.contains(&c.as_str()))
        {
            return Err(unknown.clone());
        }
        if categories.is_empty() {
            self.enabled = [on; COUNT];
        }
        for name in categories {
            for c in Category::ALL {
                if name == LOG_ALL || name == c.name() {
                    self.enabled[c.index()] = on;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use quick_xml::events::Event;
    use std::sync::{Arc, Mutex};

    /// One delivered message.
    pub type Record = (Status, &'static str, String);

    /// A sink that records what it receives.
    pub fn memory_sink() -> (Sink, Arc<Mutex<Vec<Record>>>) {
        let records = Arc::new(Mutex::new(Vec::new()));
        let r = records.clone();
        let sink: Sink = Box::new(move |s, c, m| r.lock().unwrap().push((s, c, m.to_string())));
        (sink, records)
    }

    #[test]
    fn declared_categories_are_the_descriptions() {
        let mut reader = quick_xml::Reader::from_str(crate::variables::MODEL_DESCRIPTION);
        let mut names = Vec::new();
        let mut inside = false;
        loop {
            match reader.read_event().unwrap() {
                Event::Eof => break,
                Event::Start(e) if e.name().as_ref() == b"LogCategories" => inside = true,
                Event::End(e) if e.name().as_ref() == b"LogCategories" => inside = false,
                Event::Empty(e) | Event::Start(e) if inside && e.name().as_ref() == b"Category" => {
                    let name = e.try_get_attribute("name").unwrap().unwrap();
                    names.push(String::from_utf8(name.value.to_vec()).unwrap());
                }
                _ => {}
            }
        }
        assert_eq!(names, DECLARED_CATEGORIES);
        for c in Category::ALL {
            assert!(DECLARED_CATEGORIES.contains(&c.name()));
        }
    }

    #[test]
    fn escapes_printf_and_fmi_specials() {
        assert_eq!(escape("100% of #r1# 50%s"), "100%% of ##r1## 50%%s");
        assert_eq!(escape("plain"), "plain");
    }

    #[test]
    fn categories_follow_logging_on_and_set_debug_logging() {
        let (sink, records) = memory_sink();
        let mut logger = Logger::new(sink, false);
        logger.log(Status::Ok, "call");
        logger.log(Status::Error, "refused");
        assert_eq!(
            *records.lock().unwrap(),
            vec![(Status::Error, "logStatusError", "refused".to_string())]
        );
        logger
            .set_debug_logging(true, &["logFmiCalls".into()])
            .unwrap();
        logger.log(Status::Ok, "call 50%");
        assert_eq!(
            records.lock().unwrap()[1],
            (Status::Ok, "logFmiCalls", "call 50%%".into())
        );
        logger.set_debug_logging(false, &[]).unwrap();
        logger.log(Status::Fatal, "off");
        logger.log(Status::Warning, "off");
        assert_eq!(records.lock().unwrap().len(), 2);
        logger.set_debug_logging(true, &[LOG_ALL.into()]).unwrap();
        assert!(Category::ALL.iter().all(|c| logger.enabled(*c)));
        let err = logger.set_debug_logging(false, &["logAll".into(), "logNope".into()]);
        assert_eq!(err, Err("logNope".to_string()));
        assert!(
            Category::ALL.iter().all(|c| logger.enabled(*c)),
            "nothing changed"
        );
    }

    #[test]
    fn each_status_has_its_category() {
        assert_eq!(Category::of(Status::Discard).name(), "logStatusDiscard");
        assert_eq!(Category::of(Status::Error).name(), "logStatusError");
        assert_eq!(Category::of(Status::Warning).name(), "logStatusWarning");
        assert_eq!(Category::of(Status::Fatal).name(), "logStatusFatal");
    }
}
