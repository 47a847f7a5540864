//! The plant's external environment inputs, at zero, change nothing. The closed loops of
//! both cases with all three controllers, and a free flight across the surface with every one of
//! the 16 combinations of the environment switches, hashed sample by sample (FNV-1a over the bits
//! of every state and command value), against the hashes printed by the code before the inputs
//! existed (commit fc01a87, `Input { thrust, torque }`; x86_64 Linux). The closed loops run the
//! controller with the gains of that code (`gains_before`: the defaults were later retuned: the observer, K_z,
//! the attitude filter's rate law and the adaptation's leak), so that what is compared is the plant.
//!
//! The hashes hold for the C library they were printed with (glibc's exp, sin, pow on x86_64
//! Linux); another platform's libm differs in the last bits, so the test is built there only.
#![cfg(all(target_os = "linux", target_arch = "x86_64"))]

use control::Gains;
use control::params::{Algorithm, AttitudeFilter};
use control::sim::{Case, Scenario, simulate};
use dynamics::{Input, Params, State, Switches, advance};
use nalgebra::Vector3;

fn fnv(h: &mut u64, x: f64) {
    for b in x.to_bits().to_le_bytes() {
        *h ^= u64::from(b);
        *h = h.wrapping_mul(0x0000_0100_0000_01B3);
    }
}

const FNV_START: u64 = 0xcbf2_9ce4_8422_2325;

fn hash_state(h: &mut u64, s: &State) {
    for x in
        s.p.iter()
            .chain(s.q.iter())
            .chain(s.v.iter())
            .chain(s.w.iter())
    {
        fnv(h, *x);
    }
}

/// The controller's defaults before the retuning for holding points (docs/deviations.md, 4, 8, 9).
fn gains_before() -> Gains {
    let defaults = Gains::default();
    Gains {
        l1: 8.0,
        l2: 40.0,
        k: [defaults.k[0], defaults.k[1], 2.0],
        rho_leak_lag: std::f64::consts::PI,
        attitude_filter: AttitudeFilter {
            braking: false,
            ..defaults.attitude_filter
        },
        ..defaults
    }
}

#[test]
fn both_cases_with_every_controller_are_bit_identical_to_the_code_before_the_external_inputs() {
    let before = [
        (
            Case::Spiral,
            Algorithm::Proposed,
            25001,
            0x7b92368b0e8a63a0u64,
        ),
        (
            Case::Spiral,
            Algorithm::NoObserver,
            25001,
            0x5e707b451b706f39,
        ),
        (Case::Spiral, Algorithm::Baseline, 25001, 0x8b8a1da642b75472),
        (
            Case::Vertical,
            Algorithm::Proposed,
            15001,
            0xe6ecb0f7eb0a4f6a,
        ),
        (
            Case::Vertical,
            Algorithm::NoObserver,
            15001,
            0x171948a9580b10c9,
        ),
        (
            Case::Vertical,
            Algorithm::Baseline,
            15001,
            0xda2913ee8c53b97c,
        ),
    ];
    for (case, algorithm, n, want) in before {
        let mut scenario = Scenario::case(case, algorithm);
        scenario.gains = gains_before();
        let samples = simulate(&scenario, 0.002, 0.001);
        let mut h = FNV_START;
        for s in &samples {
            hash_state(&mut h, &s.state);
            fnv(&mut h, s.cmd.thrust);
            for x in s.cmd.torque.iter() {
                fnv(&mut h, *x);
            }
        }
        assert_eq!(samples.len(), n, "{case:?} {algorithm:?}");
        assert_eq!(h, want, "{case:?} {algorithm:?}: hash {h:#018x}");
    }
}

#[test]
fn a_free_flight_with_every_switch_combination_is_bit_identical_to_the_code_before() {
    let before: [u64; 16] = [
        0x4a931adf0dc298ef,
        0x9a84aba03099d8aa,
        0xfa768a2529e3258a,
        0x6cca2298ad521546,
        0xf3d2bd6431ea6b11,
        0xf5c41fd295b3e844,
        0xbbf65ddfc7f71f28,
        0x61d9711e558563d8,
        0x90509d9aae4f6b68,
        0x397d51d2ff250614,
        0x1cfeb7b16bbfd93b,
        0x02ea603326668362,
        0x71803fe5bd59460b,
        0x4eac390575b29ac9,
        0xcf73643648b28544,
        0x7cfec597c5c99f15,
    ];
    for (mask, want) in before.into_iter().enumerate() {
        let switches = Switches {
            wind: mask & 1 != 0,
            current: mask & 2 != 0,
            waves: mask & 4 != 0,
            uncertainty: mask & 8 != 0,
        };
        let prm = Params {
            switches,
            ..Params::default()
        };
        let mut s = State::at_rest(
            Vector3::new(0.5, -0.3, -0.4),
            Vector3::new(0.087, -0.05, 0.17),
        );
        let u = Input {
            thrust: 26.5,
            torque: Vector3::new(0.002, -0.001, 0.0),
            ..Input::default()
        };
        let mut h = FNV_START;
        for k in 0..4000 {
            s = advance(&prm, &s, &u, k as f64 * 0.002, 0.002, 0.001);
            hash_state(&mut h, &s);
        }
        assert_eq!(h, want, "switches {switches:?}: hash {h:#018x}");
    }
}
