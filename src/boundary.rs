//! What the FMI 2.0 and FMI 3.0 C boundaries share: the registry of live instances, the one
//! guarded way into an instance (`with_instance`: pointer check, call log, call-sequence check,
//! all-or-nothing on refusal, no panic across the boundary), C arrays and strings, and the FMU
//! states with their handles. Together with `fmi2/functions.rs` and `fmi3/functions.rs` this is
//! the only place of the crate with `unsafe` code.

use crate::companions::{Companion, Kind, KINDS};
use crate::instance::{refuse, Answer, Core, Instance, Outcome, Refusal, Saved, Saves, Snapshot, Status};
use crate::table::Table;
use std::collections::{HashMap, HashSet};
use std::ffi::{c_char, c_void, CStr, CString};
use std::hash::{BuildHasherDefault, Hasher};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// An instance pointer as both standards pass it (fmi2Component, fmi3Instance).
pub type Handle = *mut c_void;

/// Addresses of the live instances. This is the one piece of process-wide state: it holds no
/// model data, only which instance pointers are ours and alive, so that a stale or foreign
/// pointer (a second free, a call after it, an FMI 2.0 pointer handed to nothing) is refused
/// instead of dereferenced.
static LIVE: Mutex<Option<HashSet<usize, BuildHasherDefault<AddressHasher>>>> = Mutex::new(None);

/// The hash of an instance address for [`LIVE`]: every call looks its pointer up there, and
/// std's SipHash (built against adversarial keys, which addresses the allocator hands out are
/// not) cost more than the rest of a Model Exchange evaluation's boundary (issue 21). Boxes are
/// 8-aligned, so the low bits carry nothing; a Fibonacci multiply spreads the rest.
#[derive(Default)]
struct AddressHasher(u64);

