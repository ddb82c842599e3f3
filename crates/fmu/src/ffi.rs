//! The FMI 2.0 co-simulation C API. Every `fmi2*` function only
//! translates pointers and status codes and calls [`Instance`]; every body
//! runs inside [`std::panic::catch_unwind`] (`guard`), so no panic
//! unwinds into the host: it becomes `fmi2Error` and a logged message.
//!
//! The C types are written from the FMI 2.0.4 standard headers
//! (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`, Modelica Association,
//! 2-clause BSD): `fmi2Component` and `fmi2FMUstate` are `void*`,
//! `fmi2ValueReference` is `unsigned int`, `fmi2Real` `double`,
//! `fmi2Integer` and `fmi2Boolean` `int`, `fmi2String` `const char*`,
//! `fmi2Status` an `int` (`fmi2OK` 0, `fmi2Warning` 1, `fmi2Discard` 2,
//! `fmi2Error` 3, `fmi2Fatal` 4, `fmi2Pending` 5).

#![allow(non_snake_case)]

use std::ffi::{CStr, CString, c_char, c_double, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use crate::vars::{Kind, Value, guid};
use crate::{Error, Instance, Snapshot};

type Status = c_int;
const OK: Status = 0;
const WARNING: Status = 1;
const ERROR: Status = 3;

/// `fmi2CallbackLogger` (C-variadic: the message is a printf format).
type Logger = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

/// What an `fmi2Component` points to.
pub(crate) struct Component {
    instance: Instance,
    name: CString,
    logger: Option<Logger>,
    env: *mut c_void,
    logging_on: bool,
    /// The strings of the last `fmi2GetString` (valid until the next call).
    strings: Vec<CString>,
    /// A panic was caught: the instance may be inconsistent until reset.
    poisoned: bool,
    /// Messages logged (kept for the tests when no logger is given).
    #[cfg(test)]
    logged: Vec<String>,
}

/// A C string of `s` (a NUL inside is replaced).
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("no NUL left")
}

impl Component {
    /// Logs through the host's callback: errors and warnings always,
    /// information when logging is on. `%` is escaped: the callback takes a
    /// printf format.
    fn log(&mut self, status: Status, category: &str, message: &str) {
        #[cfg(test)]
        self.logged.push(message.to_string());
        if status < WARNING && !self.logging_on {
            return;
        }
        let Some(logger) = self.logger else { return };
        let (cat, msg) = (c_string(category), c_string(&message.replace('%', "%%")));
        // SAFETY: the host gave this callback in fmi2Instantiate for this
        // instance; every pointer passed is a valid NUL-terminated string
        // that lives across the call, and the format has no conversions.
        unsafe {
            logger(
                self.env,
                self.name.as_ptr(),
                status,
                cat.as_ptr(),
                msg.as_ptr(),
            )
        };
    }
}

/// Runs `f` on the component `c` inside `catch_unwind`: an error is logged
/// and is `fmi2Error`; a panic is logged, poisons the instance and is
/// `fmi2Error`; a null component is `fmi2Error`.
pub(crate) fn guard(
    c: *mut c_void,
    call: &'static str,
    f: impl FnOnce(&mut Component) -> Result<(), Error>,
) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null fmi2Component is the pointer fmi2Instantiate
    // returned (a leaked Box<Component>) and not yet freed; FMI 2.0 forbids
    // calling one instance from two threads at once, so the borrow is unique.
    let comp = unsafe { &mut *(c as *mut Component) };
    let result = catch_unwind(AssertUnwindSafe(|| {
        if comp.poisoned && call != "fmi2Reset" {
            return Err(Error::Argument(
                "the instance failed internally (a panic) before: reset or free it".into(),
            ));
        }
        f(comp)
    }));
    let (status, message) = match result {
        Ok(Ok(())) => return OK,
        Ok(Err(e)) => (ERROR, format!("{call}: {e}")),
        Err(p) => {
            comp.poisoned = true;
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            (
                ERROR,
                format!("{call}: internal error (a panic, caught): {what}"),
            )
        }
    };
    // Logging must not unwind either.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        comp.log(status, "logStatusError", &message)
    }));
    status
}

/// The `n` elements at `p` (none when `n` is 0; a null pointer is an error).
///
/// # Safety
/// `p` points to `n` initialised values that outlive the call.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Error> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Error::Argument(format!("{what} is a null pointer")));
    }
    // SAFETY: the caller's contract above.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice`], writable.
