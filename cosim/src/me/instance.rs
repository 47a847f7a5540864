//! [`MeInstance`]: a Model Exchange instance and its integration (see the module above).

use super::cvode::{Cvode, Fail, Problem, Reached};
use super::{JacobianSource, Method, SolverOptions, SolverStats};
use crate::Error;
use crate::fmu::{Instance, Interface};
use crate::slave::Slave;
use fmi_sys::fmi2 as sys;
use model_description::VariableKind;

/// The most internal steps CVODE may take within one communication step.
const MAX_STEPS: u64 = 1_000_000;

/// fmi2GetDirectionalDerivative as the loaded binary exports it.
type DirectionalDerivative = unsafe extern "C" fn(
    sys::fmi2Component,
    *const sys::fmi2ValueReference,
    usize,
    *const sys::fmi2ValueReference,
    usize,
    *const sys::fmi2Real,
    *mut sys::fmi2Real,
) -> sys::fmi2Status;

/// The instance, its ME functions and its layout, as the integrator's callbacks see them.
struct Model {
    inst: Instance,
    me: fmi2_abi::ModelExchangeFunctions,
    dd: Option<DirectionalDerivative>,
    state_vrs: Vec<u32>,
    derivative_vrs: Vec<u32>,
    /// The derivatives' names, for messages.
    derivative_names: Vec<String>,
    nz: usize,
    /// What went wrong inside a callback, for the error CVODE's failure becomes.
    failure: Option<Error>,
    directional_calls: u64,
}

impl Model {
    fn status(&mut self, function: &str, s: sys::fmi2Status) -> Result<(), Error> {
        self.inst.check(function, s)
    }
    fn set_time(&mut self, t: f64) -> Result<(), Error> {
        // SAFETY: live ME instance.
        let s = unsafe { (self.me.fmi2SetTime)(self.inst.comp, t) };
        self.status("fmi2SetTime", s)
    }
    fn set_states(&mut self, x: &[f64]) -> Result<(), Error> {
        if x.is_empty() || x.len() != self.state_vrs.len() {
            return Ok(()); // the stand-in state of an FMU without states
        }
        // SAFETY: live ME instance, nx values.
        let s = unsafe { (self.me.fmi2SetContinuousStates)(self.inst.comp, x.as_ptr(), x.len()) };
        self.status("fmi2SetContinuousStates", s)
    }
    fn states(&mut self) -> Result<Vec<f64>, Error> {
        let mut x = vec![0.0; self.state_vrs.len()];
        // SAFETY: live ME instance, nx values.
        let s =
            unsafe { (self.me.fmi2GetContinuousStates)(self.inst.comp, x.as_mut_ptr(), x.len()) };
        self.status("fmi2GetContinuousStates", s)?;
        Ok(x)
    }
    fn nominals(&mut self) -> Result<Vec<f64>, Error> {
        let mut x = vec![1.0; self.state_vrs.len()];
        // SAFETY: live ME instance, nx values.
        let s = unsafe {
            (self.me.fmi2GetNominalsOfContinuousStates)(self.inst.comp, x.as_mut_ptr(), x.len())
        };
        self.status("fmi2GetNominalsOfContinuousStates", s)?;
        Ok(x.into_iter()
            .map(|v| if v.is_finite() && v > 0.0 { v } else { 1.0 })
            .collect())
    }
    fn indicators(&mut self, z: &mut [f64]) -> Result<(), Error> {
        if z.is_empty() {
            return Ok(());
        }
        // SAFETY: live ME instance, nz values.
        let s =
            unsafe { (self.me.fmi2GetEventIndicators)(self.inst.comp, z.as_mut_ptr(), z.len()) };
        self.status("fmi2GetEventIndicators", s)
    }
    fn enter_event_mode(&mut self) -> Result<(), Error> {
        // SAFETY: live ME instance.
        let s = unsafe { (self.me.fmi2EnterEventMode)(self.inst.comp) };
        self.status("fmi2EnterEventMode", s)
    }
    fn enter_continuous_time_mode(&mut self) -> Result<(), Error> {
        // SAFETY: live ME instance.
        let s = unsafe { (self.me.fmi2EnterContinuousTimeMode)(self.inst.comp) };
        self.status("fmi2EnterContinuousTimeMode", s)
    }
    /// fmi2NewDiscreteStates until the FMU needs no more: (terminate, next time event, nominals
    /// changed).
    fn event_iteration(&mut self) -> Result<(bool, Option<f64>, bool), Error> {
        let mut changed = false;
        for _ in 0..10_000 {
            let mut info = sys::fmi2EventInfo {
                newDiscreteStatesNeeded: 0,
                terminateSimulation: 0,
                nominalsOfContinuousStatesChanged: 0,
                valuesOfContinuousStatesChanged: 0,
                nextEventTimeDefined: 0,
                nextEventTime: 0.0,
            };
            // SAFETY: live ME instance, one event info to fill.
            let s = unsafe { (self.me.fmi2NewDiscreteStates)(self.inst.comp, &mut info) };
            self.status("fmi2NewDiscreteStates", s)?;
            changed |= info.nominalsOfContinuousStatesChanged != 0;
            let next = (info.nextEventTimeDefined != 0).then_some(info.nextEventTime);
            if info.terminateSimulation != 0 {
                return Ok((true, next, changed));
            }
            if info.newDiscreteStatesNeeded == 0 {
                return Ok((false, next, changed));
            }
        }
        Err(Error::System(format!(
            "instance \"{}\": the event iteration did not converge in 10,000 calls of \
             fmi2NewDiscreteStates",
            self.inst.name
        )))
    }
    /// fmi2CompletedIntegratorStep: (enter event mode, terminate).
    fn completed_step(&mut self) -> Result<(bool, bool), Error> {
        let (mut event, mut stop) = (0, 0);
        // SAFETY: live ME instance, two out values.
        let s = unsafe {
            (self.me.fmi2CompletedIntegratorStep)(self.inst.comp, 1, &mut event, &mut stop)
        };
        self.status("fmi2CompletedIntegratorStep", s)?;
        Ok((event != 0, stop != 0))
    }
    fn fail(&mut self, e: Error) -> Result<(), Fail> {
        self.failure.get_or_insert(e);
        Err(Fail::Fatal)
    }
    /// A failure CVODE may retry with a smaller step; the message is kept for the case it gives
    /// up (the last one wins).
    fn retry(&mut self, e: Error) -> Result<(), Fail> {
        self.failure = Some(e);
        Err(Fail::Recoverable)
    }
}

