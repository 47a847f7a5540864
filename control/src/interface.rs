//! The plant–controller contract (README, "The contract"): the signals both FMUs carry under the same
//! names. The one Rust list of them; the FMU crates' tests check their variable tables against it
//! and `tests/system_files.rs` the connections of the system files.

/// Plant outputs that are controller inputs: position (m), inertial velocity (m/s), attitude
/// quaternion, body rates (rad/s).
pub const MEASURED: [&str; 13] = [
    "x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "wx", "wy", "wz",
];

/// Controller outputs that are plant inputs: collective thrust (N) and body torques (N·m).
pub const COMMANDS: [&str; 4] = ["thrust", "torque_x", "torque_y", "torque_z"];
