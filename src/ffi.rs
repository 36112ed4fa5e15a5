//! Helpers of the two C layers ([`crate::fmi2`], [`crate::fmi3`]): raw pointers from the
//! importer made into slices and strings, with null pointers refused instead of followed,
//! and [`call`], the guarded entry of every function that takes an instance.
//! This file, `fmi2/` and `fmi3/` hold all the `unsafe` code of the crate.

use std::ffi::{c_char, c_void, CStr, CString};

use crate::fmi::{guarded, Component, Refusal, State, Status};

/// `n` elements at `ptr`; `Err` naming `what` when `ptr` is null and `n > 0`.
///
/// # Safety
/// `ptr` must be null or point to `n` valid elements that outlive `'a`.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Refusal> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Refusal::NullArray {
            what: what.to_string(),
            n,
        });
    }
    Ok(std::slice::from_raw_parts(ptr, n))
}

/// Mutable version of [`slice`].
///
/// # Safety
/// As [`slice`], and nothing else may access the elements meanwhile.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Refusal> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(Refusal::NullArray {
            what: what.to_string(),
            n,
        });
    }
    Ok(std::slice::from_raw_parts_mut(ptr, n))
}

/// The C string at `ptr`, or `None` for NULL. Invalid UTF-8 is replaced, not refused.
///
/// # Safety
/// `ptr` must be null or a NUL-terminated string.
pub unsafe fn string(ptr: *const c_char) -> Option<String> {
    (!ptr.is_null()).then(|| CStr::from_ptr(ptr).to_string_lossy().into_owned())
}

/// A C string of `text`, NUL bytes replaced by spaces.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).expect("no NUL left")
}

/// `Err` when `ptr` (an output argument named `what`) is NULL.
pub fn non_null<T>(ptr: *const T, what: &str) -> Result<(), Refusal> {
    if ptr.is_null() {
        Err(Refusal::Null(what.to_string()))
    } else {
        Ok(())
    }
}

/// The FMU states a C layer hands to the importer (`fmi2FMUstate`, `fmi3FMUState`): boxed
/// copies of the core, tagged per layer so that a pointer from elsewhere is refused. `name`
/// is the standard's spelling of the argument, for messages.
pub struct SavedStates {
    pub tag: u64,
    pub name: &'static str,
}

struct SavedState {
    tag: u64,
    instance: crate::fmi::Instance,
}

impl SavedStates {
    /// The core saved in `state`.
    ///
    /// # Safety
    /// `state` must be null or a pointer this layer handed out and has not freed.
    pub unsafe fn saved<'a>(
        &self,
        state: *mut std::ffi::c_void,
    ) -> Result<&'a mut crate::fmi::Instance, Refusal> {
        let saved = state
            .cast::<SavedState>()
            .as_mut()
            .ok_or_else(|| Refusal::Null(self.name.to_string()))?;
        if saved.tag != self.tag {
            return Err(Refusal::ForeignState(self.name.to_string()));
        }
        Ok(&mut saved.instance)
    }

    /// Stores `instance` in `*target`: in the state already there, or in a new one.
    ///
    /// # Safety
    /// `target` must be null or point to a null pointer or a state of this layer.
    pub unsafe fn store(
        &self,
        target: *mut *mut std::ffi::c_void,
        instance: crate::fmi::Instance,
    ) -> Result<(), Refusal> {
        non_null(target, self.name)?;
        if (*target).is_null() {
            let state = Box::new(SavedState {
                tag: self.tag,
                instance,
            });
            *target = Box::into_raw(state).cast();
        } else {
            *self.saved(*target)? = instance;
        }
        Ok(())
    }

    /// Frees `*target` (a null state is fine) and sets it to null.
    ///
    /// # Safety
    /// As [`SavedStates::store`].
    pub unsafe fn free(&self, target: *mut *mut std::ffi::c_void) -> Result<(), Refusal> {
        non_null(target, self.name)?;
        if !(*target).is_null() {
            self.saved(*target)?;
            drop(Box::from_raw((*target).cast::<SavedState>()));
            *target = std::ptr::null_mut();
        }
        Ok(())
    }

    /// Size in bytes of the serialized `state`.
    ///
    /// # Safety
    /// As [`SavedStates::saved`].
    pub unsafe fn serialized_size(&self, state: *mut std::ffi::c_void) -> Result<usize, Refusal> {
        Ok(crate::fmi::snapshot::to_bytes(self.saved(state)?)?.len())
    }

    /// Serializes `state` into the importer's `size` bytes at `buffer`; `size_call` names the
    /// function that tells the size, for the message when the buffer is too small.
    ///
    /// # Safety
    /// As [`SavedStates::saved`], and `buffer` must hold `size` bytes.
    pub unsafe fn serialize_into(
        &self,
        state: *mut std::ffi::c_void,
        buffer: *mut u8,
        size: usize,
        size_call: &str,
    ) -> Result<(), Refusal> {
        let bytes = crate::fmi::snapshot::to_bytes(self.saved(state)?)?;
        if size < bytes.len() {
            return Err(Refusal::BufferTooSmall {
                size,
                needed: bytes.len(),
                size_call: size_call.to_string(),
            });
        }
        slice_mut(buffer, bytes.len(), "serializedState")?.copy_from_slice(&bytes);
        Ok(())
    }
}

/// Runs `body` on the [`Component`] behind `instance` when the call `name` is allowed in its
/// state; otherwise, or when `body` fails, logs why and returns [`Status::Error`]. A panic
/// puts the instance in the Error state. A null `instance` is Error without a log (there is
/// no logger to reach). Each C layer maps the status onto its own codes.
///
/// # Safety
/// `instance` must be null or a `Component` this crate instantiated and not yet freed.
pub unsafe fn call(
    instance: *mut c_void,
    name: &str,
    allowed: &'static [State],
    body: impl FnOnce(&mut Component) -> Result<Status, Refusal>,
) -> Status {
    if instance.is_null() {
        return Status::Error;
    }
    let component = instance.cast::<Component>();
    let result = guarded(|| {
        let component = &mut *component;
        component.check_state(name, allowed)?;
        body(component)
    });
    let component = &mut *component;
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            let state = component.core.state;
            component.log(
                Status::Error,
                &format!("{name} (state {state:?}): {message}"),
            );
            Status::Error
        }
        Err(panic) => {
            component.core.state = State::Error;
            component.log(Status::Error, &format!("{name}: internal error: {panic}"));
            Status::Error
        }
    }
}
