//! The registry of live instances: handles are never-reused tokens, looked up before use.

use super::Instance;
use crate::Model;
use std::any::TypeId;
use std::sync::Mutex;

/// The live instances of this library (issue 18): the handle given to the host, the instance's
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

/// The instance behind a handle, if it is a live instance of `M`.
pub(super) fn lookup<M: Model>(handle: usize) -> Option<*mut Instance<M>> {
    live_set()
        .iter()
        .find(|e| e.0 == handle && e.2 == TypeId::of::<M>())
        .map(|e| e.1 as *mut Instance<M>)
}

/// Remove a handle from the registry; returns the instance it stood for.
pub(super) fn unregister<M: Model>(handle: usize) -> Option<*mut Instance<M>> {
    let mut set = live_set();
    let at = set
        .iter()
        .position(|e| e.0 == handle && e.2 == TypeId::of::<M>())?;
    let (_, p, _) = set.swap_remove(at);
    if set.is_empty() {
        set.shrink_to_fit();
    }
    Some(p as *mut Instance<M>)
}
