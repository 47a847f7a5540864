"""The paper's claims (docs/model.md §15, C1-C9) as assertions on the packaged FMUs run through fmpy.
Each check prints the measured numbers, so that a failure says by how much. The spec's
[PROTO] magnitudes are allowed +-30 %.

The spec computed its [PROTO] numbers with its own gains. The controller's defaults differ from them
in the position observer L1, L2, the vertical reaching gain K_z, the attitude filter's rate law and
the leak of the adaptive gain while the attitude lags (docs/deviations.md, deviations 4, 8 and 9), which make the proposed controller more accurate than
[PROTO]: with the defaults the claims' inequalities are checked and, for the magnitudes that moved,
only the bound that says "no worse"; with the spec's values (SPEC_GAINS) every [PROTO] magnitude is
checked within +-30 % as before."""
import sys

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "examples"))
from hauv_analysis import metrics  # noqa: E402
from hauv_fmpy import run  # noqa: E402

RECORD = {
    "plant": ["x", "y", "z", "q0", "q1", "q2", "q3", "roll", "pitch", "yaw", "ax", "ay", "az"],
    "controller": ["thrust", "e_x", "e_y", "e_z", "roll_des", "pitch_des", "yaw_des", "qe0",
                   "eta_p_x", "eta_p_y", "eta_p_z", "rho_hat_x", "rho_hat_y", "rho_hat_z",
                   "d_hat_p_x", "d_hat_p_y", "d_hat_p_z", "a_nom_x", "a_nom_y", "a_nom_z"],
}


# The spec's values of what the retuning for holding points changed (the baseline uses none of them).
SPEC_GAINS = {"L1": 8.0, "L2": 40.0, "k_z": 2.0, "att_braking": False, "rho_leak_lag": 4.0}


@pytest.fixture(scope="module")
def runs(plant_fmu, controller_fmu):
    out = {}
    for case in (1, 2):
        for alg in (1, 2, 3):
            out[(case, alg)], _ = run(plant_fmu, controller_fmu, case=case, algorithm=alg, record=RECORD)
    return out


@pytest.fixture(scope="module")
def m(runs):
    return {k: metrics(res, k[0]) for k, res in runs.items()}


@pytest.fixture(scope="module")
def spec_m(runs, m, plant_fmu, controller_fmu):
    """The metrics with the spec's gains (the baseline's runs are the same as with the defaults)."""
    out = {}
    for case in (1, 2):
        for alg in (1, 2):
            res, _ = run(plant_fmu, controller_fmu, case=case, algorithm=alg, record=RECORD,
                         controller_start=SPEC_GAINS)
            out[(case, alg)] = metrics(res, case)
        out[(case, 3)] = m[(case, 3)]
    return out


@pytest.fixture(scope="module")
def both(m, spec_m):
    """The metrics with the defaults and with the spec's gains, each with its name."""
    return [("defaults", m), ("spec gains", spec_m)]


PROTO_RMS = {(1, 1): (0.004, 0.003, 0.002), (1, 3): (0.11, 0.09, 0.06),
             (1, 2): (0.024, 0.017, 0.009), (2, 1): (0.004, 0.003, 0.010),
             (2, 2): (0.024, 0.016, 0.013), (2, 3): (0.07, 0.07, 0.05)}


def test_c1_ranking_proposed_do_removed_baseline(m, spec_m, both):
    for gains, mm in both:
        for case, algs in [(1, (1, 2, 3)), (2, (1, 2))]:
            rms = [mm[(case, a)]["rms_norm"] for a in algs]
            print(f"{gains}, case {case}: RMS |e| after 5 s, algorithms {algs}: "
                  + ", ".join(f"{x * 1e3:.2f} mm" for x in rms))
            assert all(a < b for a, b in zip(rms, rms[1:])), rms
        # During the surface crossing of case 1.
        p, b = mm[(1, 1)]["cross_max_h"], mm[(1, 3)]["cross_max_h"]
        print(f"{gains}, case 1 crossing, max horizontal error: proposed {p * 1e3:.1f} mm, baseline {b * 1e3:.1f} mm")
        assert p < 0.015 * 1.3 and b > 0.25 * 0.7 and p < mm[(1, 2)]["cross_max_h"] < b
    # The spec's [PROTO] RMS magnitudes: +-30 % on both sides with the spec's gains, every case and
    # algorithm; with the defaults no worse than that (the baseline, which none of the retuned gains
    # touches, still within +-30 %).
    for (case, alg), proto in PROTO_RMS.items():
        spec, got = spec_m[(case, alg)]["rms"], m[(case, alg)]["rms"]
        print(f"case {case} algorithm {alg}: RMS {[round(g, 4) for g in got]} (spec gains "
              f"{[round(g, 4) for g in spec]}) vs [PROTO] {proto}")
        for s, g, p_ in zip(spec, got, proto):
            assert 0.7 * p_ < s < 1.3 * p_, (case, alg, spec, proto)
            assert g < 1.3 * p_ and (alg != 3 or g > 0.7 * p_), (case, alg, got, proto)


