"""The numbers the paper reports, computed from a run of the HAUV system.

A run is a dict of numpy arrays keyed by variable name (plant and controller outputs; the master's
CSV columns "plant.x" are read without their instance prefix). Row k holds the plant's state at t_k
and the controller's signals computed at t_(k-1) (the command held over [t_(k-1), t_k]); every
comparison between the two below pairs samples of the same time.
"""
import csv

import numpy as np

H = 0.60  # body height: fully wet below z = -H/2, dry above z = +H/2

#: The windows of each case: (underwater thrust window, in-air thrust window, surface crossing).
WINDOWS = {1: ((2.0, 15.0), (25.0, 45.0), (17.0, 23.0)), 2: ((2.0, 10.0), (15.0, 30.0), (10.0, 15.0))}
# The controller FMU's `algorithm` codes and their names (control::Algorithm::{code, label} in Rust;
# fmu-controller's test checks the Rust side, tests/test_controller_fmu.py this one against the FMU).
ALGORITHMS = {1: "proposed", 2: "DO removed", 3: "PID-PD baseline"}


def load_csv(path):
    """A master CSV as a dict of arrays, without the instance prefixes."""
    with open(path) as f:
        rows = list(csv.reader(f))
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {h.split(".", 1)[-1]: data[:, i] for i, h in enumerate(rows[0])}


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def metrics(r, case):
    """Every number of the comparison table and of the claims, for one run."""
    t = r["time"]
    under, air, cross = WINDOWS[case]
    # Controller signals of row k belong to t_(k-1): shift them onto the plant's rows.
    c = lambda name: r[name][1:]  # noqa: E731
    p = lambda name: r[name][:-1]  # noqa: E731
    tc = t[:-1]
    e = np.stack([c("e_x"), c("e_y"), c("e_z")])
    after5 = tc > 5.0
    m = {}
    m["rms"] = [float(np.sqrt(np.mean(e[i][after5] ** 2))) for i in range(3)]
    m["rms_norm"] = float(np.sqrt(np.mean(np.sum(e[:, after5] ** 2, axis=0))))
    m["max_after5"] = float(np.max(np.linalg.norm(e[:, after5], axis=0)))
    w = (tc >= cross[0]) & (tc <= cross[1])
    m["cross_max_h"] = float(np.max(np.hypot(e[0][w], e[1][w])))
    m["cross_max_z"] = float(np.max(np.abs(e[2][w])))
    # Attitude: desired Euler angles (computed at t_(k-1)) against the plant's at t_(k-1).
    de = np.stack([wrap(p("roll") - c("roll_des")), wrap(p("pitch") - c("pitch_des")), wrap(p("yaw") - c("yaw_des"))])
    m["att_rms_deg"] = [float(np.degrees(np.sqrt(np.mean(de[i][after5] ** 2)))) for i in range(3)]
    qe0 = np.clip(np.abs(c("qe0")), 0, 1)
    m["qe_angle_rms_deg"] = float(np.degrees(np.sqrt(np.mean((2 * np.arccos(qe0[after5])) ** 2))))
    thrust = c("thrust")
    m["thrust_under"] = float(np.mean(thrust[(tc >= under[0]) & (tc <= under[1])]))
    m["thrust_air"] = float(np.mean(thrust[(tc >= air[0]) & (tc <= air[1])]))
    tilt = np.degrees(np.maximum(np.abs(r["roll"]), np.abs(r["pitch"])))
    m["tilt_under_deg"] = float(np.max(tilt[r["z"] < -H / 2]))
    m["tilt_air_deg"] = float(np.max(tilt[r["z"] > H / 2]))
    eta = np.max(np.stack([c("eta_p_x"), c("eta_p_y"), c("eta_p_z")]), axis=0)
    m["eta_peak"] = float(np.max(eta))
    m["eta_peak_time"] = float(tc[np.argmax(eta)])
    m["eta_mean_after10"] = float(np.mean(eta[tc > 10.0]))
    m["rho_final"] = [float(r[f"rho_hat_{a}"][-1]) for a in "xyz"]
    m["rho_max"] = float(max(np.max(r[f"rho_hat_{a}"]) for a in "xyz"))
    # Position DO: estimate against the "true" lumped disturbance d = p_ddot - a_nominal, both at
    # t_(k-1) (the plant's acceleration output at t_(k-1) was evaluated with the input of the interval
    # before, which differs from the applied one by one step of the controller).
    d_true = np.stack([p(f"a{a}") - c(f"a_nom_{a}") for a in "xyz"])
    d_hat = np.stack([c(f"d_hat_p_{a}") for a in "xyz"])
    after2 = tc > 2.0
    m["do_err_rms"] = [float(np.sqrt(np.mean((d_hat[i] - d_true[i])[after2] ** 2))) for i in range(3)]
    m["do_true_rms"] = [float(np.sqrt(np.mean(d_true[i][after2] ** 2))) for i in range(3)]
    qn = np.sqrt(r["q0"] ** 2 + r["q1"] ** 2 + r["q2"] ** 2 + r["q3"] ** 2)
    m["q_norm_err"] = float(np.max(np.abs(qn - 1)))
    z = r["z"]
    crossing = np.nonzero((z[:-1] < 0) & (z[1:] >= 0))[0]
    m["surface_time"] = float(t[crossing[0]]) if len(crossing) else float("nan")
    return m


def table(results):
    """Markdown comparison table from {(case, algorithm): metrics}."""
    head = ("| case | controller | RMS error after 5 s (x, y, z) [mm] | max error after 5 s [mm] | "
            "crossing max error, horizontal / vertical [mm] | attitude RMS (roll, pitch, yaw) [deg] | "
            "mean thrust water / air [N] | peak tilt water / air [deg] | learning rate peak (at t) / mean after 10 s | "
            "final adaptive gains rho_hat (x, y, z) |")
    lines = [head, "|" + "---|" * 10]
    for (case, alg), m in sorted(results.items()):
        lines.append(
            f"| {case} | {ALGORITHMS[alg]} | {m['rms'][0] * 1e3:.1f}, {m['rms'][1] * 1e3:.1f}, {m['rms'][2] * 1e3:.1f} | "
            f"{m['max_after5'] * 1e3:.1f} | {m['cross_max_h'] * 1e3:.1f} / {m['cross_max_z'] * 1e3:.1f} | "
            f"{m['att_rms_deg'][0]:.2f}, {m['att_rms_deg'][1]:.2f}, {m['att_rms_deg'][2]:.2f} | "
            f"{m['thrust_under']:.2f} / {m['thrust_air']:.2f} | {m['tilt_under_deg']:.1f} / {m['tilt_air_deg']:.1f} | "
            + (f"{m['eta_peak']:.2f} ({m['eta_peak_time']:.2f} s) / {m['eta_mean_after10']:.4f} | "
               f"{m['rho_final'][0]:.3f}, {m['rho_final'][1]:.3f}, {m['rho_final'][2]:.3f} |"
               if alg != 3 else "n/a (no learning rate) | n/a |"))
    return "\n".join(lines) + "\n"
