//! The handles and pointers of the C ABI, the same in every shell: what an instance handle
//! (`fmi2Component`, `fmi3Instance`) and a state handle (`fmi2FMUstate`, `fmi3FMUState`) point to
//! (checked by a magic number), C arrays and strings as slices and strings, and
//! [`with_instance`], which runs a call on the safe [`Instance`] inside `catch_unwind`.
//!
//! One instance called from two threads at once is a misuse (FMI 2.0 §2.1.3, FMI 3.0 §2.2.1:
//! an instance is never called concurrently), but must not kill the process: each instance
//! handle carries a [`Busy`] flag, set for the length of a call. A call that finds it set
//! returns Error, logs "called while another call on this instance is running" and touches
//! nothing else of the instance. Separate instances share nothing and run fully concurrently.

use crate::fmi::core::instance::{Instance, Operation};
use crate::fmi::core::logger::{Category, Sink, Status};
use crate::fmi::core::state::InstanceState;
use libc::{c_char, c_uint, c_void};
use std::any::Any;
use std::cell::{Cell, UnsafeCell};
use std::ffi::CStr;
use std::panic::{self, AssertUnwindSafe};
use std::ptr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// Returns from a closure with the refusal when a slice could not be made.
macro_rules! arg {
    ($inst:expr, $function:expr, $slice:expr, $what:expr) => {
        match $slice {
            Some(s) => s,
            None => return $inst.null_argument($function, $what),
        }
    };
}
pub(crate) use arg;

/// Whether a call is running on an instance: one atomic flag, taken by a compare-exchange and
/// released when the [`Entered`] it gives drops (about two uncontended atomic operations a
/// call; `scripts/bench` prints the figure).
#[derive(Debug, Default)]
pub struct Busy(AtomicBool);

/// A call's hold of a [`Busy`] flag, released on drop (a panic caught inside the call too).
#[derive(Debug)]
pub struct Entered<'a>(&'a AtomicBool);

impl Busy {
    /// Takes the flag for one call; None while another call holds it.
    #[inline]
    pub fn enter(&self) -> Option<Entered<'_>> {
        self.0
            .compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed)
            .ok()
            .map(|_| Entered(&self.0))
    }
}

impl Drop for Entered<'_> {
    #[inline]
    fn drop(&mut self) {
        self.0.store(false, Ordering::Release);
    }
}

/// What an `fmi2Component` points to.
#[repr(C)]
pub(crate) struct Component {
    /// [`COMPONENT_MAGIC`] while the handle is live; read atomically, since a misusing importer
    /// may call from several threads.
    pub(crate) magic: AtomicU64,
    busy: Busy,
    /// The importer's logger, shared with the instance's, for the one message a call that finds
    /// the instance busy logs.
    sink: Arc<Mutex<Sink>>,
    /// Accessed only by the call that holds `busy`.
    instance: UnsafeCell<Instance>,
}

thread_local! {
    /// Whether this thread is inside the importer's logger, called from an instance's call
    /// (a logger that calls back into that instance must not wait for its own lock).
    static IN_LOGGER: Cell<bool> = const { Cell::new(false) };
}

/// Calls the shared sink, waiting for another thread's message to finish.
fn deliver(sink: &Mutex<Sink>, status: Status, category: &'static str, message: &str) {
    let mut f = sink.lock().unwrap_or_else(|e| e.into_inner());
    IN_LOGGER.with(|l| l.set(true));
    f(status, category, message);
    IN_LOGGER.with(|l| l.set(false));
}

impl Component {
    /// Refuses a call that found the instance busy: the message, and nothing else changed. From
    /// within the importer's logger (a callback into the same instance) the message is dropped
    /// if the logger is still in use, rather than waiting for itself.
    #[cold]
    fn refuse_concurrent(&self, function: &str) -> c_uint {
        // Raw text: each shell's sink writes it in its standard's form (FMI 2's printf escaping).
        let message = format!(
            "{function}: called while another call on this instance is running: refused, nothing changed (an FMU instance must not be called from two threads at once)"
        );
        let (status, category) = (Status::Error, Category::StatusError.name());
        if IN_LOGGER.with(Cell::get) {
            if let Ok(mut f) = self.sink.try_lock() {
                f(status, category, &message);
            }
        } else {
            deliver(&self.sink, status, category, &message);
        }
        status.to_c()
    }
}

