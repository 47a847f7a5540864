//! The coupling algorithms, written against [`Slave`]: how values move between instances and in
//! which order instances step.
//!
//! - **Jacobi**: at t_n every connected output is read first, then every input is set, then every
//!   instance steps to t_{n+1}. Every connection carries a one-step delay, whatever the order of the
//!   instances and whether an FMU has direct feedthrough (what libcosim's fixed-step algorithm and
//!   OMSimulator do).
//! - **Gauss–Seidel**: instances step one after another in a fixed order; before its step an
//!   instance takes the latest outputs of the others. A connection from an instance earlier in the
//!   order carries no delay; one from a later instance carries one step.
//! - **An FMU that ends the simulation** (fmi2Discard with fmi2Terminated, reported by a slave as
//!   [`Error::Terminated`]) ends the run at its last successful time t_end, normally. Instances that
//!   step after it in the same communication step are stepped only to t_end (not at all when t_end
//!   is the step's start); those that stepped before it have completed the step to t + h (FMI 2.0
//!   gives a master no way back without FMU states) and are named in [`Ended::ahead`].
//! - **Initialization** (both): in the Gauss–Seidel order, each instance's inputs are set from the
//!   outputs of the instances it reads from, so that start values propagate along the order.

use crate::Error;
use crate::slave::Slave;
use crate::system::Algorithm;
use model_description::BaseType;

/// One batch of values moved from one instance to another: the connections between the same
/// source and destination of the same type, read and written in one call each.
#[derive(Debug, Clone)]
pub struct Transfer {
    /// Source instance (index).
    pub src: usize,
    /// Destination instance (index).
    pub dst: usize,
    /// The type as the FMI functions see it (Enumeration travels as Integer).
    pub ty: BaseType,
    /// Value references of the outputs.
    pub src_vr: Vec<u32>,
    /// Value references of the inputs, in the same order.
    pub dst_vr: Vec<u32>,
    reals: Vec<f64>,
    ints: Vec<i32>,
    strings: Vec<String>,
}

impl Transfer {
    /// A transfer of `src_vr` of instance `src` to `dst_vr` of instance `dst`.
    pub fn new(src: usize, dst: usize, ty: BaseType, src_vr: Vec<u32>, dst_vr: Vec<u32>) -> Self {
        let n = src_vr.len();
        Transfer {
            src,
            dst,
            ty,
            src_vr,
            dst_vr,
            reals: vec![0.0; n],
            ints: vec![0; n],
            strings: vec![String::new(); n],
        }
    }

    /// Read the source's outputs into the buffer.
    fn read<S: Slave>(&mut self, slaves: &mut [S]) -> Result<(), Error> {
        let s = &mut slaves[self.src];
        match self.ty {
            BaseType::Real => s.get_real(&self.src_vr, &mut self.reals),
            BaseType::Boolean => s.get_boolean(&self.src_vr, &mut self.ints),
            BaseType::String => {
                for (vr, v) in self.src_vr.iter().zip(self.strings.iter_mut()) {
                    *v = s.get_string(*vr)?;
                }
                Ok(())
            }
            _ => s.get_integer(&self.src_vr, &mut self.ints),
        }
    }

    /// Write the buffer into the destination's inputs.
    fn write<S: Slave>(&self, slaves: &mut [S]) -> Result<(), Error> {
        let d = &mut slaves[self.dst];
        match self.ty {
            BaseType::Real => d.set_real(&self.dst_vr, &self.reals),
            BaseType::Boolean => d.set_boolean(&self.dst_vr, &self.ints),
            BaseType::String => {
                for (vr, v) in self.dst_vr.iter().zip(&self.strings) {
                    d.set_string(*vr, v)?;
                }
                Ok(())
            }
            _ => d.set_integer(&self.dst_vr, &self.ints),
        }
    }
}

/// How a run ended when an instance ended the simulation (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Ended {
    /// The instance that ended it (the earliest, when several did in one step).
    pub instance: String,
    /// Its last successful time: where the run ends.
    pub time: f64,
    /// What it logged during that step.
    pub message: String,
    /// Instances that had stepped past `time` in that step, with the time each reached.
    pub ahead: Vec<(String, f64)>,
    /// Instances left at the step's start, t, because they cannot take a step of another size
    /// (canHandleVariableCommunicationStepSize = false).
    pub behind: Vec<String>,
    /// Whether the last recorded row mixes times: it was read after instances stepped past `time`
    /// (set by [`crate::execution::drive`]).
    pub last_row_mixed: bool,
}

