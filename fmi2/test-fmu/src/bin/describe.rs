//! Writes the Oscillator FMU's modelDescription.xml and documentation (run by build-fmu).
fn main() {
    fmi2::describe_main::<oscillator::Oscillator>();
}
