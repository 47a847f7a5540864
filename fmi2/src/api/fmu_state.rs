//! FMU states: get, set and free snapshots, and their serialization (the byte layout is in
//! [`super::serial`]).

use super::boundary::{host_bytes, host_bytes_mut, host_read, host_write, with_instance};
use super::serial::{decode, encode};
use super::{FREED_MAGIC, Fail, Instance, SNAPSHOT_MAGIC, SnapshotBox, err};
use crate::logger::Status;
use crate::state::{Call, Func};
use crate::{Model, sys};

/// fmi2GetFMUstate: a copy of everything needed to continue; reuses `*state` when it is ours.
///
/// # Safety
/// `state` must be null or point to a readable and writable `fmi2FMUstate`.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn get_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `get_fmu_state_as`.
    unsafe { get_fmu_state_as::<M>(Func::GetFMUstate.into(), c, state) }
}

/// [`get_fmu_state`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`get_fmu_state`].
pub(crate) unsafe fn get_fmu_state_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: `state` is null or a readable fmi2FMUstate (this function's contract).
        let existing = unsafe { host_read(state, "FMUstate") }?;
        let snap = inst.cur.clone();
        if !existing.is_null() {
            return replace_snapshot(inst, existing, snap);
        }
        // SAFETY: `state` is non-null (read above) and writable (this function's contract).
        unsafe { store_new_snapshot(inst, state, snap) }
    })
}

/// Box a new FMU state of this instance, record it as live and hand it to the host in `*state`.
///
/// # Safety
/// `state` must be non-null and point to a writable `fmi2FMUstate`.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
unsafe fn store_new_snapshot<M: Model>(
    inst: &mut Instance<M>,
    state: *mut sys::fmi2FMUstate,
    snap: super::Snapshot<M>,
) -> Result<Status, Fail> {
    let p = Box::into_raw(Box::new(SnapshotBox {
        magic: SNAPSHOT_MAGIC,
        snap,
    }));
    inst.live_snapshots.insert(p as usize);
    // SAFETY: the caller guarantees a writable `state`.
    unsafe { host_write(state, "FMUstate", p.cast()) }?;
    Ok(Status::Ok)
}

/// Overwrite an FMU state of this instance in place (fmi2GetFMUstate and fmi2DeSerializeFMUstate
/// with a non-null `*state`, which FMI 2.0 section 2.1.8 allows).
fn replace_snapshot<M: Model>(
    inst: &mut Instance<M>,
    existing: sys::fmi2FMUstate,
    snap: super::Snapshot<M>,
) -> Result<Status, Fail> {
    if !inst.live_snapshots.contains(&(existing as usize)) {
        return err("*FMUstate is neither null nor a state of this instance");
    }
    // SAFETY: the pointer is in this instance's live set, so it is a SnapshotBox<M> that
    // get_fmu_state or deserialize_fmu_state allocated and no free has released; the host does not
    // use a state while it passes it to a call of the same instance (one thread per instance).
    unsafe { (*existing.cast::<SnapshotBox<M>>()).snap = snap };
    Ok(Status::Ok)
}

/// Look up an FMU state of this instance.
pub(super) fn own_snapshot<M: Model>(
    inst: &Instance<M>,
    state: sys::fmi2FMUstate,
) -> Result<&SnapshotBox<M>, Fail> {
    if state.is_null() {
        return err("FMUstate is a null pointer");
    }
    if !inst.live_snapshots.contains(&(state as usize)) {
        return err("FMUstate was not created by this instance, or was already freed");
    }
    // SAFETY: in the live set, hence a SnapshotBox<M> allocated by get_fmu_state or deserialize and
    // not yet freed; only free_fmu_state and free_instance free it, and they need `&mut inst`,
    // which the returned borrow (tied to `inst`) excludes while it lives.
    let b = unsafe { &*state.cast::<SnapshotBox<M>>() };
    if b.magic != SNAPSHOT_MAGIC {
        return err("FMUstate is corrupted");
    }
    Ok(b)
}

/// fmi2SetFMUstate: restore everything, including the state-machine state it was taken in.
///
/// `state` is checked against this instance's live states before it is read.
///
/// # Safety
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn set_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `set_fmu_state_as`.
    unsafe { set_fmu_state_as::<M>(Func::SetFMUstate.into(), c, state) }
}

/// [`set_fmu_state`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`set_fmu_state`].
pub(crate) unsafe fn set_fmu_state_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        let snap = own_snapshot(inst, state)?.snap.clone();
        if snap.interface != inst.cur.interface {
            return err(format!(
                "FMUstate was taken from a {:?} instance; this one is {:?}",
                snap.interface, inst.cur.interface
            ));
        }
        inst.cur = snap;
        Ok(Status::Ok)
    })
}