impl Hasher for AddressHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        }
    }
    fn write_usize(&mut self, address: usize) {
        self.0 = ((address as u64) >> 3).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

fn registry<R>(f: impl FnOnce(&mut HashSet<usize, BuildHasherDefault<AddressHasher>>) -> R) -> R {
    let mut guard = LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    f(guard.get_or_insert_with(HashSet::default))
}

/// The instance most recently found in [`LIVE`]: a tool calls the same instance over and over
/// (a solver's SetTime, SetContinuousStates, GetDerivatives for every f), and this spares those
/// calls the lock and the lookup. [`free`] clears it, under the registry's lock, before the
/// instance is dropped, so it only ever names a live instance; it can become stale only if an
/// instance is freed while another thread is inside a call on it, which the standards forbid
/// (FMI 2.0.4 section 2.1.5, FMI 3.0.2 section 2.2.4).
static LAST_LIVE: AtomicUsize = AtomicUsize::new(0);

#[inline]
pub fn is_live(c: Handle) -> bool {
    !c.is_null() && (LAST_LIVE.load(Ordering::Acquire) == c as usize || is_registered(c))
}

#[inline(never)]
fn is_registered(c: Handle) -> bool {
    registry(|set| {
        let live = set.contains(&(c as usize));
        if live {
            LAST_LIVE.store(c as usize, Ordering::Release);
        }
        live
    })
}

/// An instance as the importer holds it: the vibration table or one of its companions (the same
/// library answers every model identifier of the plant; fmiXInstantiate picks the model by the
/// GUID / instantiation token of the archive it was loaded from). Both run the one generic
/// instance; the enum only says which model's copy of it.
#[allow(clippy::large_enum_variant)] // boxed once per instance; a second box would cost every call
pub enum Live {
    Table(Instance<Table>),
    Companion(Instance<Companion>),
}

impl Live {
    /// Name, standard and logger, whichever model.
    pub fn core(&self) -> &Core {
        match self {
            Live::Table(i) => &i.core,
            Live::Companion(i) => &i.core,
        }
    }

    /// The instance of the model whose GUID (FMI 3.0: instantiation token) is `guid`: the table
    /// or one of its companions; the refusal, with the core to log it through, for any other.
    pub fn for_guid(guid: &str, core: Core, model_exchange: bool) -> Result<Live, (Core, String)> {
        use crate::table::variables;
        if guid == variables::guid() {
            return Ok(Live::Table(Instance::new(core, Table::default(), model_exchange)));
        }
        match Kind::by_guid(guid) {
            Some(kind) => Ok(Live::Companion(Instance::new(core, Companion::new(kind), model_exchange))),
            None => {
                let known: Vec<String> =
                    std::iter::once(format!("{} {}", variables::MODEL_IDENTIFIER, variables::guid()))
                        .chain(KINDS.iter().map(|k| format!("{} {}", k.model().interface().identifier, k.guid())))
                        .collect();
                let message =
                    format!("{guid} does not match the GUID of any model of this library ({})", known.join(", "));
                Err((core, message))
            }
        }
    }
}

/// The number of continuous states of the live instance behind `c` (0 for any other pointer),
/// for a boundary that sizes Model Exchange's vectors itself (the WebAssembly one: WIT's lists
/// carry their lengths).
#[cfg(target_arch = "wasm32")]
pub fn states_of(c: Handle) -> usize {
    if !is_live(c) {
        return 0;
    }
    // SAFETY: `c` is in the registry, so it is a live `Box<Live>`; read only.
    match unsafe { &*(c as *const Live) } {
        Live::Table(i) => i.n_states(),
        Live::Companion(i) => i.n_states(),
    }
}

/// A standard's rules where the standards differ on a call that did not succeed: the status of
/// a rejected value, and what a failed step answers and leaves behind (its message may grow by
/// what the standard tells the importer to do next).
pub trait Standard {
    /// The status of [`Outcome::Rejected`] (nothing is changed either way).
    const REJECTED: Status;
    fn failed_step<M: Saves>(instance: &mut Instance<M>, before: Option<&Snapshot<M>>, refusal: &mut Refusal)
        -> Status;
}

/// The status a refused call answers under standard `S`, and what becomes of the instance: a
/// refusal undoes whatever the call changed (to `before`, where the entry kept a copy); a warning
/// changes nothing; a failed step is the standard's.
fn settle<S: Standard, M: Saves>(
    instance: &mut Instance<M>,
    before: Option<&Snapshot<M>>,
    refusal: &mut Refusal,
) -> Status {
    match refusal.outcome {
        Outcome::Status(Status::Warning) => Status::Warning,
        Outcome::Status(status) => {
            undo(instance, before);
            status
        }
        Outcome::Rejected => {
            undo(instance, before);
            S::REJECTED
        }
        Outcome::StepFailed => S::failed_step(instance, before, refusal),
    }
}

/// Undo a refused call: put the instance back where it was before (a call that refuses before it
/// changes anything keeps no copy, and needs none).
pub fn undo<M: Saves>(instance: &mut Instance<M>, before: Option<&Snapshot<M>>) {
    if let Some(before) = before {
        instance.rollback(*before);
    }
}

/// Hand a new instance to the importer.
pub fn register(instance: Live) -> Handle {
    let ptr = Box::into_raw(Box::new(instance)) as Handle;
    registry(|set| set.insert(ptr as usize));
    ptr
}

/// Free the instance behind `c` (and every FMU state it made); a null, stale or foreign pointer
/// is ignored. Allowed in every state, Fatal too, so that nothing leaks.
pub fn free(c: Handle, function: &str) {
    let removed = !c.is_null()
        && registry(|set| {
            let _ = LAST_LIVE.compare_exchange(c as usize, 0, Ordering::AcqRel, Ordering::Relaxed);
            set.remove(&(c as usize))
        });
    if removed {
        // SAFETY: it was in the registry, so it is our Box<Live>, now removed: dropped once.
        let instance = unsafe { Box::from_raw(c as *mut Live) };
        instance.core().log_call(|| function.to_string());
        free_states_of(c);
        let _ = catch_unwind(AssertUnwindSafe(move || drop(instance)));
    }
}

/// Run `body` on the instance behind `c` if the call is allowed in its state, under the rules
/// of standard `S` (a [`Standard`]): `dispatch_with!(S, checkpoint, c, function, mask, args, |inst|
/// body)`. Each C boundary wraps it as its own `with_instance!` and `with_instance_checked_first!`.
/// `args` describes the call's arguments for category logCalls: `format_args!` only records
/// references, so a call costs nothing extra while the category is off. The answer converts into
/// the caller's status type (fmi2Status, fmi3Status). The body is written once against the
/// generic [`Instance`] and compiled for each model type, so each runs statically dispatched.
macro_rules! dispatch_with {
    ($standard:ty, $checkpoint:literal, $c:expr, $function:expr, $mask:expr, $args:expr, |$inst:pat_param| $body:expr $(,)?) => {
        $crate::boundary::dispatch::<$standard, _, $checkpoint>(
            $c,
            $function,
            $mask,
            $args,
            |$inst: &mut $crate::instance::Instance<$crate::table::Table>| $body,
            |$inst: &mut $crate::instance::Instance<$crate::companions::Companion>| $body,
        )
    };
}
pub(crate) use dispatch_with;

/// The entry behind `dispatch_with!`: the pointer check, then the body for the instance's model.
/// `CHECKPOINT`: keep a copy of the instance to undo a refusal; false for a body that refuses
/// before it changes anything (it checks all its arguments first) and changes neither the
/// parameters nor the inputs: Model Exchange's per-evaluation calls (set time, set states, get
/// states or derivatives), which a tool's own solver makes for every f, and the getters, which a
/// master calls after every step. Such a call needs no copy, and keeps the instance's cached
/// derivatives, which every other call drops (issue 21).
#[inline(always)]
pub fn dispatch<S: Standard, R: From<Status>, const CHECKPOINT: bool>(
    c: Handle,
    function: &str,
    mask: u32,
    args: std::fmt::Arguments,
    table: impl FnOnce(&mut Instance<Table>) -> Answer,
    companion: impl FnOnce(&mut Instance<Companion>) -> Answer,
) -> R {
    if !is_live(c) {
        // No instance, so no logger to tell: the status is all we can give.
        return R::from(Status::Error);
    }
    // SAFETY: `c` is in the registry, so it is a live `Box<Live>` made by an instantiate
    // function; the importer uses each instance from one thread at a time (FMI 2.0.4 section
    // 2.1.5, FMI 3.0.2 section 2.2.4).
    let live = unsafe { &mut *(c as *mut Live) };
    R::from(match live {
        Live::Table(instance) => guarded::<S, _, CHECKPOINT>(instance, function, mask, args, table),
        Live::Companion(instance) => guarded::<S, _, CHECKPOINT>(instance, function, mask, args, companion),
    })
}

#[inline(always)]
fn guarded<S: Standard, M: Saves, const CHECKPOINT: bool>(
    instance: &mut Instance<M>,
    function: &str,
    mask: u32,
    args: std::fmt::Arguments,
    body: impl FnOnce(&mut Instance<M>) -> Answer,
) -> Status {
    instance.core.log_call(|| format!("{function}({args})"));
    if let Err(refusal) = instance.check_state(function, mask) {
        instance.core.log_status(function, Status::Error, &refusal.message);
        return Status::Error;
    }
    // A refused call changes nothing unless its standard says otherwise (FMI 2.0's failed step
    // moves to Step Failed): whatever the body did before it found the reason to refuse is
    // undone by the standard's `settle`, for every function at once. Only the entry that keeps
    // a copy holds one on its stack.
    if CHECKPOINT {
        let before = instance.checkpoint();
        run::<S, M>(instance, function, Some(&before), body)
    } else {
        run::<S, M>(instance, function, None, body)
    }
}

#[inline(always)]
fn run<S: Standard, M: Saves>(
    instance: &mut Instance<M>,
    function: &str,
    before: Option<&Snapshot<M>>,
    body: impl FnOnce(&mut Instance<M>) -> Answer,
) -> Status {
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(Ok(())) => Status::Ok,
        Ok(Err(refusal)) => refused::<S, M>(instance, function, before, refusal),
        Err(panic) => panicked(instance, function, panic),
    }
}