impl Problem for Model {
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Fail> {
        if x.len() != self.state_vrs.len() {
            dx.fill(0.0);
            return self.set_time(t).or_else(|e| self.fail(e));
        }
        if let Err(e) = self.set_time(t).and_then(|()| self.set_states(x)) {
            return self.fail(e);
        }
        // SAFETY: live ME instance, nx values.
        let s = unsafe { (self.me.fmi2GetDerivatives)(self.inst.comp, dx.as_mut_ptr(), dx.len()) };
        if s == sys::fmi2Status_fmi2Discard {
            // FMI 2.0 section 2.1.3: for Model Exchange, a discarded call asks for a smaller step.
            let e = self.discard("fmi2GetDerivatives", t);
            return self.retry(e);
        }
        if let Err(e) = self.status("fmi2GetDerivatives", s) {
            return self.fail(e);
        }
        if let Some(k) = dx.iter().position(|v| !v.is_finite()) {
            let e = Error::System(format!(
                "instance \"{}\": fmi2GetDerivatives gives {} = {} at t = {t}",
                self.inst.name, self.derivative_names[k], dx[k]
            ));
            return self.retry(e);
        }
        Ok(())
    }
    fn roots(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), Fail> {
        let r = self
            .set_time(t)
            .and_then(|()| self.set_states(x))
            .and_then(|()| self.indicators(g));
        if let Err(e) = r {
            return self.fail(e);
        }
        if let Some(k) = g.iter().position(|v| !v.is_finite()) {
            let e = Error::System(format!(
                "instance \"{}\": fmi2GetEventIndicators gives indicator {} = {} at t = {t}",
                self.inst.name,
                k + 1,
                g[k]
            ));
            return self.fail(e);
        }
        Ok(())
    }
    fn jacobian(&mut self, t: f64, x: &[f64], jac: &mut [f64]) -> Result<(), Fail> {
        let Some(dd) = self.dd else {
            return Err(Fail::Fatal);
        };
        if let Err(e) = self.set_time(t).and_then(|()| self.set_states(x)) {
            return self.fail(e);
        }
        let n = x.len();
        for j in 0..n {
            let column = &mut jac[j * n..(j + 1) * n];
            self.directional_calls += 1;
            // SAFETY: live ME instance; n unknowns, one known and its seed.
            let s = unsafe {
                dd(
                    self.inst.comp,
                    self.derivative_vrs.as_ptr(),
                    n,
                    &self.state_vrs[j],
                    1,
                    &1.0,
                    column.as_mut_ptr(),
                )
            };
            if s == sys::fmi2Status_fmi2Discard {
                let e = self.discard("fmi2GetDirectionalDerivative", t);
                return self.retry(e);
            }
            if let Err(e) = self.status("fmi2GetDirectionalDerivative", s) {
                return self.fail(e);
            }
            if column.iter().any(|v| !v.is_finite()) {
                let e = Error::System(format!(
                    "instance \"{}\": fmi2GetDirectionalDerivative gives a non-finite value for \
                     the column of state {} at t = {t}",
                    self.inst.name,
                    j + 1
                ));
                return self.retry(e);
            }
        }
        Ok(())
    }
}