/// What one communication step did.
#[derive(Debug, Clone, PartialEq)]
pub enum Stepped {
    /// Every instance reached t + h.
    Full,
    /// An instance ended the simulation during the step.
    Ended(Ended),
}

/// What the instances did in one communication step: the time each reached, the first (earliest)
/// end of the simulation, and those not stepped.
#[derive(Default)]
struct StepLog {
    /// (instance index, time reached): indices, so that a step allocates no names.
    reached: Reached,
    ended: Option<(String, f64, String)>,
    behind: Vec<String>,
}

/// The times reached in one step: the first eight instances' in place, so that a step of a
/// system of up to eight instances allocates nothing (a step of the HAUV system is a few
/// microseconds, of which an allocation and its free were a noticeable part).
#[derive(Default)]
struct Reached {
    first: [(usize, f64); 8],
    n: usize,
    more: Vec<(usize, f64)>,
}

impl Reached {
    fn push(&mut self, e: (usize, f64)) {
        match self.first.get_mut(self.n) {
            Some(slot) => {
                *slot = e;
                self.n += 1;
            }
            None => self.more.push(e),
        }
    }

    fn all(self) -> impl Iterator<Item = (usize, f64)> {
        let Reached { first, n, more } = self;
        first.into_iter().take(n).chain(more)
    }
}

impl StepLog {
    /// The step's outcome: [`Stepped::Ended`] with the instances past the end time when an
    /// instance ended the simulation.
    fn outcome<S: Slave>(self, slaves: &[S]) -> Stepped {
        match self.ended {
            None => Stepped::Full,
            Some((instance, time, message)) => {
                let tol = 1e-9 * time.abs().max(1.0);
                Stepped::Ended(Ended {
                    ahead: self
                        .reached
                        .all()
                        .filter(|(_, r)| *r > time + tol)
                        .map(|(k, r)| (slaves[k].name().to_owned(), r))
                        .collect(),
                    instance,
                    time,
                    message,
                    behind: self.behind,
                    last_row_mixed: false,
                })
            }
        }
    }
}

/// Step one slave within a communication step from `t` to `t + h`, shortened to the end time when
/// an instance has already ended the simulation in this step (an instance that cannot take a step
/// of another size is then left at `t`).
fn step_slave<S: Slave>(
    s: &mut S,
    k: usize,
    t: f64,
    h: f64,
    log: &mut StepLog,
) -> Result<(), Error> {
    let hk = match &log.ended {
        Some((_, end, _)) if *end < t + h => end - t,
        _ => h,
    };
    if hk <= 0.0 {
        return Ok(());
    }
    if hk != h && !s.can_vary_step() {
        log.behind.push(s.name().to_owned());
        return Ok(());
    }
    match s.do_step(t, hk) {
        Ok(()) => {
            log.reached.push((k, t + hk));
            Ok(())
        }
        Err(Error::Terminated {
            instance,
            time,
            message,
        }) => {
            log.reached.push((k, time));
            if log.ended.as_ref().is_none_or(|(_, end, _)| time < *end) {
                log.ended = Some((instance, time, message));
            }
            Ok(())
        }
        Err(e) => Err(e.at(t)),
    }
}

/// How a system's instances exchange values and step.
#[derive(Debug, Clone)]
pub struct Coupling {
    /// Jacobi or Gauss–Seidel.
    pub algorithm: Algorithm,
    /// The order of instances for Gauss–Seidel steps and for initialization.
    pub order: Vec<usize>,
    /// The value transfers, grouped by (source, destination, type).
    pub transfers: Vec<Transfer>,
    /// Inputs driven by tables (see [`crate::input`]): set at initialization and before every
    /// step, to the tables' values at the step's start.
    pub inputs: Vec<crate::input::TableFeed>,
}