/// What an `fmi2FMUstate` points to.
#[repr(C)]
pub(crate) struct StateBox {
    pub(crate) magic: u64,
    pub(crate) state: InstanceState,
}

pub(crate) const COMPONENT_MAGIC: u64 = u64::from_le_bytes(*b"StirlCmp");
pub(crate) const STATE_MAGIC: u64 = u64::from_le_bytes(*b"StirlSta");

/// The `T` behind a handle, if its leading magic number is `magic`.
///
/// SAFETY (caller): `p` is NULL or a live pointer to a `#[repr(C)]` `T` whose first field is
/// its `u64` magic (a [`StateBox`]) made by this FMU.
unsafe fn by_magic<'a, T>(p: *mut c_void, magic: u64) -> Option<&'a mut T> {
    let p = p.cast::<T>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL, aligned and, by the caller's contract, a live T that starts with its
    // magic; the magic guards against a state handle or another FMU's handle passed by mistake.
    unsafe {
        if ptr::read(p.cast::<u64>()) != magic {
            return None;
        }
        Some(&mut *p)
    }
}

/// The component behind a handle, if it is one of ours: shared, since calls from several
/// threads may hold it at once (only the one holding its [`Busy`] flag reaches the instance).
///
/// SAFETY (caller): `c` is NULL or a pointer returned by `fmi2Instantiate` and not yet freed.
pub(crate) unsafe fn component<'a>(c: *mut c_void) -> Option<&'a Component> {
    let p = c.cast::<Component>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL, aligned and, by the caller's contract, a live Component, whose first
    // field is its atomic magic; the magic guards against a state handle or another FMU's handle
    // passed by mistake.
    let component = unsafe { &*p };
    (component.magic.load(Ordering::Acquire) == COMPONENT_MAGIC).then_some(component)
}

/// The state behind a handle, if it is one of ours.
///
/// SAFETY (caller): `s` is NULL or a pointer returned by this FMU's state functions, not freed.
pub(crate) unsafe fn state_box<'a>(s: *mut c_void) -> Option<&'a mut StateBox> {
    // SAFETY: forwarded to the caller.
    unsafe { by_magic(s, STATE_MAGIC) }
}

/// The instance behind a handle of ours (the property tests reach inside).
///
/// SAFETY (caller): as for [`component`].
#[cfg(test)]
pub(crate) unsafe fn instance_of<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    // SAFETY: forwarded to the caller, who makes no call into the FMU while the borrow lives.
    unsafe { component(c) }.map(|c| unsafe { &mut *c.instance.get() })
}

/// The busy flag of a handle of ours (the tests hold it as another thread's call would).
///
/// SAFETY (caller): as for [`component`].
#[cfg(test)]
pub(crate) unsafe fn busy_of<'a>(c: *mut c_void) -> Option<&'a Busy> {
    // SAFETY: forwarded to the caller.
    unsafe { component(c) }.map(|c| &c.busy)
}

/// A new instance handle for `args` (NULL, after logging why, when the core refuses them).
pub(crate) fn new_component(
    args: crate::fmi::core::instance::Instantiation<'_>,
    sink: crate::fmi::core::logger::Sink,
) -> *mut c_void {
    let shared = Arc::new(Mutex::new(sink));
    let own = shared.clone();
    let sink: Sink = Box::new(move |status, category, message| {
        deliver(&own, status, category, message);
    });
    match Instance::instantiate(args, sink) {
        Some(instance) => Box::into_raw(Box::new(Component {
            magic: AtomicU64::new(COMPONENT_MAGIC),
            busy: Busy::default(),
            sink: shared,
            instance: UnsafeCell::new(instance),
        }))
        .cast(),
        None => ptr::null_mut(),
    }
}