/// A refused call, settled by its standard and logged (off the path of a call that succeeds).
#[cold]
#[inline(never)]
fn refused<S: Standard, M: Saves>(
    instance: &mut Instance<M>,
    function: &str,
    before: Option<&Snapshot<M>>,
    mut refusal: Refusal,
) -> Status {
    let status = settle::<S, M>(instance, before, &mut refusal);
    instance.core.log_status(function, status, &refusal.message);
    status
}

/// A panic in a body: the instance is Fatal, the panic's message logged.
#[cold]
#[inline(never)]
fn panicked<M: Saves>(instance: &mut Instance<M>, function: &str, panic: Box<dyn std::any::Any + Send>) -> Status {
    let what = panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    instance.make_fatal();
    instance.core.log(Status::Fatal, "logStatusError", &format!("{function}: internal error: {what}"));
    Status::Fatal
}

/// Run an instantiate function's body without letting a panic cross the boundary.
pub fn instantiating(body: impl FnOnce() -> Handle) -> Handle {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(std::ptr::null_mut())
}

/// What both standards' instantiate functions do once their arguments are read: refuse (NULL,
/// with `function: reason` logged through `core`) for the standard's own `refusal` or a missing
/// or unknown `token` (its argument's name in `token_name`), else register the instance of the
/// model the token names.
pub fn instantiate(
    core: Core,
    function: &str,
    refusal: Option<String>,
    token: Option<String>,
    token_name: &str,
    model_exchange: bool,
) -> Handle {
    let fail = |core: &Core, message: String| {
        core.log(Status::Error, "logStatusError", &format!("{function}: {message}"));
        std::ptr::null_mut()
    };
    if let Some(reason) = refusal {
        return fail(&core, reason);
    }
    let Some(token) = token else { return fail(&core, format!("{token_name} is a null pointer")) };
    match Live::for_guid(&token, core, model_exchange) {
        Ok(instance) => {
            let core = instance.core();
            core.log_call(|| format!("{function}: {}", core.name));
            register(instance)
        }
        Err((core, message)) => fail(&core, format!("{token_name} {message}")),
    }
}