impl Model {
    fn discard(&self, function: &str, t: f64) -> Error {
        Error::Fmi {
            instance: self.inst.name.clone(),
            function: function.into(),
            status: "fmi2Discard".into(),
            message: format!(
                "at t = {t}: {}",
                self.inst.last_message().unwrap_or_default()
            ),
        }
    }
}

/// A Model Exchange instance of an FMU, integrated by the master: a [`Slave`].
pub struct MeInstance {
    model: Model,
    opts: SolverOptions,
    solver: Option<Cvode>,
    x: Vec<f64>,
    atol: Vec<f64>,
    t: f64,
    next_time_event: Option<f64>,
    completed_needed: bool,
    /// Set by an input change: the integrator starts again at the step.
    restart: bool,
    /// Set by an input that changed: event mode before the next step.
    event_pending: bool,
    in_continuous_time: bool,
    /// The values set last, by type and value reference (to tell an input that changed).
    last: Last,
    stats: SolverStats,
    terminated: bool,
}

impl MeInstance {
    /// Instantiate `fmu` as Model Exchange and prepare its integration with `opts`.
    pub fn new(
        fmu: std::sync::Arc<crate::fmu::Fmu>,
        name: &str,
        sink: Option<crate::fmu::LogSink>,
        opts: SolverOptions,
    ) -> Result<MeInstance, Error> {
        let inst = Instance::new_as(fmu.clone(), name, sink, Interface::ModelExchange)?;
        let me = fmu.me().ok_or_else(|| {
            Error::System(format!(
                "instance \"{name}\": the FMU has no Model Exchange functions"
            ))
        })?;
        let md = &fmu.md;
        let vars = &md.model_variables.variables;
        let mut state_vrs = Vec::new();
        let mut derivative_vrs = Vec::new();
        let mut derivative_names = Vec::new();
        for u in md
            .model_structure
            .derivatives
            .as_ref()
            .map_or(&[][..], |d| &d.unknowns)
        {
            let bad = || {
                Error::System(format!(
                    "instance \"{name}\": the FMU's <Derivatives> lists index {}, which is not a \
                     Real variable with a derivative= attribute",
                    u.index
                ))
            };
            let der = vars
                .get((u.index as usize).wrapping_sub(1))
                .ok_or_else(bad)?;
            let VariableKind::Real(r) = &der.kind else {
                return Err(bad());
            };
            let state = r
                .derivative
                .and_then(|i| vars.get((i as usize).wrapping_sub(1)))
                .ok_or_else(bad)?;
            derivative_vrs.push(der.value_reference);
            derivative_names.push(der.name.clone());
            state_vrs.push(state.value_reference);
        }
        let me_flags = md.model_exchange.as_ref();
        let provides_dd = me_flags.is_some_and(|m| m.provides_directional_derivative);
        let dd = match opts.jacobian {
            JacobianSource::FiniteDifferences => None,
            _ if opts.method == Method::Adams => None,
            JacobianSource::Auto => provides_dd.then_some(inst.api.fmi2GetDirectionalDerivative),
            JacobianSource::Directional if provides_dd => {
                Some(inst.api.fmi2GetDirectionalDerivative)
            }
            JacobianSource::Directional => {
                return Err(Error::System(format!(
                    "instance \"{name}\": solver jacobian = \"directional\", but the FMU does not \
                     provide directional derivatives (providesDirectionalDerivative is false)"
                )));
            }
        };
        if !(opts.rtol.is_finite() && opts.rtol > 0.0 && opts.atol.is_finite() && opts.atol > 0.0)
            || opts.max_step.is_some_and(|h| !(h.is_finite() && h > 0.0))
        {
            return Err(Error::System(format!(
                "instance \"{name}\": solver rtol and atol must be positive numbers and max_step, \
                 when given, a positive step (got rtol = {}, atol = {}, max_step = {:?})",
                opts.rtol, opts.atol, opts.max_step
            )));
        }
        Ok(MeInstance {
            model: Model {
                inst,
                me,
                dd,
                state_vrs,
                derivative_vrs,
                derivative_names,
                nz: md.number_of_event_indicators.unwrap_or(0) as usize,
                failure: None,
                directional_calls: 0,
            },
            completed_needed: !me_flags.is_some_and(|m| m.completed_integrator_step_not_needed),
            opts,
            solver: None,
            x: Vec::new(),
            atol: Vec::new(),
            t: 0.0,
            next_time_event: None,
            restart: true,
            event_pending: false,
            in_continuous_time: false,
            last: Last::default(),
            stats: SolverStats::default(),
            terminated: false,
        })
    }

