//! SUNDIALS' CVODE behind a small safe interface: one integrator for `n` states with `g` root
//! functions, stepped one internal step at a time up to a stop time, so that its host can call
//! fmi2CompletedIntegratorStep after every step and stop at state and time events.
//!
//! The right-hand side, the root functions and the Jacobian come from a [`Problem`] handed to each
//! [`Cvode::step`] call: CVODE calls back into it only during that call, so the problem can borrow
//! the FMU instance without the integrator owning it. CVODE's `user_data` (and its error handler's
//! data) is one heap cell of the integrator's, `Shared`, registered once before the linear solver
//! is attached (the linear solver keeps its own copy of the pointer); each step puts the problem
//! into it and takes it out again.

use super::{Method, SolverOptions, SolverStats};
use std::ffi::{CStr, c_char, c_int, c_long, c_void};
use std::ptr;
use sundials_sys as sun;

/// Why a callback failed: CVODE retries a recoverable failure with a smaller step (FMI 2.0's
/// fmi2Discard of a Model Exchange function, a non-finite derivative), ends the integration on a
/// fatal one. The problem keeps the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Fail {
    /// Try again with a smaller step.
    Recoverable,
    /// Stop.
    Fatal,
}

/// What CVODE integrates: the derivatives, the event indicators and (optionally) the Jacobian of
/// the derivatives with respect to the states.
pub(crate) trait Problem {
    /// dx = f(t, x).
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), Fail>;
    /// The event indicators at (t, x).
    fn roots(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), Fail>;
    /// The Jacobian df/dx at (t, x), column-major into `jac` (n × n). Called only when the solver
    /// was created with `jacobian = true`.
    fn jacobian(&mut self, t: f64, x: &[f64], jac: &mut [f64]) -> Result<(), Fail>;
}

/// How an internal step ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Reached {
    /// An internal step, short of the stop time.
    Step,
    /// The stop time.
    Stop,
    /// A root of an event indicator (a state event).
    Root,
}

/// A CVODE integrator and what it owns (context, state vector, matrix and solvers).
pub(crate) struct Cvode {
    ctx: sun::SUNContext,
    mem: *mut c_void,
    y: sun::N_Vector,
    atol: sun::N_Vector,
    matrix: sun::SUNMatrix,
    linear: sun::SUNLinearSolver,
    nonlinear: sun::SUNNonlinearSolver,
    n: usize,
    rtol: f64,
    /// The cell the callbacks read, from `Box::into_raw`, freed in `Drop` after CVODE.
    shared: *mut Shared,
    /// Counts of the integrators before the last re-initialisation (CVodeReInit resets CVODE's).
    done: SolverStats,
}

