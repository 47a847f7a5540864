"""A PD altitude-and-attitude hold for the HAUV plant, written with PythonFMU.

It has the controller's side of the contract (README, "The contract (names fixed)"): inputs for the plant's
measured outputs ``x y z vx vy vz q0 q1 q2 q3 wx wy wz`` and outputs ``thrust torque_x torque_y
torque_z`` (N, N.m). It holds the altitude ``z_ref`` in air: the thrust (along the body z axis)
carries the weight m g, less the buoyancy where the hull is wet, plus a PD term on the altitude,
divided by the cosine of the tilt; the torques are PD terms on the quaternion's vector part and the
body rates, which keep the hull level.

Build and run it in the master (docs/master.md, "Swapping a component")::

    .venv/bin/pythonfmu build -f examples/pd_controller.py -d out
    cosim run examples/systems/hover.toml --fmu controller=out/PDController.fmu
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

INPUTS = ["x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "wx", "wy", "wz"]
OUTPUTS = ["thrust", "torque_x", "torque_y", "torque_z"]
# Tunable parameters and their defaults: the altitude to hold (m), the altitude gains (1/s², 1/s),
# the attitude gains (N.m per unit of quaternion, N.m.s), the vehicle's mass (kg), gravity (m/s²)
# and the buoyancy force when fully submerged (N; 0 in air).
PARAMETERS = {
    "z_ref": 2.0,
    "kp": 4.0,
    "kd": 3.0,
    "kq": 2.0,
    "kw": 0.8,
    "mass": 2.6,
    "g": 9.81,
    "buoyancy": 0.0,
}


class PDController(Fmi2Slave):
    author = "HAUV co-simulation"
    description = "PD altitude and attitude hold for the HAUV plant (PythonFMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for name in INPUTS:
            setattr(self, name, 1.0 if name == "q0" else 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        for name, value in PARAMETERS.items():
            setattr(self, name, value)
            self.register_variable(
                Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        for name in OUTPUTS:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        # Cosine of the tilt: the body z axis's inertial z component, 1 - 2 (q1² + q2²).
        cos_tilt = max(0.5, 1.0 - 2.0 * (self.q1 ** 2 + self.q2 ** 2))
        weight = self.mass * self.g - self.buoyancy
        accel = self.kp * (self.z_ref - self.z) - self.kd * self.vz
        self.thrust = max(0.0, (weight + self.mass * accel) / cos_tilt)
        # The shorter rotation: q and -q are the same attitude.
        s = 1.0 if self.q0 >= 0.0 else -1.0
        self.torque_x = -self.kq * s * self.q1 - self.kw * self.wx
        self.torque_y = -self.kq * s * self.q2 - self.kw * self.wy
        self.torque_z = -self.kq * s * self.q3 - self.kw * self.wz
        return True
