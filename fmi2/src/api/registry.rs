//! The registry of live instances: handles are never-reused tokens, looked up before use.

use super::Instance;
use crate::Model;
use std::any::TypeId;
use std::cell::Cell;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// The live instances of this library: the handle given to the host, the instance's
/// address and its model type. The handle is a token that is never reused (not the address, which
/// the allocator may hand to the next instance), so a freed, foreign or made-up `fmi2Component`
/// is looked up, not dereferenced, and gets fmi2Error instead of a crash or another instance. The
/// vector is emptied to no capacity when the last instance goes, so a host that unloads the library
/// leaves no heap memory behind.
pub(super) static LIVE: Mutex<Vec<(usize, usize, TypeId)>> = Mutex::new(Vec::new());

/// The next handle: far from any address a host could make up from a small integer, never 0.
pub(super) static NEXT_HANDLE: std::sync::atomic::AtomicUsize =
    std::sync::atomic::AtomicUsize::new(1);

pub(super) fn live_set() -> std::sync::MutexGuard<'static, Vec<(usize, usize, TypeId)>> {
    LIVE.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Register an instance; returns its handle.
pub(super) fn register<M: Model>(p: usize) -> usize {
    let n = NEXT_HANDLE.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let handle = (0x4649_usize << (usize::BITS - 16)) | (n << 4);
    live_set().push((handle, p, TypeId::of::<M>()));
    handle
}

/// How many instances were ever removed from the registry: a lookup remembered under an older
/// count may name a freed instance and is not used. Written under the registry's lock.
static REMOVALS: AtomicU64 = AtomicU64::new(0);

/// One thread's last successful lookup: (handle, model type, instance address, [`REMOVALS`] then).
type Remembered = Option<(usize, TypeId, usize, u64)>;

thread_local! {
    /// A host steps an instance with a run of calls from one thread (get, set, step, get, ...);
    /// remembering the last lookup spares each call the registry's lock (two atomic operations,
    /// which cost more than the rest of an fmi2GetReal of a few values).
    static LAST: Cell<Remembered> = const { Cell::new(None) };
}

/// The instance behind a handle, if it is a live instance of `M`.
///
/// The remembered lookup is as good as the registry: a handle is never reused, so while nothing
/// was removed since it was remembered, the handle still stands for the same live instance (a
/// concurrent removal of *this* instance would break FMI 2.0 section 2.1.1's rule that no instance
/// is freed during another call on it, the rule the registry relies on as well).
pub(super) fn lookup<M: Model>(handle: usize) -> Option<*mut Instance<M>> {
    let ty = TypeId::of::<M>();
    let removals = REMOVALS.load(Ordering::Acquire);
    if let Some((h, t, p, r)) = LAST.get()
        && h == handle
        && t == ty
        && r == removals
    {
        return Some(p as *mut Instance<M>);
    }
    let set = live_set();
    let p = set.iter().find(|e| e.0 == handle && e.2 == ty)?.1;
    // Read under the lock: no removal can slip between the search and the count remembered.
    LAST.set(Some((handle, ty, p, REMOVALS.load(Ordering::Acquire))));
    Some(p as *mut Instance<M>)
}

/// Remove a handle from the registry; returns the instance it stood for.
pub(super) fn unregister<M: Model>(handle: usize) -> Option<*mut Instance<M>> {
    let mut set = live_set();
    let at = set
        .iter()
        .position(|e| e.0 == handle && e.2 == TypeId::of::<M>())?;
    let (_, p, _) = set.swap_remove(at);
    // Before the instance is freed (by the caller, after this returns): every thread's remembered
    // lookup of it is stale from here on.
    REMOVALS.fetch_add(1, Ordering::AcqRel);
    if set.is_empty() {
        set.shrink_to_fit();
    }
    Some(p as *mut Instance<M>)
}