// ---- C arrays and strings -----------------------------------------------------------------

/// A slice from a C array; None when the pointer is null but elements are expected.
///
/// # Safety
/// `ptr` must point to `n` valid elements when it is not null.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-null and, by the caller's contract, n elements long.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As for [`slice`], for writing.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-null and, by the caller's contract, n elements long.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

pub fn null_argument<T>(name: &str) -> Answer<T> {
    refuse(format!("argument {name} is a null pointer"))
}

/// Refuse a null pointer given for argument `name`.
pub fn non_null<T>(ptr: *const T, name: &str) -> Answer {
    if ptr.is_null() {
        null_argument(name)
    } else {
        Ok(())
    }
}

/// The argument `name` as a slice of `n` elements, or the refusal that names it as null.
///
/// # Safety
/// As for [`slice`].
pub unsafe fn arg<'a, T>(ptr: *const T, n: usize, name: &str) -> Answer<&'a [T]> {
    // SAFETY: the caller's contract.
    unsafe { slice(ptr, n) }.map_or_else(|| null_argument(name), Ok)
}

/// # Safety
/// As for [`slice_mut`].
pub unsafe fn arg_mut<'a, T>(ptr: *mut T, n: usize, name: &str) -> Answer<&'a mut [T]> {
    // SAFETY: the caller's contract.
    unsafe { slice_mut(ptr, n) }.map_or_else(|| null_argument(name), Ok)
}