///
/// # Safety
/// `p` points to `n` writable values not aliased during the call.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Error> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Error::Argument(format!("{what} is a null pointer")));
    }
    // SAFETY: the caller's contract above.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string argument as UTF-8 (`None` for a null pointer).
///
/// # Safety
/// `p` is null or a NUL-terminated string that outlives the call.
unsafe fn text<'a>(p: *const c_char, what: &str) -> Result<Option<&'a str>, Error> {
    if p.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller's contract above.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str()
        .map(Some)
        .map_err(|_| Error::Argument(format!("{what} is not UTF-8")))
}

/// The directory of a `file:` URI (`file:///a/b`, `file:/a/b`,
/// `file://localhost/a/b`), percent-decoded.
fn resource_dir(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        // an authority: empty or localhost
        let slash = r.find('/')?;
        match &r[..slash] {
            "" | "localhost" => &r[slash..],
            _ => return None,
        }
    } else {
        rest
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        if bytes[i] == b'%'
            && let Some(b) = hex
        {
            out.push(b);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: a co-simulation instance, or null (logged) when the
/// type or the GUID is not this FMU's.
///
/// # Safety
/// The strings are null or NUL-terminated; `functions` is null or points
/// to the host's callbacks, which outlive the instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> *mut c_void {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the host's contract above.
        let (logger, env) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.component_environment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: as above.
        let name = unsafe { text(instance_name, "instanceName") }
            .ok()
            .flatten()
            .unwrap_or("envsim_fmu")
            .to_string();
        let mut comp = Box::new(Component {
            instance: Instance::new(None),
            name: c_string(&name),
            logger,
            env,
            logging_on: logging_on != 0,
            strings: Vec::new(),
            poisoned: false,
            #[cfg(test)]
            logged: Vec::new(),
        });
        // SAFETY: as above.
        let given = unsafe { text(fmu_guid, "fmuGUID") };
        // SAFETY: as above.
        let location = unsafe { text(resource_location, "fmuResourceLocation") };
        let problem = match (given, &location) {
            _ if fmu_type != 1 => Some(format!(
                "fmuType {fmu_type}: this FMU is for co-simulation (fmi2CoSimulation) only"
            )),
            (Ok(Some(g)), _) if g != guid() => Some(format!(
                "fmuGUID {g:?} is not this binary's {:?}: the description and the binary differ",
                guid()
            )),
            (Ok(None), _) => Some("fmuGUID is a null pointer".into()),
            (Err(e), _) => Some(e.to_string()),
            (_, Err(e)) => Some(e.to_string()),
            _ => None,
        };
        if let Some(p) = problem {
            comp.log(ERROR, "logStatusError", &format!("fmi2Instantiate: {p}"));
            return std::ptr::null_mut();
        }
        let dir = location.ok().flatten().and_then(resource_dir);
        match Instance::open(dir) {
            Ok(i) => comp.instance = i,
            Err(e) => {
                comp.log(ERROR, "logStatusError", &format!("fmi2Instantiate: {e}"));
                return std::ptr::null_mut();
            }
        }
        Box::into_raw(comp) as *mut c_void
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or an instance from [`fmi2Instantiate`], not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the pointer came from Box::into_raw in fmi2Instantiate and
        // the host frees it once.
        drop(unsafe { Box::from_raw(c as *mut Component) });
    }));
}

/// `fmi2SetDebugLogging`: information messages on or off (categories are
/// not told apart).
///
/// # Safety
/// `c` is an instance from [`fmi2Instantiate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    logging_on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> Status {
    guard(c, "fmi2SetDebugLogging", |comp| {
        comp.logging_on = logging_on != 0;
        Ok(())
    })
}

