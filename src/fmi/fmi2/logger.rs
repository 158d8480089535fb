//! The importer's `fmi2CallbackLogger` as a [`Sink`] of the core's logger. FMI 2's logger is
//! printf-style: each message goes as the format string with no varargs, `%` written `%%`
//! (importers run `vsnprintf` on it) and `#` written `##` (FMI 2.0 §2.1.5: `#r<vr>#` references a
//! variable).

use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use crate::fmi::core::logger::Sink;
use std::ffi::{CStr, CString};

/// The importer's `componentEnvironment`, an opaque pointer that is only handed back to the
/// importer's own logger.
struct Environment(fmi2ComponentEnvironment);

// SAFETY: the FMU never dereferences the pointer; it passes it back to the importer's logger,
// which FMI allows to be called from whichever thread calls into the instance (FMI 2.0 §2.1.3:
// one instance is never called concurrently, but may be called from different threads).
unsafe impl Send for Environment {}

impl Environment {
    /// The pointer (a method, so that closures capture the whole `Send` wrapper).
    fn get(&self) -> fmi2ComponentEnvironment {
        self.0
    }
}

/// A sink calling the importer's C logger with its `componentEnvironment` and the instance name,
/// byte for byte as given (copied: the importer's strings are only valid during
/// `fmi2Instantiate`; no re-encoding, so a name that is not UTF-8 comes back unchanged).
pub fn c_sink(
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: &CStr,
) -> Option<Sink> {
    let logger = logger?;
    let environment = Environment(environment);
    let name: CString = instance_name.to_owned();
    Some(Box::new(move |status, category, message| {
        let category = to_c_string(category);
        let message = to_c_string(&escape(message));
        // SAFETY: `logger` is the importer's fmi2CallbackLogger, valid for the instance's life
        // (FMI 2.0 §2.1.5); every string argument is a NUL-terminated copy that outlives the
        // call; the message is a printf format with every `%` escaped, so no varargs are read.
        unsafe {
            logger(
                environment.get(),
                name.as_ptr(),
                status.to_c(),
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }))
}

/// `s` as a printf format string that prints `s`, with `#` escaped as FMI 2 requires.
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

/// A C string of `s`, with any NUL byte written as `\0`.
fn to_c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).expect("no NUL bytes left")
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn escapes_printf_and_fmi_specials() {
        assert_eq!(escape("100% of #r1# 50%s"), "100%% of ##r1## 50%%s");
        assert_eq!(escape("plain"), "plain");
    }
}