/// Frees an instance handle (`FreeInstance` of every shell); NULL, a foreign or an already freed
/// handle is ignored, and a handle another call is running on is refused (logged, not freed).
///
/// SAFETY (caller): `c` is NULL or a pointer made by [`new_component`].
pub(crate) unsafe fn free_component(c: *mut c_void, function: &'static str) {
    let _ = panic::catch_unwind(|| {
        // SAFETY: forwarded to the caller.
        let Some(component) = (unsafe { component(c) }) else {
            return;
        };
        let Some(entered) = component.busy.enter() else {
            component.refuse_concurrent(function);
            return;
        };
        // Held until the component is gone: no other call reaches it from here on.
        std::mem::forget(entered);
        // SAFETY: this call holds the busy flag.
        unsafe { &mut *component.instance.get() }.freed();
        component.magic.store(0, Ordering::Release);
        // SAFETY: made by Box::into_raw in new_component and dropped once: the magic is
        // cleared first, so a second free of the same handle is ignored.
        drop(unsafe { Box::from_raw(c.cast::<Component>()) });
    });
}

pub(crate) fn new_state(state: InstanceState) -> *mut c_void {
    Box::into_raw(Box::new(StateBox {
        magic: STATE_MAGIC,
        state,
    }))
    .cast()
}

/// Whether `n` (> 0) elements at `p` can make a slice: non-NULL, aligned, a possible length.
fn sliceable<T>(p: *const T, n: usize) -> bool {
    !p.is_null() && p.is_aligned() && n <= isize::MAX as usize / size_of::<T>().max(1)
}

/// `n` elements at `p`; None for a NULL pointer with n > 0 or an impossible length.
///
/// SAFETY (caller): `p` is NULL or valid for reading `n` elements.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    match n {
        0 => Some(&[]),
        // SAFETY: checked; validity for n elements is the caller's contract.
        _ if sliceable(p, n) => Some(unsafe { std::slice::from_raw_parts(p, n) }),
        _ => None,
    }
}

/// As [`slice`], writable.
///
/// SAFETY (caller): `p` is NULL or valid for writing `n` elements.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    match n {
        0 => Some(&mut []),
        // SAFETY: checked; validity for n elements is the caller's contract.
        _ if sliceable(p, n) => Some(unsafe { std::slice::from_raw_parts_mut(p, n) }),
        _ => None,
    }
}