/// # Safety
/// `s` is null or a NUL-terminated string.
pub unsafe fn string(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-null NUL-terminated string from the importer.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

/// A C string for a callback: interior NULs become spaces.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// The categories of fmiXSetDebugLogging as strings.
///
/// # Safety
/// `categories` points to `n` entries when not null, each null or a C string.
pub unsafe fn categories(categories: *const *const c_char, n: usize) -> Answer<Vec<String>> {
    // SAFETY: n entries by the standard's contract.
    let list = unsafe { arg(categories, n, "categories") }?;
    let mut names = vec![];
    for &p in list {
        // SAFETY: each entry null or a C string.
        match unsafe { string(p) } {
            Some(s) => names.push(s),
            None => return null_argument("categories[i]"),
        }
    }
    Ok(names)
}

/// An importer's array for the call log: its elements, or NULL.
pub struct Shown<'a, T>(pub Option<&'a [T]>);

impl<T: std::fmt::Debug> std::fmt::Display for Shown<'_, T> {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self.0 {
            Some(items) => write!(f, "{items:?}"),
            None => f.write_str("NULL"),
        }
    }
}

// ---- FMU states ---------------------------------------------------------------------------

/// The six FMU-state functions of a standard, which both standards define alike (FMI 2.0.4
/// section 2.1.8, FMI 3.0.2 section 2.2.6.4) on the handles below: `fmu_state_functions!(
/// instance type, state type, byte type, status type, the standard's word for a state in the
/// call log, its check of a state before it is set; the six names)`, expanded in each boundary.
macro_rules! fmu_state_functions {
    ($instance:ty, $state:ty, $byte:ty, $status:ty, $word:literal, $admit:expr;
     $get:ident, $set:ident, $free:ident, $size:ident, $serialize:ident, $deserialize:ident) => {
        /// # Safety
        /// `state` points to an FMU-state slot.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $get(c: $instance, state: *mut $state) -> $status {
            let args = format_args!(concat!($word, " slot = {:?}"), state);
            with_instance!(c, stringify!($get), masks::FMU_STATE, args, |inst| {
                // SAFETY: the slot as the importer gave it.
                unsafe { $crate::boundary::get_state(c, inst, state, stringify!($get)) }
            })
        }

        /// # Safety
        /// `state` is any value; it is looked up, never dereferenced.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $set(c: $instance, state: $state) -> $status {
            let args = format_args!(concat!($word, " = {:?}"), state);
            with_instance!(c, stringify!($set), masks::FMU_STATE, args, |inst| {
                $crate::boundary::set_state(inst, state, $admit)
            })
        }

        /// # Safety
        /// `state` points to an FMU-state slot.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $free(c: $instance, state: *mut $state) -> $status {
            let args = format_args!(concat!($word, " slot = {:?}"), state);
            with_instance!(c, stringify!($free), masks::FMU_STATE, args, |inst| {
                // SAFETY: the slot as the importer gave it.
                unsafe { $crate::boundary::free_state(c, inst, state, stringify!($free)) }
            })
        }

        /// # Safety
        /// `size` points to a writable size; `state` as for the set function.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $size(c: $instance, state: $state, size: *mut usize) -> $status {
            let args = format_args!(concat!($word, " = {:?}"), state);
            with_instance!(c, stringify!($size), masks::FMU_STATE, args, |inst| {
                // SAFETY: the pointer as the importer gave it.
                unsafe { $crate::boundary::serialized_size(inst, state, size) }
            })
        }

        /// # Safety
        /// `bytes` points to `size` writable bytes; `state` as for the set function.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $serialize(c: $instance, state: $state, bytes: *mut $byte, size: usize) -> $status {
            let args = format_args!(concat!($word, " = {:?}, size = {}"), state, size);
            with_instance!(c, stringify!($serialize), masks::FMU_STATE, args, |inst| {
                // SAFETY: size bytes, by the standard's contract.
                unsafe { $crate::boundary::serialize_state(inst, state, bytes as *mut u8, size, stringify!($size)) }
            })
        }

        /// # Safety
        /// `bytes` points to `size` bytes; `state` points to a state slot.
        #[cfg_attr(not(target_arch = "wasm32"), no_mangle)]
        pub unsafe extern "C" fn $deserialize(
            c: $instance,
            bytes: *const $byte,
            size: usize,
            state: *mut $state,
        ) -> $status {
            let args = format_args!(concat!("size = {}, ", $word, " slot = {:?}"), size, state);
            with_instance!(c, stringify!($deserialize), masks::FMU_STATE, args, |inst| {
                let name = stringify!($deserialize);
                // SAFETY: size bytes and a slot, by the standard's contract.
                unsafe { $crate::boundary::deserialize_state(c, inst, bytes as *const u8, size, state, name) }
            })
        }
    };
}
pub(crate) use fmu_state_functions;