def test_c2_observer_converges_and_tracks_the_disturbance(spec_m, both):
    for gains, mm in both:
        for case in (1, 2):
            err, true = mm[(case, 1)]["do_err_rms"], mm[(case, 1)]["do_true_rms"]
            print(f"{gains}, case {case}: position-DO RMS error after 2 s {[round(e, 4) for e in err]} m/s², "
                  f"true disturbance RMS {[round(t, 3) for t in true]} m/s²")
            # [PROTO] after 2 s: DO error 0.03-0.04 m/s² against a true RMS of 0.1-0.23 m/s², +-30 %
            # (with the defaults' faster observer: at most that). The lower bound is the claim's "not
            # exactly zero-error in steady state".
            low = 0.03 * 0.7 if mm is spec_m else 0.003
            for e, t in zip(err, true):
                assert low < e < 0.04 * 1.3 and e < 0.5 * t, (gains, case, err)
                assert 0.1 * 0.7 < t < 0.23 * 1.3


def test_c3_adaptive_gains_bounded_and_larger_without_observer(spec_m, both):
    for gains, mm in both:
        for case in (1, 2):
            with_do, without = mm[(case, 1)]["rho_final"], mm[(case, 2)]["rho_final"]
            print(f"{gains}, case {case}: final rho_hat with DO {[round(x, 3) for x in with_do]}, "
                  f"without {[round(x, 3) for x in without]}")
            assert all(a < b for a, b in zip(with_do, without))
            assert mm[(case, 1)]["rho_max"] < 1.0 and mm[(case, 2)]["rho_max"] < 1.0
            # [PROTO] final rho_hat, +-30 %: case 1 about 0.02 with the DO against 0.10-0.25
            # without; case 2 0.03-0.05 against 0.11-0.40. With the defaults' faster observer the
            # gain with it is at most that.
            (lo_do, hi_do), (lo, hi) = {1: ((0.02, 0.02), (0.10, 0.25)), 2: ((0.03, 0.05), (0.11, 0.40))}[case]
            low_do = 0.7 * lo_do if mm is spec_m else 0.0
            assert all(low_do < x < 1.3 * hi_do for x in with_do), (gains, case, with_do)
            assert all(0.7 * lo < x < 1.3 * hi for x in without), (gains, case, without)


def test_c4_learning_rates_peak_early_and_settle(m):
    for case in (1, 2):
        r = m[(case, 1)]
        print(f"case {case}: learning-rate peak {r['eta_peak']:.2f} at t = {r['eta_peak_time']:.2f} s, "
              f"mean after 10 s {r['eta_mean_after10']:.4f}")
        assert r["eta_peak_time"] < 2.0 and r["eta_mean_after10"] < 0.03 * 1.3
        # [PROTO], +-30 %: case 1 peak about 0.8 at t about 0.4 s; case 2 0.5-0.7 at t about 0 (the
        # first 0.1 s).
        (lo, hi), (t_lo, t_hi) = {1: ((0.8, 0.8), (0.4 * 0.7, 0.4 * 1.3)), 2: ((0.5, 0.7), (0.0, 0.1))}[case]
        assert 0.7 * lo < r["eta_peak"] < 1.3 * hi and t_lo <= r["eta_peak_time"] <= t_hi


