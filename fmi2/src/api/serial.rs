//! The byte layout of a serialized FMU state, and the checks a restored state must pass.

use super::{Fail, SERIAL_TAG, SERIAL_VERSION, Snapshot, err};
use crate::Model;
use crate::logger::Status;
use crate::state::{Interface, State};
use crate::vars::{Start, Variables};

pub(super) fn payload_digest(payload: &[u8]) -> [u8; 32] {
    use sha2::Digest;
    sha2::Sha256::digest(payload).into()
}

/// The serialized bytes of a snapshot: tag, layout version, GUID, payload length, SHA-256 of the
/// payload, payload.
pub(super) fn encode<M: Model>(guid: &str, snap: &Snapshot<M>) -> Result<Vec<u8>, Fail> {
    let payload =
        postcard::to_allocvec(snap).or_else(|e| err(format!("cannot serialize state: {e}")))?;
    let mut out = Vec::with_capacity(payload.len() + 96);
    out.extend_from_slice(SERIAL_TAG);
    out.extend_from_slice(&SERIAL_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload_digest(&payload));
    out.extend_from_slice(&payload);
    Ok(out)
}

pub(super) fn decode<M: Model>(guid: &str, bytes: &[u8]) -> Result<Snapshot<M>, Fail> {
    let mut at = 0usize;
    let mut take = |n: usize, what: &str| -> Result<&[u8], Fail> {
        let s = bytes.get(at..at.saturating_add(n)).ok_or_else(|| {
            Fail(
                Status::Error,
                format!("serialized state ends inside the {what}"),
            )
        })?;
        at += n;
        Ok(s)
    };
    if take(8, "tag")? != SERIAL_TAG {
        return err("serialized state does not start with the FMI2RSST tag");
    }
    let mut u32b = [0u8; 4];
    u32b.copy_from_slice(take(4, "version")?);
    let version = u32::from_le_bytes(u32b);
    if version != SERIAL_VERSION {
        return err(format!(
            "serialized state has layout version {version}, this FMU reads version {SERIAL_VERSION}"
        ));
    }
    u32b.copy_from_slice(take(4, "GUID length")?);
    let glen = u32::from_le_bytes(u32b) as usize;
    let g = take(glen, "GUID")?;
    if g != guid.as_bytes() {
        return err(format!(
            "serialized state belongs to GUID \"{}\", this FMU is \"{guid}\"",
            String::from_utf8_lossy(g)
        ));
    }
    let mut u64b = [0u8; 8];
    u64b.copy_from_slice(take(8, "payload length")?);
    let plen = usize::try_from(u64::from_le_bytes(u64b)).unwrap_or(usize::MAX);
    let mut digest = [0u8; 32];
    digest.copy_from_slice(take(32, "checksum")?);
    let payload = take(plen, "payload")?;
    // Bytes after the payload are ignored: a host may pass the (larger) buffer it serialized into.
    if payload_digest(payload) != digest {
        return err(
            "serialized state is corrupted: its SHA-256 checksum does not match the payload",
        );
    }
    let snap: Snapshot<M> = postcard::from_bytes(payload)
        .or_else(|e| err(format!("serialized state payload is malformed: {e}")))?;
    let n = M::Var::ALL.len();
    let v = &snap.values;
    if v.reals.len() != n || v.integers.len() != n || v.booleans.len() != n || v.strings.len() != n
    {
        return err(format!(
            "serialized state holds {} variables, this FMU has {n}",
            v.reals.len()
        ));
    }
    // A well-formed state must also be one the FMU could have been in: finite values and times,
    // and whatever the model checks of its own state (a quaternion's norm, say).
    if let Some(i) = v.reals.iter().position(|x| !x.is_finite()) {
        return err(format!(
            "serialized state holds a non-finite value for \"{}\"",
            M::Var::ALL[i].def().name
        ));
    }
    let times = [
        ("time", snap.time),
        ("start time", snap.start_time),
        ("last successful time", snap.last_successful_time),
        ("stop time", snap.stop_time.unwrap_or(0.0)),
        ("tolerance", snap.tolerance.unwrap_or(0.0)),
    ];
    if let Some((what, x)) = times.iter().find(|(_, x)| !x.is_finite()) {
        return err(format!("serialized state holds a non-finite {what} ({x})"));
    }
    // The clock runs from fmi2ExitInitializationMode on; before that only the stop is checked.
    let stepping = matches!(
        snap.state,
        State::StepComplete | State::StepFailed | State::Terminated
    );
    let ordered =
        snap.start_time <= snap.last_successful_time && snap.last_successful_time <= snap.time;
    if (stepping && !ordered) || snap.stop_time.is_some_and(|s| s < snap.start_time) {
        return err(format!(
            "serialized state holds times out of order (start {}, last successful {}, now {}, stop {:?})",
            snap.start_time, snap.last_successful_time, snap.time, snap.stop_time
        ));
    }
    let own_states = match snap.interface {
        Interface::CoSimulation => {
            !matches!(snap.state, State::EventMode | State::ContinuousTimeMode)
        }
        Interface::ModelExchange => !matches!(
            snap.state,
            State::StepComplete | State::StepFailed | State::StepInProgress | State::StepCanceled
        ),
    };
    if !own_states {
        return err(format!(
            "serialized state is in state {:?}, which a {:?} instance has not",
            snap.state, snap.interface
        ));
    }
    if matches!(
        snap.state,
        State::Fatal | State::StepInProgress | State::StepCanceled
    ) {
        return err(format!(
            "serialized state is in state {:?}, which no saved state can be in",
            snap.state
        ));
    }
    for (k, var) in M::Var::ALL.iter().enumerate() {
        let d = var.def();
        let x = match d.start {
            Start::Real(_) => v.reals[k],
            Start::Integer(_) => f64::from(v.integers[k]),
            _ => continue,
        };
        if d.min.is_some_and(|m| x < m) || d.max.is_some_and(|m| x > m) {
            return err(format!(
                "serialized state holds \"{}\" = {x}, outside [{:?}, {:?}]",
                d.name, d.min, d.max
            ));
        }
    }
    snap.model.check_state().or_else(|e| {
        err(format!(
            "serialized state is not a valid state of this model: {e}"
        ))
    })?;
    Ok(snap)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::Instance;
    use crate::description::tests::{PVar, Probe};
    use std::ffi::CString;

    const GUID: &str = "{probe}";

    /// A state the probe could be in after a few steps.
    fn stepping() -> Snapshot<Probe> {
        let mut s = Instance::<Probe>::initial_snapshot(Interface::CoSimulation);
        s.state = State::StepComplete;
        (s.start_time, s.last_successful_time, s.time, s.stop_time) = (1.0, 2.0, 2.0, Some(5.0));
        s
    }

    fn decoded(s: &Snapshot<Probe>) -> Result<(), String> {
        let bytes = encode(GUID, s).map_err(|Fail(_, m)| m)?;
        decode::<Probe>(GUID, &bytes)
            .map(|_| ())
            .map_err(|Fail(_, m)| m)
    }

    #[test]
    fn a_state_the_fmu_could_be_in_comes_back_whole() {
        let mut s = stepping();
        s.values.reals[PVar::K.vr() as usize] = 10.0; // on its maximum
        s.values.integers[PVar::Count.vr() as usize] = 9; // on its maximum
        s.values.strings[PVar::Label.vr() as usize] = CString::new("kept").unwrap_or_default();
        let bytes = encode(GUID, &s).map_err(|Fail(_, m)| m).expect("encoded");
        let back = decode::<Probe>(GUID, &bytes)
            .map_err(|Fail(_, m)| m)
            .expect("decoded");
        assert_eq!(back.values, s.values);
        assert_eq!(
            encode(GUID, &back)
                .map_err(|Fail(_, m)| m)
                .expect("encoded again"),
            bytes
        );
        // Before initialization ends the clock is not checked, only the stop.
        let mut early = Instance::<Probe>::initial_snapshot(Interface::CoSimulation);
        (
            early.start_time,
            early.last_successful_time,
            early.time,
            early.stop_time,
        ) = (3.0, 0.0, 1.0, Some(3.0));
        assert_eq!(
            decoded(&early),
            Ok(()),
            "a stop equal to the start is a valid stop"
        );
    }

    #[test]
    fn every_array_must_have_one_entry_per_variable() {
        for which in 0..4 {
            let mut s = stepping();
            match which {
                0 => drop(s.values.reals.pop()),
                1 => drop(s.values.integers.pop()),
                2 => drop(s.values.booleans.pop()),
                _ => drop(s.values.strings.pop()),
            }
            let e = decoded(&s).expect_err("short array");
            assert!(
                e.starts_with("serialized state holds ") && e.ends_with("this FMU has 10"),
                "{which}: {e}"
            );
        }
    }

    #[test]
    fn times_must_be_in_the_order_the_clock_makes_them() {
        let cases: [(f64, f64, f64, Option<f64>, bool); 6] = [
            // start, last successful, now, stop, accepted
            (1.0, 2.0, 2.0, Some(5.0), true),
            (1.0, 1.0, 1.0, None, true),
            (3.0, 2.0, 4.0, None, false), // last successful before the start
            (1.0, 3.0, 2.0, None, false), // last successful after now
            (1.0, 2.0, 2.0, Some(0.5), false), // stop before the start
            (1.0, 1.0, 1.0, Some(1.0), true), // stop on the start
        ];
        for (start, last, now, stop, ok) in cases {
            let mut s = stepping();
            (s.start_time, s.last_successful_time, s.time, s.stop_time) = (start, last, now, stop);
            let got = decoded(&s);
            assert_eq!(got.is_ok(), ok, "{start} {last} {now} {stop:?}: {got:?}");
            if !ok {
                assert!(
                    got.unwrap_err()
                        .starts_with("serialized state holds times out of order")
                );
            }
        }
        let mut s = stepping();
        s.stop_time = Some(0.5);
        s.state = State::Instantiated;
        assert!(decoded(&s).is_err(), "the stop is checked in every state");
    }

    #[test]
    fn values_outside_their_bounds_are_refused_for_reals_and_integers() {
        let mut s = stepping();
        s.values.reals[PVar::K.vr() as usize] = 10.5;
        assert_eq!(
            decoded(&s),
            Err("serialized state holds \"k\" = 10.5, outside [Some(0.0), Some(10.0)]".into())
        );
        let mut s = stepping();
        s.values.reals[PVar::K.vr() as usize] = -0.5;
        assert!(decoded(&s).is_err());
        let mut s = stepping();
        s.values.integers[PVar::Count.vr() as usize] = 10;
        assert_eq!(
            decoded(&s),
            Err("serialized state holds \"count\" = 10, outside [Some(1.0), Some(9.0)]".into())
        );
        let mut s = stepping();
        s.values.reals[PVar::Gain.vr() as usize] = f64::NAN;
        assert_eq!(
            decoded(&s),
            Err("serialized state holds a non-finite value for \"gain\"".into())
        );
        for state in [State::Fatal, State::StepInProgress, State::StepCanceled] {
            let mut s = stepping();
            s.state = state;
            assert!(
                decoded(&s)
                    .expect_err("no saved state is in it")
                    .contains("which no saved state can be in")
            );
        }
    }
}