/// A copy of a C string (invalid UTF-8 replaced); None for NULL.
///
/// SAFETY (caller): `s` is NULL or a NUL-terminated string.
pub(crate) unsafe fn string(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Runs `f` on the instance of `c`, catching any panic; refused (Error, logged, nothing changed)
/// while another call holds the instance.
pub(crate) fn with_instance(
    c: *mut c_void,
    function: &'static str,
    f: impl FnOnce(&mut Instance) -> Status,
) -> c_uint {
    // SAFETY: `c` is, by the FMI contract, NULL or a live handle of this FMU.
    let Some(component) = (unsafe { component(c) }) else {
        return Status::Error.to_c();
    };
    let Some(_entered) = component.busy.enter() else {
        return component.refuse_concurrent(function);
    };
    // SAFETY: this call holds the busy flag until `_entered` drops, after its last use.
    let instance = unsafe { &mut *component.instance.get() };
    instance.set_call(function);
    match panic::catch_unwind(AssertUnwindSafe(|| f(instance))) {
        Ok(status) => status.to_c(),
        Err(payload) => {
            let message = panic_message(&*payload);
            let _ = panic::catch_unwind(AssertUnwindSafe(|| instance.panicked(function, &message)));
            Status::Fatal.to_c()
        }
    }
}

/// Puts a state made by `make` into `*fmu_state`: into the state box already there (FMI 2.0
/// §2.1.8 and FMI 3.0 let an importer pass one back to be overwritten) or a new one.
///
/// SAFETY (caller): `fmu_state` is NULL or a valid `fmi2FMUstate*`.
pub(crate) unsafe fn store_state(
    inst: &mut Instance,
    function: &'static str,
    fmu_state: *mut *mut c_void,
    make: impl FnOnce(&mut Instance) -> Result<InstanceState, Status>,
) -> Status {
    if fmu_state.is_null() || !fmu_state.is_aligned() {
        return inst.null_argument(function, "FMUstate");
    }
    // SAFETY: a valid fmi2FMUstate* by the FMI contract.
    let current = unsafe { *fmu_state };
    // SAFETY: *FMUstate is NULL or a state this FMU returned.
    let existing = unsafe { state_box(current) };
    if !current.is_null() && existing.is_none() {
        return inst.invalid_argument(
            function,
            "*FMUstate is neither NULL nor a state of this FMU",
        );
    }
    let state = match make(inst) {
        Ok(s) => s,
        Err(status) => return status,
    };
    match existing {
        Some(b) => b.state = state,
        // SAFETY: checked non-NULL and aligned above.
        None => unsafe { *fmu_state = new_state(state) },
    }
    Status::Ok
}

/// The serialized bytes of the state behind `fmu_state`, or the refusal.
///
/// SAFETY (caller): `fmu_state` is NULL or a state handle of this FMU.
pub(crate) unsafe fn serialized(
    inst: &mut Instance,
    function: &'static str,
    operation: Operation,
    fmu_state: *mut c_void,
) -> Result<Vec<u8>, Status> {
    // SAFETY: NULL or a state of this FMU (checked by its magic).
    let Some(b) = (unsafe { state_box(fmu_state) }) else {
        return Err(inst.invalid_argument(function, "FMUstate is NULL or not a state of this FMU"));
    };
    inst.serialize(operation, &b.state)
}

/// `SetFMUstate` / `SetFMUState`: the instance takes the state behind `fmu_state`.
///
/// SAFETY (caller): `fmu_state` is NULL or a state handle of this FMU.
pub(crate) unsafe fn restore_state(
    inst: &mut Instance,
    function: &'static str,
    fmu_state: *mut c_void,
) -> Status {
    // SAFETY: NULL or a state this FMU returned (checked by its magic).
    match unsafe { state_box(fmu_state) } {
        Some(b) => inst.set_state(&b.state),
        None => inst.invalid_argument(function, "FMUstate is NULL or not a state of this FMU"),
    }
}

/// `FreeFMUstate` / `FreeFMUState`: frees the state behind `*fmu_state` and sets it to NULL.
///
/// SAFETY (caller): `fmu_state` is NULL or a valid pointer to NULL or a state handle.
pub(crate) unsafe fn free_state(
    inst: &mut Instance,
    function: &'static str,
    fmu_state: *mut *mut c_void,
) -> Status {
    if fmu_state.is_null() || !fmu_state.is_aligned() {
        return inst.null_argument(function, "FMUstate");
    }
    if let Err(status) = inst.state_function(Operation::FreeFMUState) {
        return status;
    }
    // SAFETY: a valid pointer by the FMI contract.
    let current = unsafe { *fmu_state };
    if current.is_null() {
        return Status::Ok;
    }
    // SAFETY: a state this FMU returned (checked by its magic).
    match unsafe { state_box(current) } {
        Some(b) => {
            b.magic = 0;
            // SAFETY: made by Box::into_raw in new_state; freed once (magic cleared, and the
            // handle set to NULL).
            unsafe {
                drop(Box::from_raw(current.cast::<StateBox>()));
                *fmu_state = ptr::null_mut();
            }
            Status::Ok
        }
        None => inst.invalid_argument(function, "*FMUstate is not a state of this FMU"),
    }
}

/// `SerializedFMUstateSize`: the size of the serialized state, through `size`.
///
/// SAFETY (caller): `fmu_state` is NULL or a state handle; `size` NULL or valid for writing.
pub(crate) unsafe fn state_size(
    inst: &mut Instance,
    function: &'static str,
    fmu_state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: NULL or valid for one usize, by the caller's contract.
    let out = arg!(inst, function, unsafe { slice_mut(size, 1) }, "size");
    // SAFETY: forwarded.
    match unsafe { serialized(inst, function, Operation::SerializedFMUStateSize, fmu_state) } {
        Ok(bytes) => {
            out[0] = bytes.len();
            Status::Ok
        }
        Err(status) => status,
    }
}

/// `SerializeFMUstate`: the serialized state into the importer's buffer of `size` bytes.
///
/// SAFETY (caller): `fmu_state` is NULL or a state handle; `buffer` NULL or valid for `size`.
pub(crate) unsafe fn serialize_into(
    inst: &mut Instance,
    function: &'static str,
    fmu_state: *mut c_void,
    buffer: *mut u8,
    size: usize,
) -> Status {
    // SAFETY: forwarded.
    let bytes = match unsafe { serialized(inst, function, Operation::SerializeFMUState, fmu_state) }
    {
        Ok(bytes) => bytes,
        Err(status) => return status,
    };
    if size < bytes.len() {
        let needed = bytes.len();
        return inst.invalid_argument(
            function,
            &format!("the buffer of {size} bytes is too small: the state needs {needed} (its SerializedFMUstateSize)"),
        );
    }
    // SAFETY: valid for `size` >= the state's length, by the caller's contract.
    let out = arg!(
        inst,
        function,
        unsafe { slice_mut(buffer, bytes.len()) },
        "serializedState"
    );
    out.copy_from_slice(&bytes);
    Status::Ok
}

/// `SetDebugLogging` of every shell: the category names as strings, then the instance.
///
/// SAFETY (caller): `categories` is NULL or valid for `n` NUL-terminated strings.
pub(crate) unsafe fn debug_logging(
    inst: &mut Instance,
    function: &'static str,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: forwarded to the caller.
    let list = arg!(
        inst,
        function,
        unsafe { slice(categories, n) },
        "categories"
    );
    let mut names = Vec::with_capacity(list.len());
    for (k, &p) in list.iter().enumerate() {
        // SAFETY: forwarded to the caller.
        match unsafe { string(p) } {
            Some(name) => names.push(name),
            None => return inst.null_argument(function, &format!("categories[{k}]")),
        }
    }
    inst.set_debug_logging(on, &names)
}

/// Exported functions that take an instance handle first and return a status: each is
/// `fn NAME(arguments) |instance, NAME_STRING| body`, run by [`with_instance`]. The first line
/// names the standard's module in `fmi-sys` (`fmi2`, `fmi3`) and the shell's handle and status
/// types; every function is checked against its header signature by [`header_checked`].
macro_rules! exported {
    ($headers:ident: $handle:ty, $status:ty; $(fn $name:ident($($arg:ident: $ty:ty),* $(,)?) |$inst:ident, $f:ident| $body:expr;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: $handle, $($arg: $ty),*) -> $status {
                const $f: &str = stringify!($name);
                $crate::fmi::handles::with_instance(
                    c,
                    $f,
                    |$inst: &mut $crate::fmi::core::instance::Instance| $body,
                )
            }
            $crate::fmi::handles::header_checked!($headers: $name);
        )*
    };
}
pub(crate) use exported;

