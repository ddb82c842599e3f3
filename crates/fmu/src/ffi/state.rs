//! The FMU state functions of the C API: `fmi2Get/Set/FreeFMUstate` and
//! the serialisation (`fmi2SerializedFMUstateSize`, `fmi2SerializeFMUstate`,
//! `fmi2DeSerializeFMUstate`; the layout in [`Snapshot::to_bytes`]).

use std::ffi::{c_char, c_void};

use super::{Status, guard, slice};
use crate::{Error, Snapshot};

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