/// fmi2FreeFMUstate: frees `*state` and sets it to null.
///
/// # Safety
/// `state` must be null or point to a readable and writable `fmi2FMUstate`.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn free_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `free_fmu_state_as`.
    unsafe { free_fmu_state_as::<M>(Func::FreeFMUstate.into(), c, state) }
}

/// [`free_fmu_state`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`free_fmu_state`].
pub(crate) unsafe fn free_fmu_state_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: `state` is null or a readable fmi2FMUstate (this function's contract).
        let p = unsafe { host_read(state, "FMUstate") }?;
        if p.is_null() {
            return Ok(Status::Ok);
        }
        own_snapshot(inst, p)?;
        inst.live_snapshots.remove(&(p as usize));
        // SAFETY: checked to be ours and live, now removed from the set: freed exactly once.
        let mut b = unsafe { Box::from_raw(p.cast::<SnapshotBox<M>>()) };
        b.magic = FREED_MAGIC;
        drop(b);
        // SAFETY: `state` is non-null (read above) and writable (this function's contract).
        unsafe { host_write(state, "FMUstate", std::ptr::null_mut()) }?;
        Ok(Status::Ok)
    })
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// `size` must be null or point to a writable `size_t`.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    size: *mut usize,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `serialized_fmu_state_size_as`.
    unsafe {
        serialized_fmu_state_size_as::<M>(Func::SerializedFMUstateSize.into(), c, state, size)
    }
}

/// [`serialized_fmu_state_size`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`serialized_fmu_state_size`].
pub(crate) unsafe fn serialized_fmu_state_size_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    size: *mut usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        let n = encode(&inst.guid, &own_snapshot(inst, state)?.snap)?.len();
        // SAFETY: `size` is null or a writable size_t (this function's contract).
        unsafe { host_write(size, "size", n) }?;
        Ok(Status::Ok)
    })
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// `out` must be null or hold `size` writable bytes.
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
pub unsafe fn serialize_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    out: *mut sys::fmi2Byte,
    size: usize,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `serialize_fmu_state_as`.
    unsafe { serialize_fmu_state_as::<M>(Func::SerializeFMUstate.into(), c, state, out, size) }
}

/// [`serialize_fmu_state`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`serialize_fmu_state`].
pub(crate) unsafe fn serialize_fmu_state_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    out: *mut sys::fmi2Byte,
    size: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        let b = own_snapshot(inst, state)?;
        let bytes = encode(&inst.guid, &b.snap)?;
        if size < bytes.len() {
            return err(format!(
                "buffer of {size} bytes given, the state needs {} (fmi2SerializedFMUstateSize)",
                bytes.len()
            ));
        }
        // A larger buffer is fine: the bytes past the state are left as they are.
        // SAFETY: `out` is null or holds `size` >= bytes.len() writable bytes (this function's
        // contract; the length was checked above).
        let dest = unsafe { host_bytes_mut(out.cast::<u8>(), bytes.len(), "serializedState") }?;
        dest.copy_from_slice(&bytes);
        Ok(Status::Ok)
    })
}

/// fmi2DeSerializeFMUstate: checks tag, version, GUID and lengths, then creates a new FMU state.
///
/// # Safety
/// `bytes` must be null or hold `size` readable bytes; `state` must be null or point to a readable
/// The host calls an instance from one thread at a time and frees it during no other call on it
/// (FMI 2.0 section 2.1.1; see [`crate::api`]).
/// and writable `fmi2FMUstate`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: sys::fmi2Component,
    bytes: *const sys::fmi2Byte,
    size: usize,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    // SAFETY: the contract of this function is that of `deserialize_fmu_state_as`.
    unsafe {
        deserialize_fmu_state_as::<M>(Func::DeSerializeFMUstate.into(), c, bytes, size, state)
    }
}

/// [`deserialize_fmu_state`] for a function of either standard (`call` names it for the state check and
/// the log).
///
/// # Safety
/// As [`deserialize_fmu_state`].
pub(crate) unsafe fn deserialize_fmu_state_as<M: Model>(
    call: Call,
    c: sys::fmi2Component,
    bytes: *const sys::fmi2Byte,
    size: usize,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, |inst| {
        // SAFETY: `state` is null or a readable fmi2FMUstate (this function's contract).
        let existing = unsafe { host_read(state, "FMUstate") }?;
        // SAFETY: `bytes` is null or holds `size` readable bytes (this function's contract).
        let data = unsafe { host_bytes(bytes.cast::<u8>(), size, "serializedState") }?;
        let snap = decode::<M>(&inst.guid, data)?;
        if !existing.is_null() && inst.live_snapshots.contains(&(existing as usize)) {
            return replace_snapshot(inst, existing, snap);
        }
        // SAFETY: `state` is non-null (read above) and writable (this function's contract).
        unsafe { store_new_snapshot(inst, state, snap) }
    })
}
