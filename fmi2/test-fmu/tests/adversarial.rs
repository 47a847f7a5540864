//! What an adversarial host finds, as regression tests through the C ABI of the
//! Oscillator's shared library. Non-finite values are never returned with fmi2OK, corrupted
//! serialized states are refused, freed and foreign handles get fmi2Error instead of a crash, and
//! the smaller points (time tolerance, buffer size, instance name, '#' in log text).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use fmi2::sys;
use sha2::Digest;
use std::ffi::CString;
use std::ptr::{null, null_mut};

const X: u32 = 1;
const V: u32 = 2;
const ENERGY: u32 = 3;
const K: u32 = 6;
const X0: u32 = 8;

fn fmu() -> Fmu {
    Fmu::load(&library_path())
}

#[test]
fn foreign_and_freed_handles_are_refused_not_dereferenced() {
    let f = fmu();
    let bogus = 0x1000 as sys::fmi2Component;
    let mut x = 0.0;
    // SAFETY: the handles are not instances; the registry of live instances makes every call on them
    // a defined fmi2Error, never a dereference of the bogus pointer.
    unsafe {
        assert_eq!((f.fmi2DoStep)(bogus, 0.0, 0.1, 1), ERROR);
        assert_eq!((f.fmi2GetReal)(bogus, &X, 1, &mut x), ERROR);
        assert_eq!((f.fmi2Terminate)(bogus), ERROR);
        (f.fmi2FreeInstance)(bogus);
    }
    // A freed instance: its handle is refused by every later call, a second free is harmless, and a
    // live instance beside it is untouched.
    let live = Inst::new(&f, "beside_the_freed_one");
    live.init();
    let cb = Box::new(callbacks());
    let g = CString::new(guid()).unwrap();
    // SAFETY: valid strings and callbacks.
    let c = unsafe { (f.fmi2Instantiate)(c"freed".as_ptr(), 1, g.as_ptr(), null(), &*cb, 0, 0) };
    assert!(!c.is_null());
    // SAFETY: `c` is live for the first calls; after fmi2FreeInstance it is a stale handle, which is
    // what is being tested.
    unsafe {
        assert_eq!((f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        (f.fmi2FreeInstance)(c);
        assert_eq!((f.fmi2DoStep)(c, 0.0, 0.1, 1), ERROR);
        assert_eq!((f.fmi2GetReal)(c, &X, 1, &mut x), ERROR);
        assert_eq!((f.fmi2EnterInitializationMode)(c), ERROR);
        (f.fmi2FreeInstance)(c);
    }
    assert_eq!(live.step(0.0, 0.1), OK);
}

#[test]
fn non_finite_outputs_are_never_returned_with_ok() {
    let f = fmu();
    // The reproducer, x0 = 1e154, is now outside the declared range of x0; a stiffness of
    // 1e300 is inside that of k (unbounded above), and the energy k x0²/2 overflows to inf.
    let i = Inst::new(&f, "huge_x0");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.set_reals(&[X0], &[1e154]), ERROR);
    assert!(i.last_log().contains("above its maximum"), "{:?}", i.log());
    // SAFETY: live instance (fmi2Reset leaves the error state).
    assert_eq!(unsafe { (f.fmi2Reset)(i.c) }, OK);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.set_reals(&[K, X0], &[1e300, 1e6]), OK);
    assert_eq!(i.enter(), OK);
    let (s, v) = i.get_reals(&[ENERGY]);
    assert_eq!(s, ERROR, "energy {v:?} returned with status {s}");
    assert!(i.last_log().contains("\"energy\" = inf"), "{:?}", i.log());
    drop(i);
    // Exit from initialization refuses the same state, with the reason.
    let i = Inst::new(&f, "huge_x0_exit");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.set_reals(&[K, X0], &[1e300, 1e6]), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.exit(), ERROR);
    assert!(i.last_log().contains("fmi2ExitInitializationMode"));
    assert!(i.last_log().contains("non-finite"), "{:?}", i.log());
    // And in the error state that follows, fmi2GetReal (allowed there, for diagnosis) still gives
    // no non-finite value with fmi2OK; finite ones it does give.
    let (s, _) = i.get_reals(&[ENERGY]);
    assert_eq!(s, ERROR);
    let (s, v) = i.get_reals(&[X0]);
    assert_eq!((s, v[0]), (OK, 1e6));
}