/// A compile-time check, in test builds (`fmi-sys` is a dev-dependency), that each exported
/// function has exactly the signature of the official headers: bindgen's `fmiXxxTYPE` in
/// `fmi_sys::fmi2` or `fmi_sys::fmi3`. A mismatch in any argument, its order or the result
/// type fails `cargo test` to compile.
macro_rules! header_checked {
    ($headers:ident: $($name:ident),+ $(,)?) => {
        $(
            #[cfg(test)]
            paste::paste! {
                const _: ::fmi_sys::$headers::[<$name TYPE>] = Some($name);
            }
        )+
    };
}
pub(crate) use header_checked;

/// The model-exchange functions that FMI 2.0 and 3.0 share in shape, exported (each standard
/// wants every symbol) and refused with `why`, since the FMU is co-simulation only. The first
/// line names the standard's module in `fmi-sys` and the shell's handle, status, real and
/// boolean types; then each function's name in that standard.
macro_rules! model_exchange_refusals {
    ($headers:ident: $handle:ty, $status:ty, $real:ty, $boolean:ty, $why:expr;
     enter_continuous_time_mode: $enter_continuous_time_mode:ident,
     completed_integrator_step: $completed_integrator_step:ident,
     set_time: $set_time:ident,
     set_continuous_states: $set_continuous_states:ident,
     get_derivatives: $get_derivatives:ident,
     get_event_indicators: $get_event_indicators:ident,
     get_continuous_states: $get_continuous_states:ident,
     get_nominals_of_continuous_states: $get_nominals:ident $(,)?) => {
        $crate::fmi::handles::exported! {
            $headers: $handle, $status;
            fn $enter_continuous_time_mode() |inst, F| inst.unsupported(F, $why);
            fn $completed_integrator_step(
                _no_set_fmu_state_prior_to_current_point: $boolean,
                _enter_event_mode: *mut $boolean,
                _terminate_simulation: *mut $boolean,
            ) |inst, F| inst.unsupported(F, $why);
            fn $set_time(_time: $real) |inst, F| inst.unsupported(F, $why);
            fn $set_continuous_states(_x: *const $real, _nx: usize) |inst, F| inst.unsupported(F, $why);
            fn $get_derivatives(_derivatives: *mut $real, _nx: usize) |inst, F| inst.unsupported(F, $why);
            fn $get_event_indicators(_indicators: *mut $real, _ni: usize) |inst, F| inst.unsupported(F, $why);
            fn $get_continuous_states(_x: *mut $real, _nx: usize) |inst, F| inst.unsupported(F, $why);
            fn $get_nominals(_x_nominal: *mut $real, _nx: usize) |inst, F| inst.unsupported(F, $why);
        }
    };
}
pub(crate) use model_exchange_refusals;