/// The live FMU states, by handle. A handle given to the importer is a number, not an address:
/// it is never dereferenced, only looked up here, so a stale (freed) or foreign handle is simply
/// not found and answered with Error. Handles come from a counter and are never reused in the
/// process; they sit above 2^62, where no user-space pointer lives on the 64-bit targets, so a
/// stray pointer cannot pass for one. Each state records the instance that made it; an
/// instance's states are freed with it. Both standards' states live here, with the same rules.
struct StateRegistry {
    next: u64,
    live: HashMap<usize, (usize, Saved)>,
}

static STATES: Mutex<Option<StateRegistry>> = Mutex::new(None);

const HANDLE_BASE: u64 = 0x4000_0000_0000_0000;

fn states_registry<R>(f: impl FnOnce(&mut StateRegistry) -> R) -> R {
    let mut guard = STATES.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    f(guard.get_or_insert_with(|| StateRegistry { next: 0, live: HashMap::new() }))
}

/// The state behind a live handle, for an instance of model `M`.
fn saved<M: Saves>(handle: *mut c_void) -> Answer<Snapshot<M>> {
    non_null(handle, "FMUState")?;
    match states_registry(|r| r.live.get(&(handle as usize)).map(|(_, s)| s.downcast_ref::<Snapshot<M>>().copied())) {
        None => refuse("FMUState is not a live state of this FMU (freed, or not made by it)"),
        Some(None) => refuse("the FMU state was made by an instance of another model"),
        Some(Some(snapshot)) => Ok(snapshot),
    }
}

/// Store `snapshot` for instance `owner`: in the state `*slot` when that is a live state of the
/// same instance (the importer hands one back for re-use, FMI 2.0.4 section 2.1.8, FMI 3.0.2
/// section 2.2.6.4), else in a new state whose handle goes to `*slot`. Whatever else the slot held
/// is never dereferenced.
fn store<M: Saves>(owner: Handle, slot: &mut *mut c_void, snapshot: Snapshot<M>) {
    states_registry(|r| {
        if let Some((state_owner, saved)) = r.live.get_mut(&(*slot as usize)) {
            // The same instance, so the same model type: copied in place, nothing allocated.
            if let Some(snap) = saved.downcast_mut::<Snapshot<M>>().filter(|_| *state_owner == owner as usize) {
                *snap = snapshot;
                return;
            }
        }
        r.next += 1;
        let handle = (HANDLE_BASE + r.next) as usize;
        r.live.insert(handle, (owner as usize, Box::new(snapshot)));
        *slot = handle as *mut c_void;
    })
}

/// Free every state instance `owner` made (when it is freed).
fn free_states_of(owner: Handle) {
    states_registry(|r| r.live.retain(|_, (state_owner, _)| *state_owner != owner as usize));
}