    /// The instance underneath (its FMU, name, log and call counts).
    pub fn instance(&self) -> &Instance {
        &self.model.inst
    }

    /// The number of continuous states.
    pub fn states(&self) -> usize {
        self.model.state_vrs.len()
    }

    /// What the integration cost so far.
    pub fn stats(&self) -> SolverStats {
        let mut s = self.stats;
        if let Some(c) = &self.solver {
            let c = c.stats();
            s.steps += c.steps;
            s.rejected += c.rejected;
            s.rhs += c.rhs;
            s.jacobians += c.jacobians;
            s.rhs_for_jacobian += c.rhs_for_jacobian;
            s.root_evaluations += c.root_evaluations;
        }
        s.directional_derivatives = self.model.directional_calls;
        s
    }

    /// The solver options.
    pub fn options(&self) -> &SolverOptions {
        &self.opts
    }

    fn name(&self) -> String {
        self.model.inst.name.clone()
    }

    fn solver_error(&mut self, function: &str, why: String, t: f64) -> Error {
        if let Some(e) = self.model.failure.take() {
            return e;
        }
        Error::Fmi {
            instance: self.name(),
            function: function.into(),
            status: "solver failure".into(),
            message: format!("CVODE ({}) at t = {t}: {why}", self.opts.method_name()),
        }
    }

    /// Event mode at the current time: the event iteration, then continuous-time mode again with
    /// the states read back. Returns whether the FMU ended the simulation.
    fn handle_event(&mut self, already_in_event_mode: bool) -> Result<bool, Error> {
        if !already_in_event_mode {
            self.model.enter_event_mode()?;
        }
        self.in_continuous_time = false;
        let (terminate, next, nominals) = self.model.event_iteration()?;
        self.next_time_event = next;
        if terminate {
            self.terminated = true;
            return Ok(true);
        }
        self.model.enter_continuous_time_mode()?;
        self.in_continuous_time = true;
        if nominals && !self.model.state_vrs.is_empty() {
            let n = self.model.nominals()?;
            self.atol = n.iter().map(|v| self.opts.atol * v).collect();
            if let Some(s) = self.solver.as_mut() {
                s.set_atol(&self.atol).map_err(Error::System)?;
            }
        }
        // The states are read back after every event: an FMU may change them and, against the
        // standard, not say so.
        self.x = self.model.states()?;
        self.restart = true;
        Ok(false)
    }