/// The six state functions of a shell, from their names in its standard (FMI 2 writes
/// `FMUstate` and `DeSerialize`, FMI 3 `FMUState` and `Deserialize`), its module in `fmi-sys`
/// and its handle, status, state and byte types.
macro_rules! state_functions {
    ($headers:ident: $handle:ty, $status:ty, $state:ty, $byte:ty;
     $get:ident, $set:ident, $free:ident, $size:ident, $serialize:ident, $deserialize:ident) => {
        $crate::fmi::handles::exported! {
            $headers: $handle, $status;
            fn $get(fmu_state: *mut $state) |inst, F| unsafe {
                $crate::fmi::handles::store_state(inst, F, fmu_state, |i| i.get_state())
            };
            fn $set(fmu_state: $state) |inst, F| unsafe {
                $crate::fmi::handles::restore_state(inst, F, fmu_state)
            };
            fn $free(fmu_state: *mut $state) |inst, F| unsafe {
                $crate::fmi::handles::free_state(inst, F, fmu_state)
            };
            fn $size(fmu_state: $state, size: *mut usize) |inst, F| unsafe {
                $crate::fmi::handles::state_size(inst, F, fmu_state, size)
            };
            fn $serialize(fmu_state: $state, serialized_state: *mut $byte, size: usize) |inst, F| unsafe {
                $crate::fmi::handles::serialize_into(inst, F, fmu_state, serialized_state.cast(), size)
            };
            fn $deserialize(serialized_state: *const $byte, size: usize, fmu_state: *mut $state) |inst, F| {
                // SAFETY: NULL or valid for `size` bytes, by the FMI contract.
                let bytes = $crate::fmi::handles::arg!(inst, F, unsafe {
                    $crate::fmi::handles::slice(serialized_state.cast::<u8>(), size)
                }, "serializedState");
                // SAFETY: *FMUstate is NULL or a state to reuse (as fmpy does).
                unsafe { $crate::fmi::handles::store_state(inst, F, fmu_state, |i| i.deserialize(bytes)) }
            };
        }
    };
}
pub(crate) use state_functions;
