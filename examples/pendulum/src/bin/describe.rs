//! Writes Pendulum's modelDescription.xml and documentation (run by build-fmu on the host).
fn main() {
    fmi2::describe_main::<pendulum_fmu::Pendulum>();
}