/// `fmi2SetupExperiment`: the start time (tolerance and stop time unused).
///
/// # Safety
/// `c` is an instance from [`fmi2Instantiate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: c_double,
    start_time: c_double,
    _stop_time_defined: c_int,
    _stop_time: c_double,
) -> Status {
    guard(c, "fmi2SetupExperiment", |comp| {
        comp.instance.setup(start_time)
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is an instance from [`fmi2Instantiate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Status {
    guard(c, "fmi2EnterInitializationMode", |comp| {
        comp.instance.enter_initialization()
    })
}

/// `fmi2ExitInitializationMode`: files read, the tyre at rest.
///
/// # Safety
/// `c` is an instance from [`fmi2Instantiate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Status {
    guard(c, "fmi2ExitInitializationMode", |comp| {
        comp.instance.exit_initialization()?;
        comp.log(OK, "logEvents", "initialised: the tyre at rest on the road");
        Ok(())
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is an instance from [`fmi2Instantiate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Status {
    guard(c, "fmi2Terminate", |comp| comp.instance.terminate())
}

/// `fmi2Reset`: the state after instantiation (also clears a caught panic).
///
/// # Safety
/// `c` is an instance from [`fmi2Instantiate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Status {
    guard(c, "fmi2Reset", |comp| {
        comp.instance.reset();
        comp.poisoned = false;
        Ok(())
    })
}

macro_rules! get_set {
    ($get:ident, $set:ident, $ty:ty, $kind:expr, $to:expr, $from:expr) => {
        #[doc = concat!("`", stringify!($get), "`.")]
        ///
        /// # Safety
        /// `c` is an instance; `vr` and `value` point to `nvr` elements.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: *mut c_void,
            vr: *const c_uint,
            nvr: usize,
            value: *mut $ty,
        ) -> Status {
            guard(c, stringify!($get), |comp| {
                // SAFETY: the host's contract above.
                let (vr, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
                for (r, o) in vr.iter().zip(out) {
                    *o = $to(comp.instance.get(*r, $kind)?);
                }
                Ok(())
            })
        }

        #[doc = concat!("`", stringify!($set), "`.")]
        ///
        /// # Safety
        /// `c` is an instance; `vr` and `value` point to `nvr` elements.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: *mut c_void,
            vr: *const c_uint,
            nvr: usize,
            value: *const $ty,
        ) -> Status {
            guard(c, stringify!($set), |comp| {
                // SAFETY: the host's contract above.
                let (vr, vals) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
                for (r, v) in vr.iter().zip(vals) {
                    comp.instance.set(*r, $from(*v))?;
                }
                Ok(())
            })
        }
    };
}

fn real_of(v: &Value) -> f64 {
    match v {
        Value::Real(r) => *r,
        _ => f64::NAN,
    }
}

fn int_of(v: &Value) -> c_int {
    match v {
        Value::Integer(i) => *i,
        _ => 0,
    }
}

fn bool_of(v: &Value) -> c_int {
    match v {
        Value::Boolean(b) => c_int::from(*b),
        _ => 0,
    }
}

get_set!(
    fmi2GetReal,
    fmi2SetReal,
    c_double,
    Kind::Real,
    real_of,
    Value::Real
);
get_set!(
    fmi2GetInteger,
    fmi2SetInteger,
    c_int,
    Kind::Integer,
    int_of,
    Value::Integer
);
get_set!(
    fmi2GetBoolean,
    fmi2SetBoolean,
    c_int,
    Kind::Boolean,
    bool_of,
    |b: c_int| { Value::Boolean(b != 0) }
);

/// `fmi2GetString`: the strings stay valid until the next call on the instance.
///
/// # Safety
/// `c` is an instance; `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *mut *const c_char,
) -> Status {
    guard(c, "fmi2GetString", |comp| {
        // SAFETY: the host's contract above.
        let (vr, out) = unsafe { (slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?) };
        comp.strings.clear();
        for r in vr {
            let s = match comp.instance.get(*r, Kind::String)? {
                Value::String(s) => c_string(s),
                _ => c_string(""),
            };
            comp.strings.push(s);
        }
        for (o, s) in out.iter_mut().zip(&comp.strings) {
            *o = s.as_ptr();
        }
        Ok(())
    })
}

/// `fmi2SetString`.
///
/// # Safety
/// `c` is an instance; `vr` and `value` point to `nvr` elements, each a
/// NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    vr: *const c_uint,
    nvr: usize,
    value: *const *const c_char,
) -> Status {
    guard(c, "fmi2SetString", |comp| {
        // SAFETY: the host's contract above.
        let (vr, vals) = unsafe { (slice(vr, nvr, "vr")?, slice(value, nvr, "value")?) };
        for (r, p) in vr.iter().zip(vals) {
            // SAFETY: each element is a NUL-terminated string (contract).
            let s = unsafe { text(*p, "value")? }
                .ok_or_else(|| Error::Argument("value is a null string".into()))?;
            comp.instance.set(*r, Value::String(s.to_string()))?;
        }
        Ok(())
    })
}

/// `fmi2DoStep`: synchronous (never `fmi2Pending`).
///
/// # Safety
/// `c` is an instance from [`fmi2Instantiate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current: c_double,
    step: c_double,
    _no_set_prior: c_int,
) -> Status {
    guard(c, "fmi2DoStep", |comp| comp.instance.do_step(current, step))
}

/// `fmi2GetFMUstate`: a new saved state, or the given one overwritten.
///
/// # Safety
/// `c` is an instance; `state` points to null or to a state from this function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Status {
    guard(c, "fmi2GetFMUstate", |comp| {
        if state.is_null() {
            return Err(Error::Argument("FMUstate is a null pointer".into()));
        }
        let snap = comp.instance.save();
        // SAFETY: `state` is valid to read and write (contract); a non-null
        // value in it is a Box<Snapshot> this function made.
        unsafe {
            match ((*state) as *mut Snapshot).as_mut() {
                Some(old) => *old = snap,
                None => *state = Box::into_raw(Box::new(snap)) as *mut c_void,
            }
        }
        Ok(())
    })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `c` is an instance; `state` is a state from [`fmi2GetFMUstate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, state: *mut c_void) -> Status {
    guard(c, "fmi2SetFMUstate", |comp| {
        // SAFETY: a non-null state is a live Box<Snapshot> (contract).
        let snap = unsafe { snapshot(state)? };
        comp.instance.restore(snap)
    })
}

/// `fmi2FreeFMUstate`: frees the state and sets it to null.
///
/// # Safety
/// `c` is an instance; `state` points to null or a state from [`fmi2GetFMUstate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, state: *mut *mut c_void) -> Status {
    guard(c, "fmi2FreeFMUstate", |_| {
        if state.is_null() {
            return Ok(());
        }
        // SAFETY: `*state` is null or a Box<Snapshot> from fmi2GetFMUstate,
        // freed once: it is set to null here.
        unsafe {
            if !(*state).is_null() {
                drop(Box::from_raw((*state) as *mut Snapshot));
                *state = std::ptr::null_mut();
            }
        }
        Ok(())
    })
}

/// Refuses a call this FMU does not support, naming it.
fn unsupported(c: *mut c_void, call: &'static str, why: &'static str) -> Status {
    guard(c, call, |_| {
        Err(Error::Argument(format!("not supported: {why}")))
    })
}

/// The saved state at `state` (a live `Box<Snapshot>`; null is an error).
///
/// # Safety
/// `state` is null or a state from [`fmi2GetFMUstate`] or
/// [`fmi2DeSerializeFMUstate`] not yet freed.
unsafe fn snapshot<'a>(state: *mut c_void) -> Result<&'a Snapshot, Error> {
    // SAFETY: the contract above.
    unsafe { (state as *const Snapshot).as_ref() }
        .ok_or_else(|| Error::Argument("FMUstate is a null pointer".into()))
}

/// `fmi2SerializedFMUstateSize`: the size of the serialised `state`
/// (the layout of [`Snapshot::to_bytes`]).
///
/// # Safety
/// `c` is an instance; `state` a saved state; `size` valid to write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    guard(c, "fmi2SerializedFMUstateSize", |_| {
        // SAFETY: the contract.
        let snap = unsafe { snapshot(state)? };
        if size.is_null() {
            return Err(Error::Argument("size is a null pointer".into()));
        }
        // SAFETY: `size` is valid to write (contract), checked non-null.
        unsafe { *size = snap.to_bytes().len() };
        Ok(())
    })
}

/// `fmi2SerializeFMUstate`: writes the serialised `state` into the `size`
/// bytes at `buf` (at least [`fmi2SerializedFMUstateSize`]'s).
///
/// # Safety
/// `c` is an instance; `state` a saved state; `buf` valid to write `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    state: *mut c_void,
    buf: *mut c_char,
    size: usize,
) -> Status {
    guard(c, "fmi2SerializeFMUstate", |_| {
        // SAFETY: the contract.
        let bytes = unsafe { snapshot(state)? }.to_bytes();
        if size < bytes.len() {
            return Err(Error::Argument(format!(
                "the buffer has {size} bytes, the state needs {}",
                bytes.len()
            )));
        }
        if buf.is_null() {
            return Err(Error::Argument("the buffer is a null pointer".into()));
        }
        // SAFETY: `buf` is valid for `size` >= bytes.len() bytes (contract),
        // non-null, and does not overlap the freshly made `bytes`.
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf as *mut u8, bytes.len()) };
        Ok(())
    })
}

