//! Mock slaves for the tests of the coupling and the run loop: [`Mock`], Reals only, with an
//! optional state and optional direct feedthrough, that logs every call; [`Store`], of every
//! type.
use super::Transfer;
use crate::Error;
use crate::slave::Slave;
use model_description::BaseType;
use std::cell::RefCell;
use std::rc::Rc;

/// What a mock does: y = state + (feedthrough ? u : 0); a step adds u·h to the state (an
/// integrator) or, without a state, does nothing. vr 0 is the input u, vr 1 the output y.
pub struct Mock {
    pub name: String,
    pub u: f64,
    pub state: f64,
    pub feedthrough: bool,
    pub integrates: bool,
    pub fail_at: Option<f64>,
    pub calls: Rc<RefCell<Vec<String>>>,
}

impl Mock {
    pub fn new(name: &str, calls: &Rc<RefCell<Vec<String>>>) -> Mock {
        Mock {
            name: name.into(),
            u: 0.0,
            state: 0.0,
            feedthrough: false,
            integrates: true,
            fail_at: None,
            calls: calls.clone(),
        }
    }
    fn log(&self, what: String) {
        self.calls
            .borrow_mut()
            .push(format!("{}.{what}", self.name));
    }
    fn y(&self) -> f64 {
        self.state + if self.feedthrough { self.u } else { 0.0 }
    }
}

fn unsupported(f: &str) -> Error {
    Error::System(format!("mock: {f} not supported"))
}

impl Slave for Mock {
    fn name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, _: Option<f64>, _: f64, _: Option<f64>) -> Result<(), Error> {
        self.log("setup".into());
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        self.log("enter".into());
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        self.log("exit".into());
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        self.log(format!("step({t})"));
        if self.fail_at.is_some_and(|f| t >= f) {
            return Err(Error::Fmi {
                instance: self.name.clone(),
                function: "fmi2DoStep".into(),
                status: "fmi2Error".into(),
                message: "mock failure".into(),
            });
        }
        if self.integrates {
            self.state += self.u * h;
        }
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), Error> {
        self.log("terminate".into());
        Ok(())
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Error> {
        if vr.len() != out.len() {
            return Err(crate::slave::length_mismatch(
                &self.name,
                "get",
                vr.len(),
                out.len(),
            ));
        }
        for (r, o) in vr.iter().zip(out.iter_mut()) {
            *o = if *r == 0 { self.u } else { self.y() };
        }
        self.log(format!("get={:?}", out));
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Error> {
        if vr != [0] || values.len() != 1 {
            return Err(unsupported("set of anything but u"));
        }
        self.u = values[0];
        self.log(format!("set={}", values[0]));
        Ok(())
    }
    fn get_integer(&mut self, _: &[u32], _: &mut [i32]) -> Result<(), Error> {
        Err(unsupported("get_integer"))
    }
    fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<(), Error> {
        Err(unsupported("set_integer"))
    }
    fn get_boolean(&mut self, _: &[u32], _: &mut [i32]) -> Result<(), Error> {
        Err(unsupported("get_boolean"))
    }
    fn set_boolean(&mut self, _: &[u32], _: &[i32]) -> Result<(), Error> {
        Err(unsupported("set_boolean"))
    }
    fn get_string(&mut self, _: u32) -> Result<String, Error> {
        Err(unsupported("get_string"))
    }
    fn set_string(&mut self, _: u32, _: &str) -> Result<(), Error> {
        Err(unsupported("set_string"))
    }
}

/// A slave of every type: what is set is stored by value reference, what is read comes from
/// the store (0, false or "" when never set); a step adds 1 to every Integer. With
/// `failing_get`, fmi2GetReal writes NaN into its output and fails.
#[derive(Default)]
pub struct Store {
    pub failing_get: bool,
    pub reals: std::collections::BTreeMap<u32, f64>,
    pub ints: std::collections::BTreeMap<u32, i32>,
    pub bools: std::collections::BTreeMap<u32, i32>,
    pub strings: std::collections::BTreeMap<u32, String>,
}

fn get<T: Clone + Default>(
    m: &std::collections::BTreeMap<u32, T>,
    vr: &[u32],
    out: &mut [T],
) -> Result<(), Error> {
    if vr.len() != out.len() {
        return Err(crate::slave::length_mismatch(
            "store",
            "get",
            vr.len(),
            out.len(),
        ));
    }
    for (r, o) in vr.iter().zip(out.iter_mut()) {
        *o = m.get(r).cloned().unwrap_or_default();
    }
    Ok(())
}

fn set<T: Clone>(
    m: &mut std::collections::BTreeMap<u32, T>,
    vr: &[u32],
    values: &[T],
) -> Result<(), Error> {
    if vr.len() != values.len() {
        return Err(crate::slave::length_mismatch(
            "store",
            "set",
            vr.len(),
            values.len(),
        ));
    }
    for (r, v) in vr.iter().zip(values) {
        m.insert(*r, v.clone());
    }
    Ok(())
}

impl Slave for Store {
    fn name(&self) -> &str {
        "store"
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
    fn do_step(&mut self, _: f64, _: f64) -> Result<(), Error> {
        for v in self.ints.values_mut() {
            *v += 1;
        }
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), Error> {
        Ok(())
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Error> {
        if self.failing_get {
            out.fill(f64::NAN);
            return Err(Error::System("store: a failing getter".into()));
        }
        get(&self.reals, vr, out)
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Error> {
        set(&mut self.reals, vr, values)
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        get(&self.ints, vr, out)
    }
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        set(&mut self.ints, vr, values)
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        get(&self.bools, vr, out)
    }
    fn set_boolean(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        set(&mut self.bools, vr, values)
    }
    fn get_string(&mut self, vr: u32) -> Result<String, Error> {
        Ok(self.strings.get(&vr).cloned().unwrap_or_default())
    }
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), Error> {
        self.strings.insert(vr, value.to_owned());
        Ok(())
    }
}

/// y of `src` -> u of `dst`.
pub fn wire(src: usize, dst: usize) -> Transfer {
    Transfer::new(src, dst, BaseType::Real, vec![1], vec![0])
}