/// Serialize the instance's current state.
fn serialized(i: &Inst) -> Vec<u8> {
    let f = i.fmu;
    let mut st: sys::fmi2FMUstate = null_mut();
    let mut size = 0;
    // SAFETY: valid out pointers and a buffer of the reported size.
    unsafe {
        assert_eq!((f.fmi2GetFMUstate)(i.c, &mut st), OK);
        assert_eq!((f.fmi2SerializedFMUstateSize)(i.c, st, &mut size), OK);
        let mut buf = vec![0u8; size];
        assert_eq!(
            (f.fmi2SerializeFMUstate)(i.c, st, buf.as_mut_ptr().cast(), size),
            OK
        );
        assert_eq!((f.fmi2FreeFMUstate)(i.c, &mut st), OK);
        buf
    }
}

fn deserialize(i: &Inst, bytes: &[u8]) -> sys::fmi2Status {
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: a buffer of the given length and a valid out pointer; the state, if any, is freed.
    unsafe {
        let s = (i.fmu.fmi2DeSerializeFMUstate)(i.c, bytes.as_ptr().cast(), bytes.len(), &mut st);
        if !st.is_null() {
            assert_eq!((i.fmu.fmi2FreeFMUstate)(i.c, &mut st), OK);
        }
        s
    }
}

/// Offset of the payload and of its checksum in a serialized state (tag, version, GUID length,
/// GUID, payload length, SHA-256, payload).
fn layout(bytes: &[u8]) -> (usize, usize) {
    let glen = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let digest_at = 16 + glen + 8;
    (digest_at + 32, digest_at)
}

