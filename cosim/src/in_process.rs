//! [`InProcess`]: a model written in Rust, run in the master's process as a [`Slave`], so that it
//! can be coupled with FMUs in one run (the run loop takes any mix of slaves, e.g. a
//! `Vec<Box<dyn Slave>>`).
//!
//! The model has named Real inputs and outputs and a step function. Value references: the inputs
//! are 0, 1, … in the order given, the outputs follow them ([`InProcess::vr`] looks one up). The
//! outputs are what the last step (or [`InProcess::with_start`]) left; they do not depend on the
//! inputs set since (no direct feedthrough).

use crate::Error;
use crate::slave::{Slave, length_mismatch};

/// The step function of an [`InProcess`] model: `(t, h, inputs, outputs)`, from `t` to `t + h`,
/// with the inputs set before the step; it writes the outputs at `t + h`.
pub type StepFn = Box<dyn FnMut(f64, f64, &[f64], &mut [f64])>;

/// A Rust model with Real inputs and outputs as a [`Slave`] (see the module documentation).
pub struct InProcess {
    name: String,
    input_names: Vec<String>,
    output_names: Vec<String>,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    step: StepFn,
}

impl std::fmt::Debug for InProcess {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("InProcess")
            .field("name", &self.name)
            .field("inputs", &self.input_names)
            .field("outputs", &self.output_names)
            .finish_non_exhaustive()
    }
}

impl InProcess {
    /// A model called `name` with these inputs and outputs (all 0 at first) and step function.
    pub fn new(
        name: &str,
        inputs: &[&str],
        outputs: &[&str],
        step: impl FnMut(f64, f64, &[f64], &mut [f64]) + 'static,
    ) -> InProcess {
        InProcess {
            name: name.to_owned(),
            input_names: inputs.iter().map(|s| (*s).to_owned()).collect(),
            output_names: outputs.iter().map(|s| (*s).to_owned()).collect(),
            inputs: vec![0.0; inputs.len()],
            outputs: vec![0.0; outputs.len()],
            step: Box::new(step),
        }
    }

    /// The outputs' values before the first step (those read in initialization); extra values
    /// are ignored, missing ones stay 0.
    pub fn with_start(mut self, outputs: &[f64]) -> InProcess {
        for (o, v) in self.outputs.iter_mut().zip(outputs) {
            *o = *v;
        }
        self
    }

    /// The value reference of an input or output.
    pub fn vr(&self, variable: &str) -> Option<u32> {
        self.input_names
            .iter()
            .chain(&self.output_names)
            .position(|n| n == variable)
            .and_then(|k| u32::try_from(k).ok())
    }

    /// The value of a value reference: an input or an output.
    fn cell(&mut self, vr: u32) -> Option<&mut f64> {
        let k = usize::try_from(vr).ok()?;
        let n = self.inputs.len();
        if k < n {
            self.inputs.get_mut(k)
        } else {
            self.outputs.get_mut(k - n)
        }
    }

    fn no_such(&self, vr: u32) -> Error {
        Error::System(format!(
            "instance \"{}\": no Real variable with value reference {vr}",
            self.name
        ))
    }

    fn only_reals(&self, vrs: usize, what: &str) -> Result<(), Error> {
        if vrs == 0 {
            return Ok(());
        }
        Err(Error::System(format!(
            "instance \"{}\": an in-process model has Real variables only, no {what}",
            self.name
        )))
    }
}

impl Slave for InProcess {
    fn name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, _: Option<f64>, _: f64, _: Option<f64>) -> Result<(), Error> {
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        (self.step)(t, h, &self.inputs, &mut self.outputs);
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), Error> {
        Ok(())
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Error> {
        if vr.len() != out.len() {
            return Err(length_mismatch(&self.name, "get", vr.len(), out.len()));
        }
        for (r, o) in vr.iter().zip(out.iter_mut()) {
            match self.cell(*r) {
                Some(v) => *o = *v,
                None => return Err(self.no_such(*r)),
            }
        }
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Error> {
        if vr.len() != values.len() {
            return Err(length_mismatch(&self.name, "set", vr.len(), values.len()));
        }
        let n = self.inputs.len();
        for (r, v) in vr.iter().zip(values) {
            match usize::try_from(*r).ok().filter(|k| *k < n) {
                Some(k) => self.inputs[k] = *v,
                None => {
                    return Err(Error::System(format!(
                        "instance \"{}\": value reference {r} is not an input",
                        self.name
                    )));
                }
            }
        }
        Ok(())
    }
    fn get_integer(&mut self, vr: &[u32], _: &mut [i32]) -> Result<(), Error> {
        self.only_reals(vr.len(), "Integer")
    }
    fn set_integer(&mut self, vr: &[u32], _: &[i32]) -> Result<(), Error> {
        self.only_reals(vr.len(), "Integer")
    }
    fn get_boolean(&mut self, vr: &[u32], _: &mut [i32]) -> Result<(), Error> {
        self.only_reals(vr.len(), "Boolean")
    }
    fn set_boolean(&mut self, vr: &[u32], _: &[i32]) -> Result<(), Error> {
        self.only_reals(vr.len(), "Boolean")
    }
    fn get_string(&mut self, _: u32) -> Result<String, Error> {
        self.only_reals(1, "String").map(|()| String::new())
    }
    fn set_string(&mut self, _: u32, _: &str) -> Result<(), Error> {
        self.only_reals(1, "String")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doubler() -> InProcess {
        InProcess::new("d", &["u"], &["y", "t"], |t, h, u, y| {
            y[0] = 2.0 * u[0];
            y[1] = t + h;
        })
        .with_start(&[5.0])
    }

    #[test]
    fn inputs_come_first_then_outputs_and_a_step_writes_the_outputs() {
        let mut m = doubler();
        assert_eq!(
            (m.vr("u"), m.vr("y"), m.vr("t"), m.vr("z")),
            (Some(0), Some(1), Some(2), None)
        );
        let mut out = [0.0; 3];
        m.get_real(&[0, 1, 2], &mut out).unwrap();
        assert_eq!(out, [0.0, 5.0, 0.0], "the start values before a step");
        m.set_real(&[0], &[1.5]).unwrap();
        m.get_real(&[1], &mut out[..1]).unwrap();
        assert_eq!(out[0], 5.0, "no feedthrough: the output waits for the step");
        m.do_step(0.5, 0.25).unwrap();
        m.get_real(&[1, 2, 0], &mut out).unwrap();
        assert_eq!(out, [3.0, 0.75, 1.5]);
    }

    #[test]
    fn a_bad_value_reference_or_type_is_an_error_that_names_the_instance() {
        let mut m = doubler();
        let e = m.set_real(&[1], &[1.0]).unwrap_err();
        assert!(
            e.to_string()
                .contains("\"d\": value reference 1 is not an input"),
            "{e}"
        );
        let e = m.get_real(&[3], &mut [0.0]).unwrap_err();
        assert!(
            e.to_string()
                .contains("no Real variable with value reference 3"),
            "{e}"
        );
        assert!(m.get_real(&[0, 1], &mut [0.0]).is_err());
        assert!(m.get_integer(&[0], &mut [0]).is_err());
        assert!(m.get_integer(&[], &mut []).is_ok());
        assert!(m.get_string(0).is_err() && m.set_string(0, "x").is_err());
    }
}
