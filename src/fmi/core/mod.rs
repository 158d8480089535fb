//! The version-neutral core of the FMU: everything an FMI shell calls, in safe Rust, with no C
//! type in it. A shell turns its standard's pointers into slices and strings, calls an
//! [`instance::Instance`] method and turns the [`logger::Status`] back into its C value.
//!
//! - [`instance`]: the instance: values, getters and setters, stepping, the state functions.
//! - [`phase`]: the phases and the one table of which call is allowed in which.
//! - [`logger`]: log categories and which are on; messages go to a sink the shell makes.
//! - [`notices`]: the model's notices as log categories, and the `notice_status` parameter.
//! - [`state`]: the FMU state ([`state::InstanceState`]) and its serialized form.
//! - [`resource_uri`]: the `resourceLocation` URI as a directory path.
//! - [`vocabulary`]: how a shell's standard names the calls in messages.

pub mod instance;
pub mod logger;
pub mod notices;
pub mod phase;
pub mod resource_uri;
pub mod state;
pub mod vocabulary;