/// `fmi2DeSerializeFMUstate`: a saved state from `size` bytes at `buf`
/// (a new one, or the one at `*state` overwritten); a buffer that is not
/// a state of this FMU, short or garbled is `fmi2Error` and logged.
///
/// # Safety
/// `c` is an instance; `buf` points to `size` readable bytes; `state` points
/// to null or to a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    buf: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    guard(c, "fmi2DeSerializeFMUstate", |_| {
        if state.is_null() {
            return Err(Error::Argument("FMUstate is a null pointer".into()));
        }
        // SAFETY: `buf` points to `size` readable bytes (contract).
        let data = unsafe { slice(buf as *const u8, size, "serializedState")? };
        let snap = Snapshot::from_bytes(data)?;
        // SAFETY: `state` is valid to read and write (contract); a non-null
        // value in it is a Box<Snapshot> of this FMU.
        unsafe {
            match ((*state) as *mut Snapshot).as_mut() {
                Some(old) => *old = snap,
                None => *state = Box::into_raw(Box::new(snap)) as *mut c_void,
            }
        }
        Ok(())
    })
}

/// `fmi2GetDirectionalDerivative`: not supported.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _u: *const c_uint,
    _nu: usize,
    _k: *const c_uint,
    _nk: usize,
    _dk: *const c_double,
    _du: *mut c_double,
) -> Status {
    unsupported(
        c,
        "fmi2GetDirectionalDerivative",
        "providesDirectionalDerivative is false",
    )
}

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs` false).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _o: *const c_int,
    _v: *const c_double,
) -> Status {
    unsupported(
        c,
        "fmi2SetRealInputDerivatives",
        "canInterpolateInputs is false",
    )
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder` 0).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _o: *const c_int,
    _v: *mut c_double,
) -> Status {
    unsupported(
        c,
        "fmi2GetRealOutputDerivatives",
        "maxOutputDerivativeOrder is 0",
    )
}