impl Coupling {
    /// Set every instance's inputs from its sources, instance by instance in `order`.
    fn propagate_in_order<S: Slave>(
        &mut self,
        slaves: &mut [S],
        mut each: impl FnMut(&mut [S], usize) -> Result<(), Error>,
    ) -> Result<(), Error> {
        for &k in &self.order {
            for t in self.transfers.iter_mut().filter(|t| t.dst == k) {
                t.read(slaves)?;
                t.write(slaves)?;
            }
            each(slaves, k)?;
        }
        Ok(())
    }

    /// Initialization at `start`: enter initialization mode everywhere, set the table-driven
    /// inputs, propagate start values along the order, exit initialization mode everywhere.
    pub fn initialize<S: Slave>(&mut self, slaves: &mut [S], start: f64) -> Result<(), Error> {
        for s in slaves.iter_mut() {
            s.enter_initialization_mode()?;
        }
        self.apply_tables(slaves, start, false)?;
        self.propagate_in_order(slaves, |_, _| Ok(()))?;
        for s in slaves.iter_mut() {
            s.exit_initialization_mode()?;
        }
        Ok(())
    }

    /// Set the table-driven inputs to their values at `t`; `after_event` false in initialization
    /// mode (a jump at the start time is not yet taken), true before a step.
    fn apply_tables<S: Slave>(
        &mut self,
        slaves: &mut [S],
        t: f64,
        after_event: bool,
    ) -> Result<(), Error> {
        for feed in &mut self.inputs {
            feed.apply(slaves, t, after_event)?;
        }
        Ok(())
    }

    /// One communication step from `t` to `t + h`.
    pub fn step<S: Slave>(&mut self, slaves: &mut [S], t: f64, h: f64) -> Result<Stepped, Error> {
        let mut log = StepLog::default();
        match self.algorithm {
            Algorithm::Jacobi => {
                // Every output at t first, then every input (tables included): no value set in
                // this step can reach another instance through a feedthrough output before
                // everyone stepped.
                for tr in self.transfers.iter_mut() {
                    tr.read(slaves)?;
                }
                self.apply_tables(slaves, t, true)?;
                for tr in &self.transfers {
                    tr.write(slaves)?;
                }
                for (k, s) in slaves.iter_mut().enumerate() {
                    step_slave(s, k, t, h, &mut log)?;
                }
            }
            Algorithm::GaussSeidel => {
                self.apply_tables(slaves, t, true)?;
                self.propagate_in_order(slaves, |slaves, k| {
                    step_slave(&mut slaves[k], k, t, h, &mut log)
                })?
            }
        }
        Ok(log.outcome(slaves))
    }
}