/// The state-slot argument of Get, Free and DeSerialize as the importer passed it: the address
/// of its state variable, as both standards say (`fmi2FMUstate*`, `fmi3FMUState*`), or a state
/// handle itself where its address belongs. fmusim 0.0.39 does the latter in every FreeFMUState
/// call (Reference-FMUs v0.0.39, fmusim/FMIUtil.c lines 630, 635, 703, 705: `FMI2FreeFMUstate(S,
/// FMUState)` with `void* FMUState`), and following it as an address would crash the host.
/// Our handles lie in [2^62, 2^63), where no user-space address lives on the 64-bit targets
/// (x86-64 and aarch64 user space ends below 2^57), so the mistake is recognised safely.
enum Slot<'a> {
    Address(&'a mut *mut c_void),
    Handle(usize),
}

/// # Safety
/// `slot` is non-null and either a state handle's value or the address of a state variable.
unsafe fn slot<'a>(slot: *mut *mut c_void) -> Slot<'a> {
    let value = slot as usize as u64;
    if (HANDLE_BASE..2 * HANDLE_BASE).contains(&value) {
        Slot::Handle(slot as usize)
    } else {
        // SAFETY: not a handle, so, by the caller's contract, the importer's state variable.
        Slot::Address(unsafe { &mut *slot })
    }
}

/// The live state `handle` of instance `owner`, for a handle passed where its address belongs;
/// the warning that tolerates the mistake names `function`'s argument as the standard has it.
fn own_handle<M: Saves>(inst: &Instance<M>, owner: Handle, handle: usize, function: &str, done: &str) -> Answer {
    let known = states_registry(|r| r.live.get(&handle).map(|(state_owner, _)| *state_owner == owner as usize));
    match known {
        None => refuse(format!(
            "the FMUState argument {handle:#x} is a state handle, not the address of a state variable, \
             and no live state of this FMU: nothing done"
        )),
        Some(false) => refuse(format!(
            "the FMUState argument {handle:#x} is a state handle, not the address of a state variable, \
             and the state belongs to another instance: nothing done"
        )),
        Some(true) => {
            inst.core.log(
                Status::Warning,
                "logStatusWarning",
                &format!(
                    "{function}: the FMUState argument {handle:#x} is the state handle itself, not the \
                     address of the variable that holds it (FMI 2.0.4 section 2.1.8, FMI 3.0.2 section \
                     2.2.6.4: a pointer to the state); {done}, and the importer's variable is left as it was"
                ),
            );
            Ok(())
        }
    }
}

/// fmiXGetFMUState.
///
/// # Safety
/// `slot` is null, a state handle, or points to a state slot.
pub unsafe fn get_state<M: Saves>(c: Handle, inst: &Instance<M>, slot: *mut *mut c_void, function: &str) -> Answer {
    non_null(slot, "FMUState")?;
    // SAFETY: non-null, by the caller's contract.
    unsafe { store_in_slot(c, inst, slot, inst.now, function) }
}

/// Store `snapshot` for Get and DeSerialize where the importer's slot says: in the state its
/// variable holds (or a new one), or, for a handle passed where its address belongs, in the
/// state that handle names.
///
/// # Safety
/// As for [`slot`].
unsafe fn store_in_slot<M: Saves>(
    c: Handle,
    inst: &Instance<M>,
    slot: *mut *mut c_void,
    snapshot: Snapshot<M>,
    function: &str,
) -> Answer {
    // SAFETY: by the caller's contract; the slot's value is read, never followed.
    match unsafe { self::slot(slot) } {
        Slot::Address(slot) => store(c, slot, snapshot),
        Slot::Handle(handle) => {
            own_handle(inst, c, handle, function, "stored the state in the state it names")?;
            store(c, &mut (handle as *mut c_void), snapshot);
        }
    }
    Ok(())
}

/// fmiXSetFMUState; `admit` refuses a call-sequence state the standard cannot restore.
pub fn set_state<M: Saves>(inst: &mut Instance<M>, handle: *mut c_void, admit: impl Fn(u32) -> Answer) -> Answer {
    let snapshot = saved::<M>(handle)?;
    admit(snapshot.state)?;
    inst.restore(&snapshot)
}