    fn ensure_solver(&mut self) -> Result<(), Error> {
        let nx = self.model.state_vrs.len();
        // An FMU without states gets one stand-in state with derivative zero, so that CVODE can
        // still find the roots of its indicators and stop at its time events.
        let x: Vec<f64> = if nx == 0 { vec![0.0] } else { self.x.clone() };
        match &mut self.solver {
            Some(s) => {
                let t = self.t;
                s.reinit(t, &x).map_err(Error::System)?;
            }
            None => {
                if self.atol.is_empty() {
                    let nominals = if nx == 0 {
                        vec![1.0]
                    } else {
                        self.model.nominals()?
                    };
                    self.atol = nominals.iter().map(|n| self.opts.atol * n).collect();
                }
                let s = Cvode::new(
                    self.t,
                    &x,
                    &self.atol,
                    self.model.nz,
                    &self.opts,
                    self.model.dd.is_some() && nx > 0,
                )
                .map_err(|why| Error::System(format!("instance \"{}\": {why}", self.name())))?;
                self.solver = Some(s);
            }
        }
        self.stats.starts += 1;
        self.restart = false;
        Ok(())
    }

    /// Where the FMU is left after the integrator's last call: at (t, x).
    fn settle(&mut self, t: f64) -> Result<(), Error> {
        self.t = t;
        self.model.set_time(t)?;
        let x = self.x.clone();
        self.model.set_states(&x)
    }

    fn advance(&mut self, end: f64) -> Result<(), Error> {
        // Time events within one round-off of the end belong to this step.
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
        // Events and internal steps that do not let time move on (an FMU that keeps announcing
        // the present, a step size below round-off), and internal steps in all: each bounded, so
        // that a bad FMU ends the run with a reason instead of holding it.
        let (mut events_here, mut stuck, mut here) = (0u32, 0u32, self.t);
        let mut steps = 0u64;
        loop {
            if self.t > here {
                (events_here, stuck, here) = (0, 0, self.t);
            }
            if events_here > 1000 || stuck > 100 {
                return Err(Error::System(format!(
                    "instance \"{}\": {} at t = {} without time moving on",
                    self.name(),
                    if events_here > 1000 {
                        "more than 1,000 events"
                    } else {
                        "100 internal steps"
                    },
                    self.t
                )));
            }
            if steps > MAX_STEPS {
                return Err(Error::System(format!(
                    "instance \"{}\": more than {MAX_STEPS} internal steps of CVODE within one \
                     communication step (at t = {}); a stiff system wants method = \"bdf\", a \
                     very small max_step a larger one",
                    self.name(),
                    self.t
                )));
            }
            if self.terminated {
                return Err(Error::Terminated {
                    instance: self.name(),
                    time: self.t,
                    message: String::new(),
                });
            }
            if let Some(te) = self.next_time_event
                && (te <= self.t || close(te, self.t))
            {
                self.settle(te.max(self.t))?;
                self.stats.time_events += 1;
                events_here += 1;
                self.handle_event(false)?;
                continue;
            }
            if close(self.t, end) {
                self.t = end;
                return self.settle(end);
            }
            if self.restart {
                self.ensure_solver()?;
            }
            let stop = match self.next_time_event {
                Some(te) if te < end => te,
                _ => end,
            };
            let Some(solver) = self.solver.as_mut() else {
                return Err(Error::System("the integrator is missing".into()));
            };
            let before = self.t;
            steps += 1;
            let step = solver.step(&mut self.model, stop);
            let (t, reached) = match step {
                Ok(r) => r,
                Err(why) => return Err(self.solver_error("CVode", why, self.t)),
            };
            let y = solver.y().to_vec();
            if !self.model.state_vrs.is_empty() {
                self.x = y;
            }
            let t = if reached == Reached::Stop { stop } else { t };
            if t <= before {
                stuck += 1;
            }
            self.settle(t)?;
            let mut event = reached == Reached::Root;
            if event {
                self.stats.state_events += 1;
            }
            if self.completed_needed {
                let (asked, stop_now) = self.model.completed_step()?;
                if stop_now {
                    self.terminated = true;
                    continue;
                }
                if asked {
                    self.stats.step_events += 1;
                    event = true;
                }
            }
            if event {
                events_here += 1;
                self.handle_event(false)?;
            }
        }
    }