/// What the callbacks read: the problem of the step in progress, the number of root functions
/// (CVODE's root array has no length of its own) and CVODE's last error message.
struct Shared {
    problem: Option<*mut (dyn Problem + 'static)>,
    roots: usize,
    message: String,
}

fn slice<'a>(v: sun::N_Vector, n: usize) -> &'a [f64] {
    // SAFETY: `v` is a serial vector of length `n` made by this module; CVODE passes only such
    // vectors to the callbacks, valid for the callback's duration.
    unsafe { std::slice::from_raw_parts(sun::N_VGetArrayPointer(v), n) }
}

fn slice_mut<'a>(v: sun::N_Vector, n: usize) -> &'a mut [f64] {
    // SAFETY: as `slice`; CVODE gives the output vector to the callback alone.
    unsafe { std::slice::from_raw_parts_mut(sun::N_VGetArrayPointer(v), n) }
}

/// The problem of the step in progress behind `user_data`, with the number of root functions;
/// None outside a step.
///
/// # Safety
/// `user_data` is null or the integrator's `Shared` cell, and a problem in it is live (the step
/// that put it there is running).
unsafe fn problem<'a>(user_data: *mut c_void) -> Option<(&'a mut (dyn Problem + 'static), usize)> {
    let shared = user_data.cast::<Shared>();
    if shared.is_null() {
        return None;
    }
    // SAFETY: per the function's contract; the fields are read through the raw pointer, no
    // reference to the whole cell is kept.
    unsafe { (*shared).problem.map(|p| (&mut *p, (*shared).roots)) }
}

/// A callback's result as CVODE reads it: 0 success, 1 recoverable (a smaller step is tried), -1
/// unrecoverable; a panic inside the problem is an unrecoverable failure, never an unwind into C.
fn outcome(r: std::thread::Result<Result<(), Fail>>) -> c_int {
    match r {
        Ok(Ok(())) => 0,
        Ok(Err(Fail::Recoverable)) => 1,
        _ => -1,
    }
}

unsafe extern "C" fn rhs_cb(
    t: f64,
    y: sun::N_Vector,
    dy: sun::N_Vector,
    user: *mut c_void,
) -> c_int {
    // SAFETY: CVODE passes back the integrator's cell, and calls back only during a step.
    let Some((p, _)) = (unsafe { problem(user) }) else {
        return -1;
    };
    // SAFETY: `y` and `dy` are the integrator's vectors; their length is the problem's.
    let n = unsafe { sun::N_VGetLength_Serial(y) } as usize;
    outcome(std::panic::catch_unwind(std::panic::AssertUnwindSafe(
        || p.rhs(t, slice(y, n), slice_mut(dy, n)),
    )))
}

unsafe extern "C" fn root_cb(t: f64, y: sun::N_Vector, g: *mut f64, user: *mut c_void) -> c_int {
    // SAFETY: as in `rhs_cb`.
    let Some((p, ng)) = (unsafe { problem(user) }) else {
        return -1;
    };
    // SAFETY: as in `rhs_cb`; `g` has one entry per root function.
    let n = unsafe { sun::N_VGetLength_Serial(y) } as usize;
    // SAFETY: CVODE's array of `ng` root values, written by the callback alone.
    let g = unsafe { std::slice::from_raw_parts_mut(g, ng) };
    // A root function cannot ask for a smaller step: any failure is fatal.
    match outcome(std::panic::catch_unwind(std::panic::AssertUnwindSafe(
        || p.roots(t, slice(y, n), g),
    ))) {
        0 => 0,
        _ => -1,
    }
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn jac_cb(
    t: f64,
    y: sun::N_Vector,
    _fy: sun::N_Vector,
    jac: sun::SUNMatrix,
    user: *mut c_void,
    _t1: sun::N_Vector,
    _t2: sun::N_Vector,
    _t3: sun::N_Vector,
) -> c_int {
    // SAFETY: as in `rhs_cb`.
    let Some((p, _)) = (unsafe { problem(user) }) else {
        return -1;
    };
    // SAFETY: as in `rhs_cb`; a dense n × n matrix is one column-major block of n² values.
    let n = unsafe { sun::N_VGetLength_Serial(y) } as usize;
    // SAFETY: the dense matrix this module made, n × n, its data contiguous.
    let data = unsafe { std::slice::from_raw_parts_mut(sun::SUNDenseMatrix_Data(jac), n * n) };
    outcome(std::panic::catch_unwind(std::panic::AssertUnwindSafe(
        || p.jacobian(t, slice(y, n), data),
    )))
}

unsafe extern "C" fn error_cb(
    code: c_int,
    module: *const c_char,
    function: *const c_char,
    msg: *mut c_char,
    user: *mut c_void,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: CVODE passes NUL-terminated strings, valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let shared = user.cast::<Shared>();
    if !shared.is_null() {
        let line = format!(
            "{} {} (flag {code}): {}",
            text(module),
            text(function),
            text(msg)
        );
        // SAFETY: `user` is the cell of the integrator that registered this handler; CVODE calls
        // it from within that integrator's functions, while no reference to the message is held.
        unsafe { (*shared).message = line };
    }
}

impl Cvode {
    /// An integrator for `x0.len()` states and `roots` root functions from `t0`; with `jacobian`
    /// the Newton iteration of BDF takes the problem's Jacobian, otherwise CVODE's difference
    /// quotients. `atol` is per state (the absolute tolerance scaled by each state's nominal).
    pub(crate) fn new(
        t0: f64,
        x0: &[f64],
        atol: &[f64],
        roots: usize,
        opts: &SolverOptions,
        jacobian: bool,
    ) -> Result<Cvode, String> {
        let n = x0.len();
        let mut s = Cvode {
            ctx: ptr::null_mut(),
            mem: ptr::null_mut(),
            y: ptr::null_mut(),
            atol: ptr::null_mut(),
            matrix: ptr::null_mut(),
            linear: ptr::null_mut(),
            nonlinear: ptr::null_mut(),
            n,
            rtol: opts.rtol,
            shared: Box::into_raw(Box::new(Shared {
                problem: None,
                roots,
                message: String::new(),
            })),
            done: SolverStats::default(),
        };
        // Every handle goes into `s` as soon as it exists, so that an early return frees it.
        // SAFETY: the SUNDIALS calls get valid arguments: handles made just before, lengths that
        // match; each result is checked before it is used.
        unsafe {
            if sun::SUNContext_Create(sun::comm_no_mpi(), &mut s.ctx) != 0 || s.ctx.is_null() {
                return Err("SUNContext_Create failed".into());
            }
            s.y = sun::N_VNew_Serial(n as sun::sunindextype, s.ctx);
            s.atol = sun::N_VNew_Serial(n as sun::sunindextype, s.ctx);
            if s.y.is_null() || s.atol.is_null() {
                return Err("N_VNew_Serial failed".into());
            }
            slice_mut(s.y, n).copy_from_slice(x0);
            slice_mut(s.atol, n).copy_from_slice(atol);
            let lmm = match opts.method {
                Method::Bdf => sun::CV_BDF,
                Method::Adams => sun::CV_ADAMS,
            };
            s.mem = sun::CVodeCreate(lmm, s.ctx);
            if s.mem.is_null() {
                return Err("CVodeCreate failed".into());
            }
            s.check(
                sun::CVodeSetErrHandlerFn(s.mem, Some(error_cb), s.shared.cast()),
                "CVodeSetErrHandlerFn",
            )?;
            // Before the linear solver: it copies the user data when it is attached.
            s.check(
                sun::CVodeSetUserData(s.mem, s.shared.cast()),
                "CVodeSetUserData",
            )?;
            s.check(sun::CVodeInit(s.mem, Some(rhs_cb), t0, s.y), "CVodeInit")?;
            s.check(
                sun::CVodeSVtolerances(s.mem, opts.rtol, s.atol),
                "CVodeSVtolerances",
            )?;
            if let Some(h) = opts.max_step {
                s.check(sun::CVodeSetMaxStep(s.mem, h), "CVodeSetMaxStep")?;
            }
            match opts.method {
                Method::Bdf => {
                    s.matrix =
                        sun::SUNDenseMatrix(n as sun::sunindextype, n as sun::sunindextype, s.ctx);
                    if s.matrix.is_null() {
                        return Err("SUNDenseMatrix failed".into());
                    }
                    s.linear = sun::SUNLinSol_Dense(s.y, s.matrix, s.ctx);
                    if s.linear.is_null() {
                        return Err("SUNLinSol_Dense failed".into());
                    }
                    s.check(
                        sun::CVodeSetLinearSolver(s.mem, s.linear, s.matrix),
                        "CVodeSetLinearSolver",
                    )?;
                    if jacobian {
                        s.check(sun::CVodeSetJacFn(s.mem, Some(jac_cb)), "CVodeSetJacFn")?;
                    }
                }
                Method::Adams => {
                    // Adams-Moulton with a fixed-point corrector: no Jacobian, the non-stiff method.
                    s.nonlinear = sun::SUNNonlinSol_FixedPoint(s.y, 0, s.ctx);
                    if s.nonlinear.is_null() {
                        return Err("SUNNonlinSol_FixedPoint failed".into());
                    }
                    s.check(
                        sun::CVodeSetNonlinearSolver(s.mem, s.nonlinear),
                        "CVodeSetNonlinearSolver",
                    )?;
                }
            }
            if roots > 0 {
                s.check(
                    sun::CVodeRootInit(s.mem, roots as c_int, Some(root_cb)),
                    "CVodeRootInit",
                )?;
            }
        }
        Ok(s)
    }

    /// CVODE's last error message.
    fn message(&self) -> String {
        // SAFETY: the cell is live for the integrator's life; no callback runs during this read.
        unsafe { (*self.shared).message.clone() }
    }

    fn check(&self, flag: c_int, function: &str) -> Result<(), String> {
        if flag >= 0 {
            return Ok(());
        }
        let message = self.message();
        Err(if message.is_empty() {
            format!("{function} returned {flag}")
        } else {
            format!("{function} returned {flag}: {message}")
        })
    }

    /// New absolute tolerances per state (after the FMU's nominals changed).
    pub(crate) fn set_atol(&mut self, atol: &[f64]) -> Result<(), String> {
        slice_mut(self.atol, self.n).copy_from_slice(atol);
        // SAFETY: live integrator and vector.
        self.check(
            unsafe { sun::CVodeSVtolerances(self.mem, self.rtol, self.atol) },
            "CVodeSVtolerances",
        )
    }

    /// Start again from (t0, x0), after an event or a change of the inputs: CVODE forgets its
    /// history (the next step is first order), keeps its options. Counts carry over.
    pub(crate) fn reinit(&mut self, t0: f64, x0: &[f64]) -> Result<(), String> {
        self.done = self.stats();
        slice_mut(self.y, self.n).copy_from_slice(x0);
        // SAFETY: live integrator and vector.
        self.check(
            unsafe { sun::CVodeReInit(self.mem, t0, self.y) },
            "CVodeReInit",
        )
    }

    /// One internal step towards `stop`, never past it. Returns the time reached and how.
    pub(crate) fn step(
        &mut self,
        problem: &mut dyn Problem,
        stop: f64,
    ) -> Result<(f64, Reached), String> {
        // SAFETY: only the lifetime is erased; the pointer is taken out of the cell again before
        // this function returns, and CVODE calls back only from within the CVode call below.
        let erased: *mut (dyn Problem + 'static) =
            unsafe { std::mem::transmute::<*mut (dyn Problem + '_), _>(problem) };
        let mut t = f64::NAN;
        // SAFETY: live integrator and cell; no callback runs outside the CVode call.
        let flag = unsafe {
            (*self.shared).message.clear();
            (*self.shared).problem = Some(erased);
            let stop_flag = sun::CVodeSetStopTime(self.mem, stop);
            let flag = if stop_flag < 0 {
                stop_flag
            } else {
                sun::CVode(self.mem, stop, self.y, &mut t, sun::CV_ONE_STEP)
            };
            (*self.shared).problem = None;
            flag
        };
        match flag {
            f if f < 0 => {
                let message = self.message();
                Err(if message.is_empty() {
                    format!("CVode failed with flag {flag} at t = {t}")
                } else {
                    message
                })
            }
            sun::CV_TSTOP_RETURN => Ok((t, Reached::Stop)),
            sun::CV_ROOT_RETURN => Ok((t, Reached::Root)),
            _ => Ok((
                t,
                if t >= stop {
                    Reached::Stop
                } else {
                    Reached::Step
                },
            )),
        }
    }

    /// The states at the time last reached.
    pub(crate) fn y(&self) -> &[f64] {
        slice(self.y, self.n)
    }

    /// CVODE's counts, with those before re-initialisations.
    pub(crate) fn stats(&self) -> SolverStats {
        let get = |f: unsafe extern "C" fn(*mut c_void, *mut c_long) -> c_int| {
            let mut v: c_long = 0;
            // SAFETY: live integrator, one out value.
            unsafe { f(self.mem, &mut v) };
            v.max(0) as u64
        };
        let mut s = self.done;
        s.steps += get(sun::CVodeGetNumSteps);
        s.rejected += get(sun::CVodeGetNumErrTestFails) + get(sun::CVodeGetNumNonlinSolvConvFails);
        s.rhs += get(sun::CVodeGetNumRhsEvals);
        // SAFETY: the cell is live; no callback runs during this read.
        let roots = unsafe { (*self.shared).roots };
        s.root_evaluations += if roots > 0 {
            get(sun::CVodeGetNumGEvals)
        } else {
            0
        };
        // The linear solver's counters are reset by the first step after a re-initialisation,
        // not by CVodeReInit: until that step they are the ones already counted.
        if !self.linear.is_null() && get(sun::CVodeGetNumSteps) > 0 {
            s.jacobians += get(sun::CVodeGetNumJacEvals);
            s.rhs_for_jacobian += get(sun::CVodeGetNumLinRhsEvals);
        }
        s
    }
}

impl Drop for Cvode {
    fn drop(&mut self) {
        // SAFETY: each handle is null or owned by this value and freed once, the integrator
        // before the solvers, matrix and vectors it uses, the context and the callbacks' cell
        // last (CVODE no longer calls back).
        unsafe {
            if !self.mem.is_null() {
                sun::CVodeFree(&mut self.mem);
            }
            if !self.linear.is_null() {
                sun::SUNLinSolFree(self.linear);
            }
            if !self.nonlinear.is_null() {
                sun::SUNNonlinSolFree(self.nonlinear);
            }
            if !self.matrix.is_null() {
                sun::SUNMatDestroy(self.matrix);
            }
            for v in [self.y, self.atol] {
                if !v.is_null() {
                    sun::N_VDestroy(v);
                }
            }
            if !self.ctx.is_null() {
                sun::SUNContext_Free(&mut self.ctx);
            }
            drop(Box::from_raw(self.shared));
        }
    }
}

// SAFETY: the integrator's memory is used only by the thread that owns the value (as
// `fmu::Instance`); SUNDIALS keeps no thread-local state of its own.
unsafe impl Send for Cvode {}