def test_c4_the_learning_rates_make_the_initial_transient_faster(runs, plant_fmu, controller_fmu):
    """The learning rates are the paper's novelty: with eta_max = 0 (beta = beta0, Kp = Kp0 while
    the rest is the same) the first seconds track worse, in both cases."""
    for case in (1, 2):
        without, _ = run(plant_fmu, controller_fmu, case=case, algorithm=1, stop=5.0, record=RECORD,
                         controller_start={"eta_max": 0.0})
        with_ = {k: v[:len(without["time"])] for k, v in runs[(case, 1)].items()}

        def iae(res):
            e = np.sqrt(res["e_x"] ** 2 + res["e_y"] ** 2 + res["e_z"] ** 2)
            return float(np.sum(e[res["time"] < 5.0]) * 0.002)
        a, b = iae(with_), iae(without)
        print(f"case {case}: integral of |e| over 0-5 s {a:.4f} m s with learning rates, {b:.4f} m s without")
        assert np.all(without["eta_p_x"] == 0.0)
        assert a < 0.95 * b

def test_c5_thrust_underwater_well_below_air(m):
    for case in (1, 2):
        r = m[(case, 1)]
        print(f"case {case}: mean thrust underwater {r['thrust_under']:.2f} N, in air {r['thrust_air']:.2f} N")
        assert r["thrust_under"] < 0.15 * r["thrust_air"]
    assert abs(m[(1, 1)]["thrust_under"] - 1.8) < 0.3 * 1.8 and abs(m[(1, 1)]["thrust_air"] - 25.5) < 0.3 * 25.5
    # Buoyancy compensation is the plant's, not the controller's: every controller shows it.
    for (case, alg), r in m.items():
        assert r["thrust_under"] < 0.15 * r["thrust_air"], (case, alg)


def test_c6_tilt_large_underwater_small_in_air(m):
    for case, proto in [(1, 50.0), (2, 27.0)]:
        r = m[(case, 1)]
        print(f"case {case}: peak tilt underwater {r['tilt_under_deg']:.1f} deg, in air {r['tilt_air_deg']:.1f} deg")
        assert abs(r["tilt_under_deg"] - proto) < 0.3 * proto
        # [PROTO] in air about 2.5 deg (case 1) and 2.6 deg (case 2), +-30 %.
        air = {1: 2.5, 2: 2.6}[case]
        assert abs(r["tilt_air_deg"] - air) < 0.3 * air
    for (case, alg), r in m.items():
        assert r["tilt_under_deg"] > 5 * r["tilt_air_deg"], (case, alg, r["tilt_under_deg"], r["tilt_air_deg"])


def test_c7_attitude_error_small_and_smaller_than_baseline(m):
    p, b = m[(1, 1)]["att_rms_deg"], m[(1, 3)]["att_rms_deg"]
    print(f"case 1: Euler-error RMS after 5 s, proposed {[round(x, 2) for x in p]} deg, baseline {[round(x, 2) for x in b]} deg")
    # The proposed controller tracks the command-filtered attitude (docs/deviations.md, deviation 4), so its
    # error is below the [PROTO] 0.3-0.6 deg: only the upper bound applies to it.
    assert max(p) < 0.6 * 1.3 and max(p) < min(b)
    assert 4.0 * 0.7 < min(b) and max(b) < 5.6 * 1.3


def test_c8_similar_control_trends_the_proposed_more_precise(runs, m):
    """C8: both controllers give similar control-signal trends (the thrust follows the medium in the
    same way), and the proposed controller's are the more precise (smaller tracking error with the
    same thrust budget)."""
    for case, other in [(1, 3), (2, 2)]:
        p, o = runs[(case, 1)], runs[(case, other)]
        corr = float(np.corrcoef(p["thrust"], o["thrust"])[0, 1])
        under = m[(case, 1)]["thrust_under"], m[(case, other)]["thrust_under"]
        air = m[(case, 1)]["thrust_air"], m[(case, other)]["thrust_air"]
        print(f"case {case}: thrust correlation proposed vs algorithm {other} {corr:.4f}; mean thrust "
              f"underwater {under[0]:.2f} / {under[1]:.2f} N, in air {air[0]:.2f} / {air[1]:.2f} N")
        assert corr > 0.95
        assert abs(under[0] - under[1]) < 0.15 * under[1] and abs(air[0] - air[1]) < 0.05 * air[1]
        assert m[(case, 1)]["rms_norm"] < 0.5 * m[(case, other)]["rms_norm"]


def test_c9_vertical_crossing_needs_smaller_attitude_changes(m):
    print(f"peak tilt underwater: spiral {m[(1, 1)]['tilt_under_deg']:.1f} deg, vertical {m[(2, 1)]['tilt_under_deg']:.1f} deg")
    assert m[(2, 1)]["tilt_under_deg"] < m[(1, 1)]["tilt_under_deg"]