    /// An input or parameter changes: FMI 2.0 section 3.1 makes that an external event, so the
    /// instance goes into event mode (where any input may be set), and the event iteration runs at
    /// the start of the next step. Outside continuous-time mode (initialization, event mode) there
    /// is nothing to do.
    fn changing(&mut self) -> Result<(), Error> {
        if self.in_continuous_time {
            self.model.enter_event_mode()?;
            self.in_continuous_time = false;
            self.event_pending = true;
        }
        self.restart = true;
        Ok(())
    }
}

impl Slave for MeInstance {
    fn name(&self) -> &str {
        &self.model.inst.name
    }
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        self.t = start;
        // The tolerance an ME FMU is told is the integrator's (for its own inner iterations).
        let tol = tolerance.or(Some(self.opts.rtol));
        self.model.inst.setup_experiment(tol, start, stop)
    }
    fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        self.model.inst.enter_initialization_mode()
    }
    fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        self.model.inst.exit_initialization_mode()?;
        // Event mode: the first event iteration, then continuous-time mode.
        self.handle_event(true)?;
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        if self.event_pending {
            self.event_pending = false;
            // In event mode since the input was set, at the time and states of the last step's
            // end (fmi2SetContinuousStates is not allowed here, and not needed).
            self.t = t;
            self.model.set_time(t)?;
            if self.handle_event(true)? {
                return Err(Error::Terminated {
                    instance: self.name(),
                    time: t,
                    message: String::new(),
                });
            }
        }
        self.t = t;
        self.advance(t + h)
    }
    fn terminate(&mut self) -> Result<(), Error> {
        self.model.inst.terminate()
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Error> {
        self.model.inst.get_real(vr, out)
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Error> {
        // A value set again unchanged is no event (a master sets every connected input before
        // every step, whether it changed or not).
        if self.last.same(&self.last.reals, vr, values) {
            return Ok(());
        }
        self.changing()?;
        self.model.inst.set_real(vr, values)?;
        Last::keep(&mut self.last.reals, vr, values);
        Ok(())
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.model.inst.get_integer(vr, out)
    }
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        if self.last.same(&self.last.integers, vr, values) {
            return Ok(());
        }
        self.changing()?;
        self.model.inst.set_integer(vr, values)?;
        Last::keep(&mut self.last.integers, vr, values);
        Ok(())
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        self.model.inst.get_boolean(vr, out)
    }
    fn set_boolean(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        if self.last.same(&self.last.booleans, vr, values) {
            return Ok(());
        }
        self.changing()?;
        self.model.inst.set_boolean(vr, values)?;
        Last::keep(&mut self.last.booleans, vr, values);
        Ok(())
    }
    fn get_string(&mut self, vr: u32) -> Result<String, Error> {
        self.model.inst.get_string(vr)
    }
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), Error> {
        if self.in_continuous_time && self.last.strings.get(&vr).is_some_and(|v| v == value) {
            return Ok(());
        }
        self.changing()?;
        self.model.inst.set_string(vr, value)?;
        self.last.strings.insert(vr, value.to_owned());
        Ok(())
    }
}

/// The values an instance was given last, per type, by value reference.
#[derive(Default)]
struct Last {
    reals: std::collections::HashMap<u32, f64>,
    integers: std::collections::HashMap<u32, i32>,
    booleans: std::collections::HashMap<u32, i32>,
    strings: std::collections::HashMap<u32, String>,
}

impl Last {
    /// Whether every value is the one set last (bit for bit for Reals).
    fn same<T: Copy + PartialEq + Bits>(
        &self,
        kept: &std::collections::HashMap<u32, T>,
        vr: &[u32],
        values: &[T],
    ) -> bool {
        vr.len() == values.len()
            && vr
                .iter()
                .zip(values)
                .all(|(r, v)| kept.get(r).is_some_and(|old| old.bits() == v.bits()))
    }
    fn keep<T: Copy>(kept: &mut std::collections::HashMap<u32, T>, vr: &[u32], values: &[T]) {
        for (r, v) in vr.iter().zip(values) {
            kept.insert(*r, *v);
        }
    }
}

/// A value's identity: the bits of a Real (so that -0.0 differs from 0.0 and NaN is itself).
trait Bits {
    fn bits(&self) -> u64;
}
impl Bits for f64 {
    fn bits(&self) -> u64 {
        self.to_bits()
    }
}
impl Bits for i32 {
    fn bits(&self) -> u64 {
        u64::from(*self as u32)
    }
}