#[cfg(test)]
pub(crate) mod mock {
    //! A mock slave: Reals only, with an optional state and optional direct feedthrough, that logs
    //! every call.
    use super::*;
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
        fn setup_experiment(
            &mut self,
            _: Option<f64>,
            _: f64,
            _: Option<f64>,
        ) -> Result<(), Error> {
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
        fn setup_experiment(
            &mut self,
            _: Option<f64>,
            _: f64,
            _: Option<f64>,
        ) -> Result<(), Error> {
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
}

#[cfg(test)]
mod tests {
    use super::mock::{Mock, wire};
    use super::*;
    use std::cell::RefCell;
    use std::rc::Rc;

    /// The times reached come back in the order they were pushed, past the eight kept in place.
    #[test]
    fn the_times_reached_keep_their_order_beyond_the_first_eight() {
        for n in [0, 1, 8, 9, 20] {
            let mut r = Reached::default();
            let pushed: Vec<(usize, f64)> = (0..n).map(|k| (k, k as f64 * 0.5)).collect();
            for &e in &pushed {
                r.push(e);
            }
            assert_eq!(r.all().collect::<Vec<_>>(), pushed, "{n} pushed");
        }
    }

    fn calls() -> Rc<RefCell<Vec<String>>> {
        Rc::new(RefCell::new(Vec::new()))
    }

    /// A chain source -> a -> b of the given kinds; the source is an integrator driven by u = 1.
    fn chain(feedthrough: bool, reversed: bool, alg: Algorithm) -> (Vec<Mock>, Coupling) {
        let log = calls();
        let mut src = Mock::new("src", &log);
        src.u = 1.0;
        let mut a = Mock::new("a", &log);
        let mut b = Mock::new("b", &log);
        for m in [&mut a, &mut b] {
            m.feedthrough = feedthrough;
            m.integrates = !feedthrough;
        }
        // Instances in declaration order, or reversed: the transfers keep their (src, dst) meaning.
        let (slaves, s, ia, ib) = if reversed {
            (vec![b, a, src], 2, 1, 0)
        } else {
            (vec![src, a, b], 0, 1, 2)
        };
        let c = Coupling {
            algorithm: alg,
            order: vec![s, ia, ib],
            transfers: if reversed {
                vec![wire(ia, ib), wire(s, ia)]
            } else {
                vec![wire(s, ia), wire(ia, ib)]
            },
            inputs: Vec::new(),
        };
        (slaves, c)
    }

    fn y_of(slaves: &mut [Mock], k: usize) -> f64 {
        let mut y = [0.0];
        slaves[k].get_real(&[1], &mut y).unwrap();
        y[0]
    }

    fn run(mut slaves: Vec<Mock>, mut c: Coupling, steps: usize) -> Vec<Mock> {
        c.initialize(&mut slaves, 0.0).unwrap();
        for n in 0..steps {
            c.step(&mut slaves, n as f64 * 0.5, 0.5).unwrap();
        }
        slaves
    }

    #[test]
    fn jacobi_gives_every_connection_one_step_of_delay_even_through_feedthrough() {
        // Feedthrough chain: b's input at step n is a's output read at t_n, which is a's input set
        // at t_{n-1}: two steps behind the source, in either order of the instances.
        for reversed in [false, true] {
            let (slaves, c) = chain(true, reversed, Algorithm::Jacobi);
            let (s, b) = if reversed { (2, 0) } else { (0, 2) };
            let mut slaves = run(slaves, c, 4);
            // The source integrated u = 1 for 4 steps of 0.5 s: y = 2.0.
            assert_eq!(y_of(&mut slaves, s), 2.0);
            // a.u = src.y(t3) = 1.5 (set at the last step); b.u = a.y(t3) = a.u(t2) = src.y(t2) = 1.0.
            assert_eq!(slaves[b].u, 1.0, "reversed = {reversed}");
        }
    }

    #[test]
    fn jacobi_does_not_depend_on_the_order_of_the_transfers() {
        let results: Vec<f64> = [false, true]
            .iter()
            .map(|&rev| {
                let (slaves, mut c) = chain(true, false, Algorithm::Jacobi);
                if rev {
                    c.transfers.reverse();
                }
                run(slaves, c, 5)[2].u
            })
            .collect();
        assert_eq!(results[0], results[1]);
    }

    #[test]
    fn gauss_seidel_passes_values_without_delay_along_the_order() {
        let (slaves, c) = chain(true, false, Algorithm::GaussSeidel);
        let mut slaves = run(slaves, c, 4);
        // The source steps first; a and b read its new output through feedthrough in the same step.
        assert_eq!(y_of(&mut slaves, 0), 2.0);
        assert_eq!(slaves[1].u, 2.0, "a reads src's output after src's step");
        assert_eq!(slaves[2].u, 2.0, "b sees a's feedthrough of the same step");
    }

    #[test]
    fn gauss_seidel_steps_in_the_given_order_and_sets_inputs_just_before() {
        let (mut slaves, mut c) = chain(false, false, Algorithm::GaussSeidel);
        c.order = vec![2, 1, 0];
        c.initialize(&mut slaves, 0.0).unwrap();
        let log = slaves[0].calls.clone();
        log.borrow_mut().clear();
        c.step(&mut slaves, 0.0, 0.5).unwrap();
        let got: Vec<String> = log
            .borrow()
            .iter()
            .filter(|c| c.contains("step") || c.contains("set"))
            .cloned()
            .collect();
        assert_eq!(
            got,
            [
                "b.set=0",
                "b.step(0)",
                "a.set=0",
                "a.step(0)",
                "src.step(0)"
            ]
        );
    }

    #[test]
    fn jacobi_reads_every_output_before_setting_any_input_then_steps_all() {
        let (mut slaves, mut c) = chain(false, false, Algorithm::Jacobi);
        c.initialize(&mut slaves, 0.0).unwrap();
        let log = slaves[0].calls.clone();
        log.borrow_mut().clear();
        c.step(&mut slaves, 0.0, 0.5).unwrap();
        let kinds: Vec<char> = log
            .borrow()
            .iter()
            .map(|c| {
                if c.contains("get") {
                    'g'
                } else if c.contains("set") {
                    's'
                } else {
                    'd'
                }
            })
            .collect();
        assert_eq!(kinds, ['g', 'g', 's', 's', 'd', 'd', 'd']);
    }

    #[test]
    fn initialization_propagates_start_values_along_the_order() {
        let log = calls();
        let mut src = Mock::new("src", &log);
        src.state = 3.0;
        let mut a = Mock::new("a", &log);
        a.feedthrough = true;
        let b = Mock::new("b", &log);
        let mut slaves = vec![src, a, b];
        let mut c = Coupling {
            algorithm: Algorithm::Jacobi,
            order: vec![0, 1, 2],
            transfers: vec![wire(1, 2), wire(0, 1)],
            inputs: Vec::new(),
        };
        c.initialize(&mut slaves, 0.0).unwrap();
        assert_eq!(slaves[1].u, 3.0);
        assert_eq!(slaves[2].u, 3.0, "through a's feedthrough, in one pass");
        let l = log.borrow();
        let enter = l.iter().position(|c| c == "b.enter").unwrap();
        let exit = l.iter().position(|c| c == "src.exit").unwrap();
        let first_set = l.iter().position(|c| c.contains("set")).unwrap();
        assert!(enter < first_set && first_set < exit, "{l:?}");
    }

    #[test]
    fn a_failing_slave_stops_the_step_with_its_name_and_time() {
        let (mut slaves, mut c) = chain(false, false, Algorithm::Jacobi);
        slaves[1].fail_at = Some(1.0);
        c.initialize(&mut slaves, 0.0).unwrap();
        c.step(&mut slaves, 0.0, 0.5).unwrap();
        c.step(&mut slaves, 0.5, 0.5).unwrap();
        let e = c.step(&mut slaves, 1.0, 0.5).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("\"a\"") && msg.contains("at t = 1"), "{msg}");
        assert_eq!(e.exit_code(), 1);
    }

    #[test]
    fn every_type_travels_by_its_own_functions() {
        use super::mock::Store;
        let mut src = Store::default();
        src.reals.insert(1, 0.25);
        src.ints.insert(2, 7);
        src.bools.insert(3, 1);
        src.strings.insert(4, "hello".into());
        let mut slaves = vec![src, Store::default()];
        let mut c = Coupling {
            algorithm: Algorithm::Jacobi,
            order: vec![0, 1],
            transfers: vec![
                Transfer::new(0, 1, BaseType::Real, vec![1], vec![10]),
                Transfer::new(0, 1, BaseType::Integer, vec![2], vec![20]),
                Transfer::new(0, 1, BaseType::Enumeration, vec![2], vec![21]),
                Transfer::new(0, 1, BaseType::Boolean, vec![3], vec![30]),
                Transfer::new(0, 1, BaseType::String, vec![4], vec![40]),
            ],
            inputs: Vec::new(),
        };
        c.initialize(&mut slaves, 0.0).unwrap();
        c.step(&mut slaves, 0.0, 0.5).unwrap();
        let d = &slaves[1];
        assert_eq!(d.reals.get(&10), Some(&0.25));
        // The Integers were read at t = 0 (7), set, then the destination stepped (+1).
        assert_eq!(d.ints.get(&20), Some(&8));
        assert_eq!(
            d.ints.get(&21),
            Some(&8),
            "an Enumeration travels as Integer"
        );
        assert_eq!(d.bools.get(&30), Some(&1));
        assert_eq!(d.strings.get(&40).map(String::as_str), Some("hello"));
        assert!(!d.ints.contains_key(&30) && !d.reals.contains_key(&20));
    }

    #[test]
    fn a_value_slice_of_the_wrong_length_is_an_error() {
        let log = calls();
        let mut m = Mock::new("m", &log);
        let mut out = [0.0; 1];
        let e = m.get_real(&[0, 1], &mut out).unwrap_err();
        assert!(
            e.to_string().contains("2 value references and 1 values"),
            "{e}"
        );
    }
}