/// fmiXFreeFMUState.
///
/// # Safety
/// `slot` is null, a state handle, or points to a state slot.
pub unsafe fn free_state<M: Saves>(c: Handle, inst: &Instance<M>, slot: *mut *mut c_void, function: &str) -> Answer {
    non_null(slot, "FMUState")?;
    // SAFETY: non-null, by the caller's contract.
    let slot = match unsafe { self::slot(slot) } {
        Slot::Address(slot) => slot,
        Slot::Handle(handle) => {
            own_handle(inst, c, handle, function, "freed the state it names")?;
            states_registry(|r| r.live.remove(&handle));
            return Ok(());
        }
    };
    if slot.is_null() {
        // FMI 2.0.4 section 2.1.8, FMI 3.0.2 section 2.2.6.4: a null state is ignored.
        return Ok(());
    }
    let handle = *slot as usize;
    states_registry(|r| match r.live.get(&handle) {
        None => refuse("FMUState is not a live state of this FMU (freed already, or not made by it)"),
        Some((owner, _)) if *owner != c as usize => refuse("FMUState belongs to another instance"),
        Some(_) => {
            r.live.remove(&handle);
            Ok(())
        }
    })?;
    *slot = std::ptr::null_mut();
    Ok(())
}

/// fmiXSerializedFMUStateSize.
///
/// # Safety
/// `size` is null or points to a writable size.
pub unsafe fn serialized_size<M: Saves>(_: &Instance<M>, handle: *mut c_void, size: *mut usize) -> Answer {
    non_null(size, "size")?;
    let snapshot = saved::<M>(handle)?;
    // SAFETY: non-null pointer to the importer's variable.
    unsafe { *size = crate::instance::saved::serialize(&snapshot).len() };
    Ok(())
}

/// fmiXSerializeFMUState; `size_function` names the standard's size inquiry for the message.
///
/// # Safety
/// `bytes` points to `size` writable bytes when not null.
pub unsafe fn serialize_state<M: Saves>(
    _: &Instance<M>,
    handle: *mut c_void,
    bytes: *mut u8,
    size: usize,
    size_function: &str,
) -> Answer {
    let data = crate::instance::saved::serialize(&saved::<M>(handle)?);
    if size != data.len() {
        return refuse(format!("size = {size}, but the serialized state has {} bytes ({size_function})", data.len()));
    }
    // SAFETY: size bytes, by the standard's contract.
    let out = unsafe { arg_mut(bytes, size, "serializedState") }?;
    out.copy_from_slice(&data);
    Ok(())
}

/// fmiXDeserializeFMUState.
///
/// # Safety
/// `bytes` points to `size` bytes when not null; `slot` is null, a state handle, or points to a
/// state slot.
pub unsafe fn deserialize_state<M: Saves>(
    c: Handle,
    inst: &Instance<M>,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
    function: &str,
) -> Answer {
    non_null(slot, "FMUState")?;
    // SAFETY: size bytes, by the standard's contract.
    let data = unsafe { arg(bytes, size, "serializedState") }?;
    let snapshot = inst.deserialize(data)?;
    // SAFETY: non-null, by the caller's contract.
    unsafe { store_in_slot(c, inst, slot, snapshot, function) }
}

/// Refusal for a function whose subject the FMU does not have (String, Binary, clock, ... variables):
/// the arrays must be there, and any value reference is unknown.
pub fn none_of_these(what: &str, vrs: Option<&[u32]>, values_given: bool) -> Answer {
    let Some(vrs) = vrs else { return null_argument("valueReferences") };
    if !values_given {
        return null_argument("values");
    }
    match vrs.first() {
        Some(v) => refuse(format!("unknown {what} value reference {v}: this FMU has no {what} variables")),
        None => Ok(()),
    }
}