#[test]
fn corrupted_serialized_states_are_refused() {
    let f = fmu();
    let i = Inst::new(&f, "corrupt");
    i.init();
    for k in 0..10 {
        assert_eq!(i.step(k as f64 * 0.1, 0.1), OK);
    }
    let good = serialized(&i);
    assert_eq!(deserialize(&i, &good), OK);
    let (payload_at, digest_at) = layout(&good);
    // Every single-bit flip in the payload or its checksum is refused by the checksum.
    for at in payload_at.min(digest_at)..good.len() {
        let mut bad = good.clone();
        bad[at] ^= 0x10;
        assert_eq!(deserialize(&i, &bad), ERROR, "flip at byte {at} accepted");
    }
    assert!(i.last_log().contains("checksum"), "{:?}", i.log());
    // A payload with a NaN written into it and a matching checksum (a host that recomputes it) is
    // refused by the validation of the restored state.
    let (_, v) = i.get_reals(&[X, V]);
    let needle = v[0].to_le_bytes();
    let at = good[payload_at..]
        .windows(8)
        .position(|w| w == needle)
        .expect("x in the payload")
        + payload_at;
    let mut bad = good.clone();
    bad[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    let digest: [u8; 32] = sha2::Sha256::digest(&bad[payload_at..]).into();
    bad[digest_at..digest_at + 32].copy_from_slice(&digest);
    assert_eq!(deserialize(&i, &bad), ERROR);
    assert!(i.last_log().contains("non-finite"), "{:?}", i.log());
    // The instance is unharmed by all of it: the good state still restores and steps.
    assert_eq!(deserialize(&i, &good), OK);
}

#[test]
fn a_larger_serialization_buffer_is_accepted() {
    let f = fmu();
    let i = Inst::new(&f, "big_buffer");
    i.init();
    let exact = serialized(&i);
    let mut st: sys::fmi2FMUstate = null_mut();
    let mut buf = vec![0xAAu8; exact.len() + 100];
    // SAFETY: a buffer at least as large as the size passed.
    unsafe {
        assert_eq!((f.fmi2GetFMUstate)(i.c, &mut st), OK);
        assert_eq!(
            (f.fmi2SerializeFMUstate)(i.c, st, buf.as_mut_ptr().cast(), buf.len()),
            OK
        );
        // One byte short is still refused, and leaves the instance usable.
        assert_eq!(
            (f.fmi2SerializeFMUstate)(i.c, st, buf.as_mut_ptr().cast(), exact.len() - 1),
            ERROR
        );
    }
    assert_eq!(&buf[..exact.len()], &exact[..]);
    assert!(buf[exact.len()..].iter().all(|&b| b == 0xAA));
}

#[test]
fn the_communication_point_tolerance_is_tied_to_the_step() {
    let f = fmu();
    let i = Inst::new(&f, "late_clock");
    assert_eq!(i.setup(1e9, Some(1e9 + 10.0)), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.exit(), OK);
    // At t = 1e9 a point 0.9 s (450 steps of 2 ms) off, and a step ending 0.9 s past the stop time,
    // were accepted by a tolerance relative to |t| alone.
    assert_eq!(i.step(1e9 + 0.9, 0.002), ERROR);
    assert!(i.last_log().contains("does not match"), "{:?}", i.log());
    let j = Inst::new(&f, "late_stop");
    assert_eq!(j.setup(1e9, Some(1e9 + 0.002)), OK);
    assert_eq!(j.enter(), OK);
    assert_eq!(j.exit(), OK);
    assert_eq!(j.step(1e9, 0.9), ERROR);
    assert!(j.last_log().contains("passes the stop time"));
    // A host that adds up its steps in floating point is still accepted.
    let k = Inst::new(&f, "float_clock");
    assert_eq!(k.setup(1e9, None), OK);
    assert_eq!(k.enter(), OK);
    assert_eq!(k.exit(), OK);
    let mut t = 1e9;
    for _ in 0..1000 {
        assert_eq!(k.step(t, 0.002), OK, "t = {t}");
        t += 0.002;
    }
}

#[test]
fn instance_names_and_log_text_are_reported_faithfully() {
    let f = fmu();
    let cb = callbacks();
    let g = CString::new(guid()).unwrap();
    // A name that is not UTF-8 is refused for what it is.
    let name = [0xffu8, 0xfe, b'x', 0];
    // SAFETY: a NUL-terminated byte string, valid callbacks.
    let c = unsafe { (f.fmi2Instantiate)(name.as_ptr().cast(), 1, g.as_ptr(), null(), &cb, 0, 0) };
    assert!(c.is_null());
    let log = messages("");
    assert!(
        log.iter()
            .any(|m| m.contains("instanceName is not valid UTF-8")),
        "{log:?}"
    );
    // A '#' in user text is written as "##" (in FMI 2.0 logging '#' starts a value reference).
    // SAFETY: valid strings and callbacks.
    let c =
        unsafe { (f.fmi2Instantiate)(c"hash".as_ptr(), 1, c"{#12#}".as_ptr(), null(), &cb, 0, 0) };
    assert!(c.is_null());
    let log = messages("hash");
    assert!(log.iter().any(|m| m.contains("\"{##12##}\"")), "{log:?}");
}

#[test]
fn a_stale_handle_never_reaches_the_next_instance() {
    // The allocator may give the next instance the memory of a freed one; handles are tokens that
    // are never reused, so the stale handle is still refused and the new instance is untouched.
    let f = fmu();
    let cb = Box::new(callbacks());
    let g = CString::new(guid()).unwrap();
    // SAFETY: valid strings and callbacks; `old` is used after its free on purpose.
    unsafe {
        let inst = f.fmi2Instantiate;
        let old = inst(c"old".as_ptr(), 1, g.as_ptr(), null(), &*cb, 0, 0);
        (f.fmi2FreeInstance)(old);
        let new = inst(c"new".as_ptr(), 1, g.as_ptr(), null(), &*cb, 0, 0);
        assert!(!new.is_null());
        assert_ne!(old, new, "a handle was reused");
        assert_eq!((f.fmi2SetupExperiment)(old, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!((f.fmi2SetupExperiment)(new, 0, 0.0, 0.0, 0, 0.0), OK);
        (f.fmi2FreeInstance)(new);
    }
}

/// postcard's encoding of an i32: zigzag, then a LEB128 varint.
fn varint_i32(x: i32) -> Vec<u8> {
    let mut z = ((x << 1) ^ (x >> 31)) as u32;
    let mut out = vec![];
    loop {
        let b = (z & 0x7f) as u8;
        z >>= 7;
        if z == 0 {
            out.push(b);
            return out;
        }
        out.push(b | 0x80);
    }
}

#[test]
fn a_restored_state_must_be_one_the_fmu_could_be_in() {
    const SUBSTEPS: u32 = 10;
    let f = fmu();
    let i = Inst::new(&f, "restore_checks");
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.set_ints(&[SUBSTEPS], &[12345]), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.exit(), OK);
    // No step yet: the output `steps` (the sub-steps taken) would hold 12345 too.
    let good = serialized(&i);
    let (payload_at, digest_at) = layout(&good);
    // With trailing bytes (a host passing its larger buffer back) the state still restores.
    let mut long = good.clone();
    long.extend_from_slice(&[0u8; 64]);
    assert_eq!(deserialize(&i, &long), OK);
    // substeps = 10^6, above its declared maximum of 100000 (each step would loop that often), with
    // the lengths and the checksum recomputed as a forger would: refused.
    let needle = varint_i32(12345);
    let at = good[payload_at..]
        .windows(needle.len())
        .position(|w| w == needle)
        .expect("substeps in the payload")
        + payload_at;
    let mut bad = good.clone();
    bad.splice(at..at + needle.len(), varint_i32(1_000_000));
    let plen = (bad.len() - payload_at) as u64;
    bad[digest_at - 8..digest_at].copy_from_slice(&plen.to_le_bytes());
    let digest: [u8; 32] = sha2::Sha256::digest(&bad[payload_at..]).into();
    bad[digest_at..digest_at + 32].copy_from_slice(&digest);
    assert_eq!(deserialize(&i, &bad), ERROR);
    assert!(
        i.last_log().contains("\"substeps\" = 1000000, outside"),
        "{:?}",
        i.log()
    );
}

/// Every getter and setter refuses a value reference of another type, before it reads or writes
/// anything, and says which variable and which type: one case per function and wrong type (each
/// on a fresh instance, since an fmi2Error leaves the instance in the error state).
#[test]
fn every_getter_and_setter_refuses_a_variable_of_another_type() {
    let f = fmu();
    // (variable, its name) of each type: Real, Integer, Boolean, String.
    let of_type = [
        (FORCE, "force"),
        (FAULT, "fault"),
        (DAMPING_ON, "damping_on"),
        (LABEL, "label"),
    ];
    let type_names = ["Real", "Integer", "Boolean", "String"];
    for (t, want) in type_names.iter().enumerate() {
        for (u, &(vr, name)) in of_type.iter().enumerate() {
            for setter in [false, true] {
                let i = Inst::new(&f, "types");
                i.init();
                let vrs = [vr];
                let mut real = [0.0];
                let mut int = [0];
                let mut boolean = [0];
                let mut string: [sys::fmi2String; 1] = [null()];
                let text = CString::new("x").unwrap();
                // SAFETY: one-element arrays for one value reference; the instance is live.
                let status = unsafe {
                    match (t, setter) {
                        (0, false) => (f.fmi2GetReal)(i.c, vrs.as_ptr(), 1, real.as_mut_ptr()),
                        (0, true) => (f.fmi2SetReal)(i.c, vrs.as_ptr(), 1, [1.0].as_ptr()),
                        (1, false) => (f.fmi2GetInteger)(i.c, vrs.as_ptr(), 1, int.as_mut_ptr()),
                        (1, true) => (f.fmi2SetInteger)(i.c, vrs.as_ptr(), 1, [1].as_ptr()),
                        (2, false) => {
                            (f.fmi2GetBoolean)(i.c, vrs.as_ptr(), 1, boolean.as_mut_ptr())
                        }
                        (2, true) => (f.fmi2SetBoolean)(i.c, vrs.as_ptr(), 1, [1].as_ptr()),
                        (_, false) => (f.fmi2GetString)(i.c, vrs.as_ptr(), 1, string.as_mut_ptr()),
                        (_, true) => {
                            (f.fmi2SetString)(i.c, vrs.as_ptr(), 1, [text.as_ptr()].as_ptr())
                        }
                    }
                };
                let what = format!(
                    "{name} through fmi2{}{want}",
                    if setter { "Set" } else { "Get" }
                );
                if u == t {
                    assert_eq!(status, OK, "{what}: its own type");
                    continue;
                }
                assert_eq!(status, ERROR, "{what}");
                let expected = format!("value reference {vr} (\"{name}\") is not of type {want}");
                assert!(i.last_log().contains(&expected), "{what}: {:?}", i.log());
                assert_eq!(
                    (real, int, boolean),
                    ([0.0], [0], [0]),
                    "{what}: nothing written"
                );
                assert!(string[0].is_null(), "{what}: nothing written");
            }
        }
    }
}

/// Handles carry a tag in their high bits: the same number without its tag is not an instance.
#[test]
fn a_handle_without_its_tag_is_not_an_instance() {
    let f = fmu();
    let i = Inst::new(&f, "tagged");
    i.init();
    let untagged = ((i.c as usize) & ((1usize << (usize::BITS - 16)) - 1)) as sys::fmi2Component;
    assert_ne!(untagged, i.c, "the handle has a tag");
    // SAFETY: a number that is not a live handle: refused by the registry, never dereferenced.
    assert_eq!(unsafe { (f.fmi2DoStep)(untagged, 0.0, 0.1, 1) }, ERROR);
    assert_eq!(i.step(0.0, 0.1), OK);
}
