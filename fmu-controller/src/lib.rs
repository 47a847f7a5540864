//! `HauvController`: the HAUV cascade controller of `control` as an FMI 2.0 Co-Simulation FMU.
//!
//! The variable table (the contract of `interface.md`, every gain and limit, the nominal model) and a
//! thin [`fmi2::Model`] over [`control::Controller`].
//!
//! Timing: `fmi2DoStep(t, h)` reads the inputs (the plant's outputs at t), computes the command at t,
//! and then advances the observers, adaptive gains, integral and filters from t to t + h. The
//! outputs after the step are that command: the control to hold over [t, t + h]. The outputs do not
//! depend on the inputs directly (no feedthrough), so `dependencies=""`; run the controller before the
//! plant in a Gauss–Seidel master to get the paper's sampling with no extra delay (a Jacobi master
//! adds one step).

use control::{
    Algorithm, AttitudeFilter, Command, Controller, Gains, Measurement, Mismatch, Nominal,
    Reference, ShaperGains, Trajectory,
};
use dynamics::{Environment, Vehicle};
use fmi2::{Logger, Model, ModelInfo, StepError, Values, VarDef};
use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

fmi2::variable_table! {
    /// HauvController's variables; the discriminant is the value reference.
    pub enum Var {
        X = VarDef::real("x", 0.0).input().unit("m").min(-1e6).max(1e6).doc("measured position x, inertial (plant output x)"),
        Y = VarDef::real("y", 0.0).input().unit("m").min(-1e6).max(1e6).doc("measured position y, inertial (plant output y)"),
        Z = VarDef::real("z", 0.0).input().unit("m").min(-1e6).max(1e6).doc("measured position z, inertial (plant output z)"),
        VX = VarDef::real("vx", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("measured velocity along inertial x"),
        VY = VarDef::real("vy", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("measured velocity along inertial y"),
        VZ = VarDef::real("vz", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("measured velocity along inertial z"),
        Q0 = VarDef::real("q0", 1.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, scalar part (body to inertial)"),
        Q1 = VarDef::real("q1", 0.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, x part (body to inertial)"),
        Q2 = VarDef::real("q2", 0.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, y part (body to inertial)"),
        Q3 = VarDef::real("q3", 0.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, z part (body to inertial)"),
        WX = VarDef::real("wx", 0.0).input().unit("rad/s").min(-1000.0).max(1000.0).doc("measured angular rate about body x"),
        WY = VarDef::real("wy", 0.0).input().unit("rad/s").min(-1000.0).max(1000.0).doc("measured angular rate about body y"),
        WZ = VarDef::real("wz", 0.0).input().unit("rad/s").min(-1000.0).max(1000.0).doc("measured angular rate about body z"),
        RefX = VarDef::real("x_ref", 0.0).input().unit("m").min(-1e6).max(1e6).doc("external reference x, used when trajectory = 0"),
        RefY = VarDef::real("y_ref", 0.0).input().unit("m").min(-1e6).max(1e6).doc("external reference y, used when trajectory = 0"),
        RefZ = VarDef::real("z_ref", 0.0).input().unit("m").min(-1e6).max(1e6).doc("external reference z, used when trajectory = 0"),
        YawRef = VarDef::real("yaw_ref", 0.0).input().unit("rad").display("deg").min(-1000.0).max(1000.0).doc("external desired yaw, used when trajectory = 0"),
        Thrust = VarDef::real("thrust", 0.0).output().unit("N").doc("total thrust command (saturated), computed at the step's start time"),
        TorqueX = VarDef::real("torque_x", 0.0).output().unit("N.m").doc("torque command about body x (saturated)"),
        TorqueY = VarDef::real("torque_y", 0.0).output().unit("N.m").doc("torque command about body y (saturated)"),
        TorqueZ = VarDef::real("torque_z", 0.0).output().unit("N.m").doc("torque command about body z (saturated)"),
        DesX = VarDef::real("x_des", 0.0).output().unit("m").doc("desired position x in use"),
        DesY = VarDef::real("y_des", 0.0).output().unit("m").doc("desired position y in use"),
        DesZ = VarDef::real("z_des", 0.0).output().unit("m").doc("desired position z in use"),
        RollDes = VarDef::real("roll_des", 0.0).output().unit("rad").display("deg").doc("desired roll angle"),
        PitchDes = VarDef::real("pitch_des", 0.0).output().unit("rad").display("deg").doc("desired pitch angle"),
        YawDes = VarDef::real("yaw_des", 0.0).output().unit("rad").display("deg").doc("desired yaw angle"),
        Q0Des = VarDef::real("q0_des", 0.0).output().unit("1").doc("desired quaternion component 0"),
        Q1Des = VarDef::real("q1_des", 0.0).output().unit("1").doc("desired quaternion component 1"),
        Q2Des = VarDef::real("q2_des", 0.0).output().unit("1").doc("desired quaternion component 2"),
        Q3Des = VarDef::real("q3_des", 0.0).output().unit("1").doc("desired quaternion component 3"),
        EX = VarDef::real("e_x", 0.0).output().unit("m").doc("position error x (measured minus desired)"),
        EY = VarDef::real("e_y", 0.0).output().unit("m").doc("position error y (measured minus desired)"),
        EZ = VarDef::real("e_z", 0.0).output().unit("m").doc("position error z (measured minus desired)"),
        Qe0 = VarDef::real("qe0", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 0"),
        Qe1 = VarDef::real("qe1", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 1"),
        Qe2 = VarDef::real("qe2", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 2"),
        Qe3 = VarDef::real("qe3", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 3"),
        DHatPX = VarDef::real("d_hat_p_x", 0.0).output().unit("m/s2").doc("position-loop disturbance-observer estimate, inertial x"),
        DHatPY = VarDef::real("d_hat_p_y", 0.0).output().unit("m/s2").doc("position-loop disturbance-observer estimate, inertial y"),
        DHatPZ = VarDef::real("d_hat_p_z", 0.0).output().unit("m/s2").doc("position-loop disturbance-observer estimate, inertial z"),
        DHatWX = VarDef::real("d_hat_w_x", 0.0).output().unit("rad/s2").doc("attitude-loop disturbance-observer estimate, body x"),
        DHatWY = VarDef::real("d_hat_w_y", 0.0).output().unit("rad/s2").doc("attitude-loop disturbance-observer estimate, body y"),
        DHatWZ = VarDef::real("d_hat_w_z", 0.0).output().unit("rad/s2").doc("attitude-loop disturbance-observer estimate, body z"),
        RhoHatX = VarDef::real("rho_hat_x", 0.0).output().unit("m/s2").doc("adaptive switching gain rho_hat, x"),
        RhoHatY = VarDef::real("rho_hat_y", 0.0).output().unit("m/s2").doc("adaptive switching gain rho_hat, y"),
        RhoHatZ = VarDef::real("rho_hat_z", 0.0).output().unit("m/s2").doc("adaptive switching gain rho_hat, z"),
        EtaPX = VarDef::real("eta_p_x", 0.0).output().unit("1").doc("position-loop learning rate, x"),
        EtaPY = VarDef::real("eta_p_y", 0.0).output().unit("1").doc("position-loop learning rate, y"),
        EtaPZ = VarDef::real("eta_p_z", 0.0).output().unit("1").doc("position-loop learning rate, z"),
        EtaQX = VarDef::real("eta_q_x", 0.0).output().unit("1").doc("attitude-loop learning rate, body x"),
        EtaQY = VarDef::real("eta_q_y", 0.0).output().unit("1").doc("attitude-loop learning rate, body y"),
        EtaQZ = VarDef::real("eta_q_z", 0.0).output().unit("1").doc("attitude-loop learning rate, body z"),
        SX = VarDef::real("s_x", 0.0).output().unit("m/s").doc("sliding variable, x"),
        SY = VarDef::real("s_y", 0.0).output().unit("m/s").doc("sliding variable, y"),
        SZ = VarDef::real("s_z", 0.0).output().unit("m/s").doc("sliding variable, z"),
        ANomX = VarDef::real("a_nom_x", 0.0).output().unit("m/s2").doc("nominal-model acceleration with the applied thrust, inertial x (plant ax minus this is the true lumped disturbance)"),
        ANomY = VarDef::real("a_nom_y", 0.0).output().unit("m/s2").doc("nominal-model acceleration with the applied thrust, inertial y (plant ax minus this is the true lumped disturbance)"),
        ANomZ = VarDef::real("a_nom_z", 0.0).output().unit("m/s2").doc("nominal-model acceleration with the applied thrust, inertial z (plant ax minus this is the true lumped disturbance)"),
        DwNomX = VarDef::real("dw_nom_x", 0.0).output().unit("rad/s2").doc("nominal-model angular acceleration with the applied torque, body x"),
        DwNomY = VarDef::real("dw_nom_y", 0.0).output().unit("rad/s2").doc("nominal-model angular acceleration with the applied torque, body y"),
        DwNomZ = VarDef::real("dw_nom_z", 0.0).output().unit("rad/s2").doc("nominal-model angular acceleration with the applied torque, body z"),
        Saturated = VarDef::boolean("saturated", false).output().doc("true when the thrust or a torque command was clamped"),
        Algorithm = VarDef::integer("algorithm", 1).parameter().min(1.0).max(3.0).doc("control law: 1 proposed (DO-enhanced adaptive terminal SMC and feed-forward PD), 2 DO removed (the same laws without the disturbance observers), 3 PID-PD baseline"),
        TrajectoryP = VarDef::integer("trajectory", 1).parameter().min(0.0).max(2.0).doc("0 external reference inputs, 1 spiral climb (case 1), 2 vertical climb (case 2)"),
        ModelMismatch = VarDef::boolean("model_mismatch", true).parameter().doc("use the spec's model mismatch in the nominal model (added mass x1.2, damping x0.8, volume x0.98)"),
        LambdaX = VarDef::real("lambda_x", 0.8).parameter().unit("1/s").min(0.0).doc("sliding-surface gain Lambda, x [RECON]"),
        LambdaY = VarDef::real("lambda_y", 0.8).parameter().unit("1/s").min(0.0).doc("sliding-surface gain Lambda, y [RECON]"),
        LambdaZ = VarDef::real("lambda_z", 1.0).parameter().unit("1/s").min(0.0).doc("sliding-surface gain Lambda, z [RECON]"),
        Beta0X = VarDef::real("beta0_x", 0.3).parameter().unit("1").min(0.0).doc("base learning-rate gain beta0 of the terminal term, x [RECON]"),
        Beta0Y = VarDef::real("beta0_y", 0.3).parameter().unit("1").min(0.0).doc("base learning-rate gain beta0 of the terminal term, y [RECON]"),
        Beta0Z = VarDef::real("beta0_z", 0.3).parameter().unit("1").min(0.0).doc("base learning-rate gain beta0 of the terminal term, z [RECON]"),
        Gamma = VarDef::real("gamma", 0.6).parameter().unit("1").min(1e-06).max(0.999999).doc("terminal exponent gamma, 0 < gamma < 1 [RECON]"),
        E0 = VarDef::real("e0", 0.01).parameter().unit("m").min(1e-09).doc("singularity guard e0 [RECON]"),
        KX = VarDef::real("k_x", 1.5).parameter().unit("1/s").min(0.0).doc("reaching gain K, x [RECON]"),
        KY = VarDef::real("k_y", 1.5).parameter().unit("1/s").min(0.0).doc("reaching gain K, y [RECON]"),
        KZ = VarDef::real("k_z", 2.5).parameter().unit("1/s").min(0.0).doc("reaching gain K, z [RECON; the spec's 2.0, retuned for issue 11]"),
        EpsB = VarDef::real("eps_b", 0.05).parameter().unit("m/s").min(1e-09).doc("boundary layer of tanh(s/eps_b) [RECON]"),
        GammaRho = VarDef::real("gamma_rho", 2.0).parameter().unit("1").min(1e-09).doc("adaptation rate gamma_rho [RECON]"),
        Sigma = VarDef::real("sigma", 0.2).parameter().unit("1/s").min(0.0).doc("sigma-modification [RECON]"),
        Rho0 = VarDef::real("rho0", 0.01).parameter().unit("m/s2").min(0.0).doc("initial adaptive gain rho0 [RECON]"),
        EtaMax = VarDef::real("eta_max", 1.0).parameter().unit("1").min(0.0).doc("largest learning rate [RECON]"),
        AE = VarDef::real("a_e", 2.0).parameter().unit("1/m").min(1e-09).doc("learning-rate weight of |e| [RECON]"),
        AEdot = VarDef::real("a_edot", 2.0).parameter().unit("s/m").min(1e-09).doc("learning-rate weight of |de/dt| [RECON]"),
        L1 = VarDef::real("L1", 20.0).parameter().unit("1/s").min(1e-09).doc("position disturbance-observer gain L1 [RECON; the spec's 8, retuned for the wave frequencies, issue 11]"),
        L2 = VarDef::real("L2", 300.0).parameter().unit("1/s2").min(1e-09).doc("position disturbance-observer gain L2 [RECON; the spec's 40, retuned for the wave frequencies, issue 11]"),
        Kp0X = VarDef::real("Kp0_x", 4.0).parameter().unit("N.m").min(0.0).doc("base attitude P gain, body x [RECON]"),
        Kp0Y = VarDef::real("Kp0_y", 4.0).parameter().unit("N.m").min(0.0).doc("base attitude P gain, body y [RECON]"),
        Kp0Z = VarDef::real("Kp0_z", 0.2).parameter().unit("N.m").min(0.0).doc("base attitude P gain, body z [RECON]"),
        KdX = VarDef::real("Kd_x", 0.6).parameter().unit("N.m.s").min(0.0).doc("attitude D gain, body x [RECON]"),
        KdY = VarDef::real("Kd_y", 0.6).parameter().unit("N.m.s").min(0.0).doc("attitude D gain, body y [RECON]"),
        KdZ = VarDef::real("Kd_z", 0.03).parameter().unit("N.m.s").min(0.0).doc("attitude D gain, body z [RECON]"),
        BE = VarDef::real("b_e", 5.0).parameter().unit("1").min(1e-09).doc("attitude learning-rate weight of |q_ev| [RECON]"),
        BW = VarDef::real("b_w", 1.0).parameter().unit("s").min(0.0).doc("attitude learning-rate weight of |omega_e| [RECON]"),
        L1q = VarDef::real("L1q", 15.0).parameter().unit("1/s").min(1e-09).doc("attitude disturbance-observer gain L1q [RECON]"),
        L2q = VarDef::real("L2q", 80.0).parameter().unit("1/s2").min(1e-09).doc("attitude disturbance-observer gain L2q [RECON]"),
        TauF = VarDef::real("tau_f", 0.05).parameter().unit("s").min(1e-09).doc("time constant of the desired-rate filters of spec 10, used when attitude_filter is false [RECON]"),
        ThrustMax = VarDef::real("thrust_max", dynamics::VEHICLE.thrust_max).parameter().unit("N").min(1e-09).doc("thrust limit T_max [RECON]"),
        TorqueMaxX = VarDef::real("torque_max_x", 3.0).parameter().unit("N.m").min(0.0).doc("torque limit, body x [RECON]"),
        TorqueMaxY = VarDef::real("torque_max_y", 3.0).parameter().unit("N.m").min(0.0).doc("torque limit, body y [RECON]"),
        TorqueMaxZ = VarDef::real("torque_max_z", dynamics::VEHICLE.torque_max_z).parameter().unit("N.m").min(0.0).doc("torque limit, body z [RECON]"),
        TiltMax = VarDef::real("tilt_max", std::f64::consts::FRAC_PI_3).parameter().unit("rad").display("deg").min(1e-06).max(1.4).doc("limit on the total tilt of the desired thrust direction; the horizontal force is scaled down, keeping its direction [RECON 60 deg, spec 10 revised]"),
        PidKpX = VarDef::real("pid_kp_x", 1.2).parameter().unit("1/s2").min(0.0).doc("baseline PID proportional gain, x [RECON]"),
        PidKpY = VarDef::real("pid_kp_y", 1.2).parameter().unit("1/s2").min(0.0).doc("baseline PID proportional gain, y [RECON]"),
        PidKpZ = VarDef::real("pid_kp_z", 2.0).parameter().unit("1/s2").min(0.0).doc("baseline PID proportional gain, z [RECON]"),
        PidKdX = VarDef::real("pid_kd_x", 2.0).parameter().unit("1/s").min(0.0).doc("baseline PID derivative gain, x [RECON]"),
        PidKdY = VarDef::real("pid_kd_y", 2.0).parameter().unit("1/s").min(0.0).doc("baseline PID derivative gain, y [RECON]"),
        PidKdZ = VarDef::real("pid_kd_z", 2.5).parameter().unit("1/s").min(0.0).doc("baseline PID derivative gain, z [RECON]"),
        PidKiX = VarDef::real("pid_ki_x", 0.1).parameter().unit("1/s3").min(0.0).doc("baseline PID integral gain, x [RECON]"),
        PidKiY = VarDef::real("pid_ki_y", 0.1).parameter().unit("1/s3").min(0.0).doc("baseline PID integral gain, y [RECON]"),
        PidKiZ = VarDef::real("pid_ki_z", 0.2).parameter().unit("1/s3").min(0.0).doc("baseline PID integral gain, z [RECON]"),
        Mass = VarDef::real("mass", dynamics::VEHICLE.mass).parameter().unit("kg").min(0.01).max(10000.0).doc("vehicle mass of the nominal model"),
        Height = VarDef::real("height", dynamics::VEHICLE.height).parameter().unit("m").min(0.01).max(100.0).doc("body height H of the nominal model"),
        Radius = VarDef::real("radius", dynamics::VEHICLE.radius).parameter().unit("m").min(0.001).max(10.0).doc("hull radius of the nominal model"),
        Volume = VarDef::real("volume", dynamics::VEHICLE.volume).parameter().unit("m3").min(0.0).doc("chamber volume of the nominal model (before the mismatch factor)"),
        IX = VarDef::real("Ix", dynamics::VEHICLE.inertia[0]).parameter().unit("kg.m2").min(1e-09).doc("moment of inertia about body x of the nominal model"),
        IY = VarDef::real("Iy", dynamics::VEHICLE.inertia[1]).parameter().unit("kg.m2").min(1e-09).doc("moment of inertia about body y of the nominal model"),
        IZ = VarDef::real("Iz", dynamics::VEHICLE.inertia[2]).parameter().unit("kg.m2").min(1e-09).doc("moment of inertia about body z of the nominal model"),
        AmXudot = VarDef::real("X_udot", dynamics::VEHICLE.added_mass[0]).parameter().unit("kg").min(0.0).doc("added mass/inertia X_udot of the nominal model (before the mismatch factor)"),
        AmYvdot = VarDef::real("Y_vdot", dynamics::VEHICLE.added_mass[1]).parameter().unit("kg").min(0.0).doc("added mass/inertia Y_vdot of the nominal model (before the mismatch factor)"),
        AmZwdot = VarDef::real("Z_wdot", dynamics::VEHICLE.added_mass[2]).parameter().unit("kg").min(0.0).doc("added mass/inertia Z_wdot of the nominal model (before the mismatch factor)"),
        AmKpdot = VarDef::real("K_pdot", dynamics::VEHICLE.added_mass[3]).parameter().unit("kg.m2").min(0.0).doc("added mass/inertia K_pdot of the nominal model (before the mismatch factor)"),
        AmMqdot = VarDef::real("M_qdot", dynamics::VEHICLE.added_mass[4]).parameter().unit("kg.m2").min(0.0).doc("added mass/inertia M_qdot of the nominal model (before the mismatch factor)"),
        AmNrdot = VarDef::real("N_rdot", dynamics::VEHICLE.added_mass[5]).parameter().unit("kg.m2").min(0.0).doc("added mass/inertia N_rdot of the nominal model (before the mismatch factor)"),
        DwU = VarDef::real("d_w_u", dynamics::VEHICLE.damping_water[0]).parameter().unit("N.s2/m2").min(0.0).doc("water damping on u of the nominal model (before the mismatch factor)"),
        DwV = VarDef::real("d_w_v", dynamics::VEHICLE.damping_water[1]).parameter().unit("N.s2/m2").min(0.0).doc("water damping on v of the nominal model (before the mismatch factor)"),
        DwW = VarDef::real("d_w_w", dynamics::VEHICLE.damping_water[2]).parameter().unit("N.s2/m2").min(0.0).doc("water damping on w of the nominal model (before the mismatch factor)"),
        DwP = VarDef::real("d_w_p", dynamics::VEHICLE.damping_water[3]).parameter().unit("N.m.s2").min(0.0).doc("water damping on p of the nominal model (before the mismatch factor)"),
        DwQ = VarDef::real("d_w_q", dynamics::VEHICLE.damping_water[4]).parameter().unit("N.m.s2").min(0.0).doc("water damping on q of the nominal model (before the mismatch factor)"),
        DwR = VarDef::real("d_w_r", dynamics::VEHICLE.damping_water[5]).parameter().unit("N.m.s2").min(0.0).doc("water damping on r of the nominal model (before the mismatch factor)"),
        DaU = VarDef::real("d_a_u", dynamics::VEHICLE.damping_air[0]).parameter().unit("N.s2/m2").min(0.0).doc("air damping on u of the nominal model (before the mismatch factor)"),
        DaV = VarDef::real("d_a_v", dynamics::VEHICLE.damping_air[1]).parameter().unit("N.s2/m2").min(0.0).doc("air damping on v of the nominal model (before the mismatch factor)"),
        DaW = VarDef::real("d_a_w", dynamics::VEHICLE.damping_air[2]).parameter().unit("N.s2/m2").min(0.0).doc("air damping on w of the nominal model (before the mismatch factor)"),
        DaP = VarDef::real("d_a_p", dynamics::VEHICLE.damping_air[3]).parameter().unit("N.m.s2").min(0.0).doc("air damping on p of the nominal model (before the mismatch factor)"),
        DaQ = VarDef::real("d_a_q", dynamics::VEHICLE.damping_air[4]).parameter().unit("N.m.s2").min(0.0).doc("air damping on q of the nominal model (before the mismatch factor)"),
        DaR = VarDef::real("d_a_r", dynamics::VEHICLE.damping_air[5]).parameter().unit("N.m.s2").min(0.0).doc("air damping on r of the nominal model (before the mismatch factor)"),
        ZB0 = VarDef::real("z_b0", dynamics::VEHICLE.z_b0).parameter().unit("m").min(-10.0).max(10.0).doc("buoyancy-centre height of the nominal model"),
        Kappa = VarDef::real("kappa", dynamics::VEHICLE.kappa).parameter().unit("1").min(1e-06).doc("switching sharpness of the nominal model"),
        RhoWater = VarDef::real("rho_water", 1025.0).parameter().unit("kg/m3").min(1e-06).doc("water density of the nominal model"),
        Gravity = VarDef::real("g", 9.81).parameter().unit("m/s2").min(1.0).max(30.0).doc("gravity of the nominal model"),
        MismatchAddedMass = VarDef::real("mismatch_added_mass", 1.2).parameter().unit("1").min(0.0).max(100.0).doc("factor on the added masses when model_mismatch is true [RECON]"),
        MismatchDamping = VarDef::real("mismatch_damping", 0.8).parameter().unit("1").min(0.0).max(100.0).doc("factor on the damping when model_mismatch is true [RECON]"),
        MismatchVolume = VarDef::real("mismatch_volume", 0.98).parameter().unit("1").min(0.0).max(100.0).doc("factor on the volume when model_mismatch is true [RECON]"),
        RefVX = VarDef::real("vx_ref", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("feed-forward velocity of the external reference, inertial x (trajectory = 0; 0 for a fixed point)"),
        RefVY = VarDef::real("vy_ref", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("feed-forward velocity of the external reference, inertial y (trajectory = 0)"),
        RefVZ = VarDef::real("vz_ref", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("feed-forward velocity of the external reference, inertial z (trajectory = 0)"),
        RefAX = VarDef::real("ax_ref", 0.0).input().unit("m/s2").min(-1000.0).max(1000.0).doc("feed-forward acceleration of the external reference, inertial x (trajectory = 0)"),
        RefAY = VarDef::real("ay_ref", 0.0).input().unit("m/s2").min(-1000.0).max(1000.0).doc("feed-forward acceleration of the external reference, inertial y (trajectory = 0)"),
        RefAZ = VarDef::real("az_ref", 0.0).input().unit("m/s2").min(-1000.0).max(1000.0).doc("feed-forward acceleration of the external reference, inertial z (trajectory = 0)"),
        ForceLimited = VarDef::boolean("force_limited", false).output().doc("true when the virtual force was limited (vertical floor uz_min or total tilt tilt_max) or the thrust clamped; the adaptive gains hold still then (they leak instead while the attitude lags by more than rho_leak_lag)"),
        UzMin = VarDef::real("uz_min", 0.2).parameter().unit("N").min(1e-06).max(10.0).doc("floor on the vertical component of the virtual force: the rotors never push down, so the desired tilt stays below 90 deg [RECON, spec 10 revised]"),
        RefShaping = VarDef::boolean("ref_shaping", true).parameter().doc("shape the external reference (trajectory = 0): start at the vehicle, approach far points and steps at a bounded speed and acceleration, pass a consistent feed-forward reference through unchanged [RECON, not in the paper]"),
        RefBandwidth = VarDef::real("ref_bandwidth", 0.6).parameter().unit("1/s").min(0.01).max(10.0).doc("bandwidth of the reference shaper's position correction [RECON]"),
        RefSpeedMaxWater = VarDef::real("ref_speed_max_water", 0.25).parameter().unit("m/s").min(0.001).max(20.0).doc("largest speed of the reference shaper's correction underwater [RECON]"),
        RefSpeedMaxAir = VarDef::real("ref_speed_max_air", 1.0).parameter().unit("m/s").min(0.001).max(20.0).doc("largest speed of the reference shaper's correction in air [RECON]"),
        RefAccelMaxWater = VarDef::real("ref_accel_max_water", 0.1).parameter().unit("m/s2").min(0.001).max(20.0).doc("largest acceleration of the reference shaper's correction underwater [RECON]"),
        RefAccelMaxAir = VarDef::real("ref_accel_max_air", 1.0).parameter().unit("m/s2").min(0.001).max(20.0).doc("largest acceleration of the reference shaper's correction in air [RECON]"),
        RefCapture = VarDef::real("ref_capture", 1.0).parameter().unit("m").min(0.0).max(1000.0).doc("a vehicle starting within this distance of the external reference starts the shaper on the reference (a guidance path is followed from its first sample), one farther away starts it at the vehicle [RECON]"),
        AttFilter = VarDef::boolean("attitude_filter", true).parameter().doc("track a second-order filtered desired attitude with bounded rate and angular acceleration (its exact derivatives as feed-forward) instead of the spec's low-passed finite difference of q_d [RECON, deviation from spec 10]"),
        AttKq = VarDef::real("att_k_q", 40.0).parameter().unit("1/s").min(0.01).max(200.0).doc("attitude filter gain on the attitude error [RECON]"),
        AttKw = VarDef::real("att_k_w", 100.0).parameter().unit("1/s").min(0.01).max(400.0).doc("attitude filter gain on the rate error (keep att_k_w * step below 1) [RECON]"),
        AttRateMaxWater = VarDef::real("att_rate_max_water", 3.0).parameter().unit("rad/s").min(0.01).max(50.0).doc("largest filtered desired rate underwater [RECON]"),
        AttRateMaxAir = VarDef::real("att_rate_max_air", 4.0).parameter().unit("rad/s").min(0.01).max(50.0).doc("largest filtered desired rate in air [RECON]"),
        AttAccelMaxWater = VarDef::real("att_accel_max_water", 20.0).parameter().unit("rad/s2").min(0.01).max(1000.0).doc("largest filtered desired angular acceleration underwater (x inertia = feed-forward torque) [RECON]"),
        AttAccelMaxAir = VarDef::real("att_accel_max_air", 30.0).parameter().unit("rad/s2").min(0.01).max(1000.0).doc("largest filtered desired angular acceleration in air [RECON]"),
        TiltMaxWater = VarDef::real("tilt_max_water", std::f64::consts::FRAC_PI_3).parameter().unit("rad").display("deg").min(1e-06).max(1.4).doc("limit on the total desired tilt fully underwater, blended with tilt_max by the submersion [RECON 60 deg]"),
        KpWaterFactor = VarDef::real("kp_water_factor", 3.0).parameter().unit("1").min(0.01).max(100.0).doc("factor on Kp0 fully underwater, blended with 1 by the submersion (the added inertia makes the vehicle 1.7 times as heavy to turn) [RECON]"),
        KdWaterFactor = VarDef::real("kd_water_factor", 2.0).parameter().unit("1").min(0.01).max(100.0).doc("factor on Kd fully underwater, blended with 1 by the submersion [RECON]"),
        AttBraking = VarDef::boolean("att_braking", true).parameter().doc("attitude filter rate command by the square-root law, which brakes in time at att_accel_max and does not overshoot (false: att_k_q times the attitude error, linear, as before issue 11) [RECON]"),
        RhoLeakLag = VarDef::real("rho_leak_lag", std::f64::consts::PI / 9.0).parameter().unit("rad").display("deg").min(0.0).max(4.0).doc("while the filtered desired thrust direction is more than this from the demanded one, rho_hat does not adapt but only leaks (the sigma term), also while the force is limited; pi or more: never; without attitude_filter: never [RECON 20 deg, issue 11]"),
    }
}

use Var as V;

fn r(v: &Values<Var>, x: Var) -> f64 {
    v.real(x)
}

fn r3(v: &Values<Var>, xs: [Var; 3]) -> [f64; 3] {
    [r(v, xs[0]), r(v, xs[1]), r(v, xs[2])]
}

/// Gains, nominal model, algorithm and trajectory from the parameter values.
pub fn configure(v: &Values<Var>) -> Result<(Controller, Trajectory), String> {
    let algorithm = Algorithm::from_code(v.integer(V::Algorithm)).ok_or_else(|| {
        format!(
            "algorithm = {}: use {}",
            v.integer(V::Algorithm),
            Algorithm::choices()
        )
    })?;
    let trajectory = Trajectory::from_code(v.integer(V::TrajectoryP)).ok_or_else(|| {
        format!(
            "trajectory = {}: use 0 (external reference), 1 (spiral climb) or 2 (vertical climb)",
            v.integer(V::TrajectoryP)
        )
    })?;
    let gains = Gains {
        lambda: r3(v, [V::LambdaX, V::LambdaY, V::LambdaZ]),
        beta0: r3(v, [V::Beta0X, V::Beta0Y, V::Beta0Z]),
        gamma: r(v, V::Gamma),
        e0: r(v, V::E0),
        k: r3(v, [V::KX, V::KY, V::KZ]),
        eps_b: r(v, V::EpsB),
        gamma_rho: r(v, V::GammaRho),
        sigma: r(v, V::Sigma),
        rho0: r(v, V::Rho0),
        rho_leak_lag: r(v, V::RhoLeakLag),
        eta_max: r(v, V::EtaMax),
        a_e: r(v, V::AE),
        a_edot: r(v, V::AEdot),
        l1: r(v, V::L1),
        l2: r(v, V::L2),
        kp0: r3(v, [V::Kp0X, V::Kp0Y, V::Kp0Z]),
        kd: r3(v, [V::KdX, V::KdY, V::KdZ]),
        b_e: r(v, V::BE),
        b_w: r(v, V::BW),
        l1q: r(v, V::L1q),
        l2q: r(v, V::L2q),
        tau_f: r(v, V::TauF),
        thrust_max: r(v, V::ThrustMax),
        torque_max: r3(v, [V::TorqueMaxX, V::TorqueMaxY, V::TorqueMaxZ]),
        tilt_max: r(v, V::TiltMax),
        pid_kp: r3(v, [V::PidKpX, V::PidKpY, V::PidKpZ]),
        pid_kd: r3(v, [V::PidKdX, V::PidKdY, V::PidKdZ]),
        pid_ki: r3(v, [V::PidKiX, V::PidKiY, V::PidKiZ]),
        uz_min: r(v, V::UzMin),
        shaper: ShaperGains {
            enabled: v.boolean(V::RefShaping),
            bandwidth: r(v, V::RefBandwidth),
            speed_max: [r(v, V::RefSpeedMaxWater), r(v, V::RefSpeedMaxAir)],
            accel_max: [r(v, V::RefAccelMaxWater), r(v, V::RefAccelMaxAir)],
            capture: r(v, V::RefCapture),
        },
        tilt_max_water: r(v, V::TiltMaxWater),
        water_attitude_gain: [r(v, V::KpWaterFactor), r(v, V::KdWaterFactor)],
        attitude_filter: AttitudeFilter {
            enabled: v.boolean(V::AttFilter),
            k_q: r(v, V::AttKq),
            k_w: r(v, V::AttKw),
            rate_max: [r(v, V::AttRateMaxWater), r(v, V::AttRateMaxAir)],
            accel_max: [r(v, V::AttAccelMaxWater), r(v, V::AttAccelMaxAir)],
            braking: v.boolean(V::AttBraking),
        },
    };
    control::validate(&gains).map_err(|e| e.to_string())?;
    // The nominal vehicle from the spec's table with this FMU's vehicle variables (the names of
    // dynamics::VEHICLE_PARAMS). Its `thrust_max` is the controller's own limit (a gain), not a
    // property of the nominal model, which keeps the table's.
    let truth = Vehicle::from_lookup(&dynamics::VEHICLE, |name| {
        (name != "thrust_max").then(|| v.real_named(name)).flatten()
    });
    let env = Environment {
        rho_water: r(v, V::RhoWater),
        gravity: r(v, V::Gravity),
        ..Environment::default()
    };
    let check = dynamics::Params {
        vehicle: truth.clone(),
        env: env.clone(),
        switches: dynamics::Switches::NONE,
    };
    check
        .validate()
        .map_err(|e| format!("nominal model: {e}"))?;
    let mismatch = if v.boolean(V::ModelMismatch) {
        Mismatch {
            added_mass: r(v, V::MismatchAddedMass),
            damping: r(v, V::MismatchDamping),
            volume: r(v, V::MismatchVolume),
        }
    } else {
        Mismatch::NONE
    };
    let nominal = Nominal::of(&truth, &env, mismatch);
    Ok((Controller::new(algorithm, gains, nominal), trajectory))
}

/// The model behind the FMU.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct HauvController {
    controller: Option<Controller>,
    trajectory: Trajectory,
    /// Whether a step has been taken since initialization (see [`HauvController::first_step_grace`]).
    stepped: bool,
}

fn measurement(v: &Values<Var>) -> Measurement {
    Measurement {
        p: Vector3::new(r(v, V::X), r(v, V::Y), r(v, V::Z)),
        v: Vector3::new(r(v, V::VX), r(v, V::VY), r(v, V::VZ)),
        q: Vector4::new(r(v, V::Q0), r(v, V::Q1), r(v, V::Q2), r(v, V::Q3)),
        w: Vector3::new(r(v, V::WX), r(v, V::WY), r(v, V::WZ)),
    }
}

fn publish(v: &mut Values<Var>, c: &Command) {
    let set3 = |v: &mut Values<Var>, vars: [Var; 3], x: &Vector3<f64>| {
        for (k, var) in vars.into_iter().enumerate() {
            v.set_real(var, x[k]);
        }
    };
    let set4 = |v: &mut Values<Var>, vars: [Var; 4], x: &Vector4<f64>| {
        for (k, var) in vars.into_iter().enumerate() {
            v.set_real(var, x[k]);
        }
    };
    v.set_real(V::Thrust, c.thrust);
    set3(v, [V::TorqueX, V::TorqueY, V::TorqueZ], &c.torque);
    set3(v, [V::DesX, V::DesY, V::DesZ], &c.p_des);
    set3(v, [V::RollDes, V::PitchDes, V::YawDes], &c.euler_des);
    set4(v, [V::Q0Des, V::Q1Des, V::Q2Des, V::Q3Des], &c.q_des);
    set3(v, [V::EX, V::EY, V::EZ], &c.e);
    set4(v, [V::Qe0, V::Qe1, V::Qe2, V::Qe3], &c.q_err);
    set3(v, [V::DHatPX, V::DHatPY, V::DHatPZ], &c.d_hat_p);
    set3(v, [V::DHatWX, V::DHatWY, V::DHatWZ], &c.d_hat_w);
    set3(v, [V::RhoHatX, V::RhoHatY, V::RhoHatZ], &c.rho_hat);
    set3(v, [V::EtaPX, V::EtaPY, V::EtaPZ], &c.eta_p);
    set3(v, [V::EtaQX, V::EtaQY, V::EtaQZ], &c.eta_q);
    set3(v, [V::SX, V::SY, V::SZ], &c.s);
    set3(v, [V::ANomX, V::ANomY, V::ANomZ], &c.a_nominal);
    set3(v, [V::DwNomX, V::DwNomY, V::DwNomZ], &c.dw_nominal);
    v.set_boolean(V::Saturated, c.saturated);
    v.set_boolean(V::ForceLimited, c.force_limited);
}

impl HauvController {
    /// Some masters step every FMU once before they pass any output on (fmpy's SSP runner sets
    /// every connected input to 0 and steps): the controller then sees the quaternion (0, 0, 0, 0).
    /// On the first step after initialization only, such a measurement (norm below 1e-12: the
    /// zeros such a master sets, not a measurement that is merely poor) gives a
    /// zero command (thrust and torques 0, the controller's state not advanced) and a logged
    /// warning; from the second step on it is an error, as a disconnected input must be.
    fn first_step_grace(v: &mut Values<Var>, t: f64, log: &Logger) -> bool {
        let qn = measurement(v).q.norm();
        if qn >= 1e-12 {
            return false;
        }
        log.warning(&format!(
            "fmi2DoStep at t = {t}: the measured quaternion has norm {qn}: its inputs are not set \
             yet (a master that steps before it passes outputs on); zero thrust and torques for \
             this first step; from the next step on this is an error"
        ));
        for var in [V::Thrust, V::TorqueX, V::TorqueY, V::TorqueZ] {
            v.set_real(var, 0.0);
        }
        true
    }

    fn command(&mut self, v: &Values<Var>, t: f64, dt: f64) -> Result<Command, String> {
        let m = measurement(v);
        let qn = m.q.norm();
        if !(0.5..=1.5).contains(&qn) {
            return Err(format!(
                "the measured quaternion (q0..q3 = {:?}) has norm {qn}, not 1: are the inputs connected?",
                m.q.as_slice()
            ));
        }
        let ext = Reference {
            p: Vector3::new(r(v, V::RefX), r(v, V::RefY), r(v, V::RefZ)),
            v: Vector3::new(r(v, V::RefVX), r(v, V::RefVY), r(v, V::RefVZ)),
            a: Vector3::new(r(v, V::RefAX), r(v, V::RefAY), r(v, V::RefAZ)),
            yaw: r(v, V::YawRef),
        };
        let ctl = self
            .controller
            .as_mut()
            .ok_or_else(|| "the controller was not initialized".to_string())?;
        Ok(ctl.track(&m, self.trajectory, &ext, t, dt))
    }
}

impl Model for HauvController {
    type Var = Var;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "HauvController",
            model_name: "HauvController",
            description: "Cascade controller of the coaxial HAUV: disturbance-observer-enhanced adaptive \
                          terminal sliding-mode position loop and quaternion feedforward PD attitude \
                          loop with learning-rate gains; also the observer-free variant and the PID-PD \
                          baseline (after Lu et al., Appl. Sci. 2025, 15(2), 703)",
            author: "HAUV FMU project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (0.0, 50.0, 0.002),
        }
    }

    fn new() -> Self {
        HauvController {
            controller: None,
            trajectory: Trajectory::Spiral,
            stepped: false,
        }
    }

    fn initialize(&mut self, v: &mut Values<Var>, t0: f64, _log: &Logger) -> Result<(), String> {
        let (ctl, traj) = configure(v)?;
        self.controller = Some(ctl);
        self.trajectory = traj;
        self.stepped = false;
        // The initial outputs are the command for the initial inputs; nothing advances.
        let c = self.command(v, t0, 0.0)?;
        publish(v, &c);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values<Var>,
        t: f64,
        h: f64,
        log: &Logger,
    ) -> Result<(), StepError> {
        let first = !self.stepped;
        self.stepped = true;
        if first && Self::first_step_grace(v, t, log) {
            return Ok(());
        }
        let c = self.command(v, t, h).map_err(StepError::Error)?;
        publish(v, &c);
        Ok(())
    }

    fn check_state(&self) -> Result<(), String> {
        match &self.controller {
            Some(c) => c.check().map_err(|e| e.to_string()),
            None => Ok(()),
        }
    }

    fn documentation() -> &'static str {
        include_str!("documentation.html")
    }
}

fmi2::export_fmu!(HauvController);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sound_and_defaults_are_the_spec() {
        assert!(
            fmi2::check_table::<Var>().is_empty(),
            "{:?}",
            fmi2::check_table::<Var>()
        );
        let v = Values::<Var>::from_start();
        let (ctl, traj) = configure(&v).unwrap();
        assert_eq!(traj, Trajectory::Spiral);
        assert_eq!(ctl.algorithm, Algorithm::Proposed);
        assert_eq!(ctl.gains, Gains::default());
        assert_eq!(ctl.nominal, Nominal::default());
        let md = fmi2::model_description::<HauvController>(None).unwrap();
        assert!(md.validate().is_empty(), "{:?}", md.validate());
    }

    #[test]
    fn the_algorithm_variable_lists_every_algorithm() {
        let d = fmi2::Variables::def(V::Algorithm);
        let codes: Vec<i32> = Algorithm::ALL.iter().map(|a| a.code()).collect();
        assert_eq!(codes, [1, 2, 3]);
        assert_eq!((d.min, d.max), (Some(1.0), Some(3.0)));
        for a in Algorithm::ALL {
            assert_eq!(Algorithm::from_code(a.code()), Some(a));
            let item = format!("{} {}", a.code(), a.label());
            assert!(
                d.description.contains(&item),
                "{item} is not in the description"
            );
        }
        assert_eq!(Algorithm::from_code(0), None);
        assert_eq!(
            Algorithm::choices(),
            "1 (proposed), 2 (DO removed) or 3 (PID-PD baseline)"
        );
    }

    #[test]
    fn the_vehicle_variables_are_the_table_of_dynamics() {
        let problems = dynamics::vehicle_table_problems(fmi2::declared_real::<Var>, |name| {
            name.starts_with("torque_max")
        });
        assert!(problems.is_empty(), "{problems:?}");
    }

    #[test]
    fn the_contract_names_exist() {
        let names: Vec<&str> = <Var as fmi2::Variables>::ALL
            .iter()
            .map(|v| fmi2::Variables::def(*v).name)
            .collect();
        for n in control::interface::MEASURED
            .iter()
            .chain(&control::interface::COMMANDS)
            .copied()
            .chain([
                "x_ref",
                "y_ref",
                "z_ref",
                "yaw_ref",
                "vx_ref",
                "vy_ref",
                "vz_ref",
                "ax_ref",
                "ay_ref",
                "az_ref",
                "x_des",
                "y_des",
                "z_des",
                "roll_des",
                "pitch_des",
                "yaw_des",
                "q0_des",
                "q1_des",
                "q2_des",
                "q3_des",
                "e_x",
                "e_y",
                "e_z",
                "algorithm",
                "trajectory",
            ])
        {
            assert!(names.contains(&n), "{n} is missing");
        }
    }
}