/// `fmi2CancelStep`: not supported (steps are synchronous).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: *mut c_void) -> Status {
    unsupported(c, "fmi2CancelStep", "fmi2DoStep is synchronous")
}

macro_rules! status_query {
    ($name:ident, $ty:ty) => {
        #[doc = concat!("`", stringify!($name), "`: not supported (fmi2DoStep is synchronous).")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(c: *mut c_void, _kind: c_int, _value: *mut $ty) -> Status {
            unsupported(
                c,
                stringify!($name),
                "fmi2DoStep is synchronous, never pending",
            )
        }
    };
}

status_query!(fmi2GetStatus, Status);
status_query!(fmi2GetRealStatus, c_double);
status_query!(fmi2GetIntegerStatus, c_int);
status_query!(fmi2GetBooleanStatus, c_int);
status_query!(fmi2GetStringStatus, *const c_char);

#[cfg(test)]
mod tests {
    use super::*;

    fn component() -> Component {
        Component {
            instance: Instance::new(None),
            name: c_string("t"),
            logger: None,
            env: std::ptr::null_mut(),
            logging_on: false,
            strings: Vec::new(),
            poisoned: false,
            logged: Vec::new(),
        }
    }

    #[test]
    fn a_panic_inside_is_an_error_not_an_unwind() {
        let mut comp = component();
        let p = &mut comp as *mut Component as *mut c_void;
        let status = guard(p, "fmi2DoStep", |_| panic!("boom"));
        assert_eq!(status, ERROR);
        assert!(comp.poisoned);
        assert!(comp.logged[0].contains("internal error (a panic, caught): boom"));
        // poisoned until reset
        assert_eq!(guard(p, "fmi2DoStep", |_| Ok(())), ERROR);
        assert_eq!(
            guard(p, "fmi2Reset", |c| {
                c.poisoned = false;
                Ok(())
            }),
            OK
        );
        assert_eq!(guard(p, "fmi2DoStep", |_| Ok(())), OK);
    }

    #[test]
    fn an_error_is_logged_with_the_call() {
        let mut comp = component();
        let p = &mut comp as *mut Component as *mut c_void;
        // SAFETY: p is a live component for the call.
        let status = unsafe { fmi2DoStep(p, 0.0, -1.0, 0) };
        assert_eq!(status, ERROR);
        assert!(
            comp.logged[0].starts_with("fmi2DoStep: "),
            "{:?}",
            comp.logged
        );
    }

    #[test]
    fn null_component_is_an_error() {
        assert_eq!(guard(std::ptr::null_mut(), "fmi2DoStep", |_| Ok(())), ERROR);
    }

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_dir("file:///tmp/a%20b/res"),
            Some(PathBuf::from("/tmp/a b/res"))
        );
        assert_eq!(resource_dir("file:/tmp/r"), Some(PathBuf::from("/tmp/r")));
        assert_eq!(
            resource_dir("file://localhost/tmp/r"),
            Some(PathBuf::from("/tmp/r"))
        );
        assert_eq!(resource_dir("http://x/r"), None);
    }
}
