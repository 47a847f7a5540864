//! Checking a system against its FMUs, and running it.
//!
//! Time is an integer tick: t_n = start + n·step, never an accumulated float. Coupling:
//! - **Jacobi**: at t_n every input is set from the outputs at t_n, then every instance steps to
//!   t_{n+1}. Every connection carries a one-step delay (what libcosim's fixed-step algorithm and
//!   fmpy's SSP runner do).
//! - **Gauss–Seidel**: instances step one after another in a fixed order; before its step an
//!   instance takes the latest outputs of the others. A connection from an instance earlier in the
//!   order carries no delay (its outputs are already at t_{n+1}... for a slave without feedthrough,
//!   the values it produced in its step from t_n); a connection from a later one carries one step.
//!
//! Rows are recorded at every communication point, after all instances reached it (row 0 after
//! initialization).

use crate::Error;
use crate::fmu::{Counts, Fmu, Instance};
use crate::system::{Algorithm, Port, System, Value};
use model_description::{BaseType, Causality, ScalarVariable, VariableKind};
use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Open every FMU a system uses, once each.
pub fn open_fmus(sys: &System) -> Result<HashMap<PathBuf, Arc<Fmu>>, Error> {
    let mut out = HashMap::new();
    for i in &sys.instances {
        if !out.contains_key(&i.fmu) {
            if !i.fmu.is_file() {
                return Err(Error::System(format!(
                    "instance \"{}\": the FMU {} does not exist",
                    i.name,
                    i.fmu.display()
                )));
            }
            out.insert(i.fmu.clone(), Fmu::open(&i.fmu)?);
        }
    }
    Ok(out)
}

fn var<'a>(fmu: &'a Fmu, port: &Port) -> Result<&'a ScalarVariable, Error> {
    fmu.md
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == port.variable)
        .ok_or_else(|| {
            Error::System(format!(
                "{port}: {} ({}) has no variable \"{}\"",
                port.instance,
                fmu.path.display(),
                port.variable
            ))
        })
}

fn api_type(b: BaseType) -> BaseType {
    if b == BaseType::Enumeration {
        BaseType::Integer
    } else {
        b
    }
}

/// A variable of an instance: (instance index, value reference).
type VarRef = (usize, u32);
/// Connections grouped by (source, destination, type): source and destination value references.
type Groups = BTreeMap<(usize, usize, u8), (Vec<u32>, Vec<u32>, BaseType)>;

/// One batch of values moved from one instance to another per step.
#[derive(Debug)]
struct Transfer {
    src: usize,
    dst: usize,
    ty: BaseType,
    src_vr: Vec<u32>,
    dst_vr: Vec<u32>,
    reals: Vec<f64>,
    ints: Vec<i32>,
}

/// The recorded variables of one instance and type, read in one call per row.
#[derive(Debug)]
struct RecordGroup {
    instance: usize,
    ty: BaseType,
    vrs: Vec<u32>,
    columns: Vec<usize>,
    reals: Vec<f64>,
    ints: Vec<i32>,
}

/// A system checked against its FMUs and ready to run.
#[derive(Debug)]
pub struct Plan {
    names: Vec<String>,
    fmus: Vec<Arc<Fmu>>,
    parameters: Vec<Vec<(u32, BaseType, Value, String)>>,
    transfers: Vec<Transfer>,
    /// Gauss–Seidel order (indices into the instances).
    pub order: Vec<usize>,
    record: Vec<(usize, u32, BaseType)>,
    record_groups: Vec<RecordGroup>,
    /// Column names of the recorded variables.
    pub columns: Vec<String>,
    /// Warnings found while checking (e.g. a possible algebraic loop).
    pub warnings: Vec<String>,
    algorithm: Algorithm,
    start: f64,
    start_ns: i64,
    step_ns: i64,
    steps: u64,
    stop: f64,
}

/// Gauss–Seidel order: `order` if the system gives one; otherwise a topological order of the
/// connection graph (an instance after those it reads from), ties and cycles broken by declaration
/// order. For the HAUV loop plant ⇄ controller this is the order of the file.
pub fn gauss_seidel_order(sys: &System) -> Vec<usize> {
    let idx = sys.instance_index();
    if let Some(o) = &sys.order {
        return o
            .iter()
            .filter_map(|n| idx.get(n.as_str()).copied())
            .collect();
    }
    let n = sys.instances.len();
    let mut preds = vec![std::collections::BTreeSet::new(); n];
    for c in &sys.connections {
        let (a, b) = (idx[c.from.instance.as_str()], idx[c.to.instance.as_str()]);
        if a != b {
            preds[b].insert(a);
        }
    }
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let next = (0..n)
            .find(|&i| !done[i] && preds[i].iter().all(|&p| done[p]))
            .or_else(|| (0..n).find(|&i| !done[i]));
        let Some(i) = next else { break };
        done[i] = true;
        order.push(i);
    }
    order
}

fn value_fits(v: &ScalarVariable, val: &Value) -> bool {
    matches!(
        (&v.kind, val),
        (VariableKind::Real(_), Value::Real(_) | Value::Integer(_))
            | (
                VariableKind::Integer(_) | VariableKind::Enumeration(_),
                Value::Integer(_)
            )
            | (VariableKind::Boolean(_), Value::Boolean(_))
            | (VariableKind::String(_), Value::String(_))
    )
}

/// Check a system against its FMUs: every variable exists, connections go from an output to an
/// input of the same type and unit, each input is connected at most once, every input is connected
/// or has a start value, parameters fit their variables; possible algebraic loops through direct
/// feedthrough are reported as warnings.
pub fn plan(sys: &System, fmus: &HashMap<PathBuf, Arc<Fmu>>) -> Result<Plan, Error> {
    sys.check_shape()?;
    let idx = sys.instance_index();
    let fmu_of: Vec<Arc<Fmu>> = sys
        .instances
        .iter()
        .map(|i| {
            fmus.get(&i.fmu).cloned().ok_or_else(|| {
                Error::System(format!(
                    "instance \"{}\": FMU {} was not opened",
                    i.name,
                    i.fmu.display()
                ))
            })
        })
        .collect::<Result<_, _>>()?;

    let mut parameters = Vec::new();
    for (k, inst) in sys.instances.iter().enumerate() {
        let mut ps = Vec::new();
        for (name, val) in &inst.parameters {
            let port = Port {
                instance: inst.name.clone(),
                variable: name.clone(),
            };
            let v = var(&fmu_of[k], &port)?;
            let settable = matches!(v.causality, Causality::Parameter | Causality::Input)
                || matches!(
                    v.effective_initial(),
                    Some(model_description::Initial::Exact | model_description::Initial::Approx)
                );
            if !settable || v.variability == model_description::Variability::Constant {
                return Err(Error::System(format!(
                    "{port}: cannot be given a value (causality {:?}, variability {:?})",
                    v.causality, v.variability
                )));
            }
            if !value_fits(v, val) {
                return Err(Error::System(format!(
                    "{port} = {val}: the variable is {:?}, the value is not",
                    v.base_type()
                )));
            }
            ps.push((
                v.value_reference,
                api_type(v.base_type()),
                val.clone(),
                name.clone(),
            ));
        }
        parameters.push(ps);
    }

    let mut connected: HashMap<(usize, u32), String> = HashMap::new();
    let mut groups: Groups = BTreeMap::new();
    let mut edges: Vec<(VarRef, VarRef)> = Vec::new();
    for c in &sys.connections {
        let (a, b) = (idx[c.from.instance.as_str()], idx[c.to.instance.as_str()]);
        let (vf, vt) = (var(&fmu_of[a], &c.from)?, var(&fmu_of[b], &c.to)?);
        let what = format!("connection {} -> {}", c.from, c.to);
        if !matches!(
            vf.causality,
            Causality::Output | Causality::CalculatedParameter
        ) {
            return Err(Error::System(format!(
                "{what}: {} is not an output (causality {:?})",
                c.from, vf.causality
            )));
        }
        if vt.causality != Causality::Input {
            return Err(Error::System(format!(
                "{what}: {} is not an input (causality {:?})",
                c.to, vt.causality
            )));
        }
        let (tf, tt) = (api_type(vf.base_type()), api_type(vt.base_type()));
        if tf != tt {
            return Err(Error::System(format!(
                "{what}: type mismatch, {tf:?} -> {tt:?}"
            )));
        }
        if let (Some(uf), Some(ut)) = (vf.unit(), vt.unit())
            && uf != ut
        {
            return Err(Error::System(format!(
                "{what}: unit mismatch, \"{uf}\" -> \"{ut}\""
            )));
        }
        if let Some(prev) = connected.insert((b, vt.value_reference), c.from.to_string()) {
            return Err(Error::System(format!(
                "{what}: {} is already connected to {prev}",
                c.to
            )));
        }
        let key = (a, b, tf as u8);
        let g = groups
            .entry(key)
            .or_insert_with(|| (Vec::new(), Vec::new(), tf));
        g.0.push(vf.value_reference);
        g.1.push(vt.value_reference);
        edges.push(((a, vf.value_reference), (b, vt.value_reference)));
    }
    for (k, inst) in sys.instances.iter().enumerate() {
        for v in &fmu_of[k].md.model_variables.variables {
            if v.causality == Causality::Input
                && !v.has_start()
                && !connected.contains_key(&(k, v.value_reference))
                && !inst.parameters.contains_key(&v.name)
            {
                return Err(Error::System(format!(
                    "{}.{}: the input is not connected and has no start value",
                    inst.name, v.name
                )));
            }
        }
    }

    let mut warnings = Vec::new();
    if let Some(cycle) = feedthrough_cycle(&fmu_of, &edges) {
        warnings.push(format!(
            "possible algebraic loop through direct feedthrough: {}",
            cycle
                .iter()
                .map(|(i, name)| format!("{}.{name}", sys.instances[*i].name))
                .collect::<Vec<_>>()
                .join(" -> ")
        ));
    }

    let transfers = groups
        .into_iter()
        .map(|((src, dst, _), (s, d, ty))| Transfer {
            reals: vec![0.0; s.len()],
            ints: vec![0; s.len()],
            src,
            dst,
            ty,
            src_vr: s,
            dst_vr: d,
        })
        .collect();

    let mut record = Vec::new();
    let mut columns = Vec::new();
    let ports: Vec<Port> = if sys.record.is_empty() {
        sys.instances
            .iter()
            .enumerate()
            .flat_map(|(k, inst)| {
                fmu_of[k]
                    .md
                    .model_variables
                    .variables
                    .iter()
                    .filter(|v| v.causality == Causality::Output)
                    .map(|v| Port {
                        instance: inst.name.clone(),
                        variable: v.name.clone(),
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    } else {
        sys.record.clone()
    };
    for p in ports {
        let k = idx[p.instance.as_str()];
        let v = var(&fmu_of[k], &p)?;
        let ty = api_type(v.base_type());
        if ty == BaseType::String {
            return Err(Error::System(format!(
                "{p}: String variables cannot be recorded to CSV"
            )));
        }
        record.push((k, v.value_reference, ty));
        columns.push(p.to_string());
    }
    let (start_ns, step_ns, steps) = ticks(sys.start, sys.step, sys.stop)?;
    let mut record_groups: Vec<RecordGroup> = Vec::new();
    for (col, &(k, vr, ty)) in record.iter().enumerate() {
        match record_groups
            .iter_mut()
            .find(|g| g.instance == k && g.ty == ty)
        {
            Some(g) => {
                g.vrs.push(vr);
                g.columns.push(col);
            }
            None => record_groups.push(RecordGroup {
                instance: k,
                ty,
                vrs: vec![vr],
                columns: vec![col],
                reals: Vec::new(),
                ints: Vec::new(),
            }),
        }
    }
    for g in &mut record_groups {
        g.reals = vec![0.0; g.vrs.len()];
        g.ints = vec![0; g.vrs.len()];
    }
    Ok(Plan {
        names: sys.instances.iter().map(|i| i.name.clone()).collect(),
        record_groups,
        fmus: fmu_of,
        parameters,
        transfers,
        order: gauss_seidel_order(sys),
        record,
        columns,
        warnings,
        algorithm: sys.algorithm,
        start: sys.start,
        start_ns,
        step_ns,
        steps,
        stop: sys.stop,
    })
}

/// A cycle in the graph of connections plus direct-feedthrough dependencies inside instances
/// (an output without a `dependencies` attribute is taken to depend on every input).
fn feedthrough_cycle(
    fmus: &[Arc<Fmu>],
    edges: &[(VarRef, VarRef)],
) -> Option<Vec<(usize, String)>> {
    // Nodes: (instance, variable index).
    let mut adj: HashMap<(usize, usize), Vec<(usize, usize)>> = HashMap::new();
    let pos = |k: usize, vr: u32| {
        fmus[k]
            .md
            .model_variables
            .variables
            .iter()
            .position(|v| v.value_reference == vr && v.causality != Causality::Local)
    };
    for ((a, va), (b, vb)) in edges {
        if let (Some(x), Some(y)) = (pos(*a, *va), pos(*b, *vb)) {
            adj.entry((*a, x)).or_default().push((*b, y));
        }
    }
    for (k, f) in fmus.iter().enumerate() {
        let vars = &f.md.model_variables.variables;
        let inputs: Vec<usize> = vars
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Input)
            .map(|(i, _)| i)
            .collect();
        for u in
            f.md.model_structure
                .outputs
                .iter()
                .flat_map(|l| &l.unknowns)
        {
            let out = u.index as usize - 1;
            let deps: Vec<usize> = match &u.dependencies {
                None => inputs.clone(),
                Some(d) => d
                    .iter()
                    .map(|i| *i as usize - 1)
                    .filter(|i| inputs.contains(i))
                    .collect(),
            };
            for i in deps {
                adj.entry((k, i)).or_default().push((k, out));
            }
        }
    }
    // Depth-first search for a back edge.
    let mut state: HashMap<(usize, usize), u8> = HashMap::new();
    let mut stack: Vec<(usize, usize)> = Vec::new();
    fn dfs(
        n: (usize, usize),
        adj: &HashMap<(usize, usize), Vec<(usize, usize)>>,
        state: &mut HashMap<(usize, usize), u8>,
        stack: &mut Vec<(usize, usize)>,
    ) -> Option<Vec<(usize, usize)>> {
        state.insert(n, 1);
        stack.push(n);
        for &m in adj.get(&n).map(Vec::as_slice).unwrap_or(&[]) {
            match state.get(&m).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|x| *x == m).unwrap_or(0);
                    let mut c = stack[start..].to_vec();
                    c.push(m);
                    return Some(c);
                }
                0 => {
                    if let Some(c) = dfs(m, adj, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n, 2);
        None
    }
    let nodes: Vec<(usize, usize)> = adj.keys().copied().collect();
    for n in nodes {
        if state.get(&n).copied().unwrap_or(0) == 0
            && let Some(c) = dfs(n, &adj, &mut state, &mut stack)
        {
            return Some(
                c.into_iter()
                    .map(|(k, i)| (k, fmus[k].md.model_variables.variables[i].name.clone()))
                    .collect(),
            );
        }
    }
    None
}

/// Options of one run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Stop (with an error, keeping the rows) when the wall clock passes this.
    pub deadline: Option<Instant>,
    /// Print a progress bar on stderr when the run takes more than a second.
    pub progress: bool,
    /// Print FMU warnings and errors on stderr as they are logged.
    pub echo_log: bool,
}

/// What a run did.
#[derive(Debug)]
pub struct Outcome {
    /// Rows written.
    pub rows: u64,
    /// Simulated time reached, s.
    pub time: f64,
    /// Wall time.
    pub wall: Duration,
    /// Call counts per instance.
    pub counts: Vec<(String, Counts)>,
    /// Final values of the recorded variables.
    pub last_row: Vec<f64>,
    /// Why the run stopped early, if it did (the rows so far are kept).
    pub error: Option<Error>,
}

fn transfer(insts: &mut [Instance], t: &mut Transfer) -> Result<(), Error> {
    match t.ty {
        BaseType::Real => {
            insts[t.src].get_real(&t.src_vr, &mut t.reals)?;
            insts[t.dst].set_real(&t.dst_vr, &t.reals)
        }
        BaseType::Boolean => {
            insts[t.src].get_boolean(&t.src_vr, &mut t.ints)?;
            insts[t.dst].set_boolean(&t.dst_vr, &t.ints)
        }
        BaseType::String => {
            for (s, d) in t.src_vr.iter().zip(&t.dst_vr) {
                let v = insts[t.src].get_string(*s)?;
                insts[t.dst].set_string(*d, &v)?;
            }
            Ok(())
        }
        _ => {
            insts[t.src].get_integer(&t.src_vr, &mut t.ints)?;
            insts[t.dst].set_integer(&t.dst_vr, &t.ints)
        }
    }
}

/// The integer time base: start and step in nanoseconds, and the number of steps. Like libcosim, the
/// master counts time in whole nanoseconds, so that masters stepping the same FMUs pass bit-identical
/// communication points.
pub fn ticks(start: f64, step: f64, stop: f64) -> Result<(i64, i64, u64), Error> {
    let whole_ns = |x: f64, what: &str| -> Result<i64, Error> {
        let ns = (x * 1e9).round();
        if (x * 1e9 - ns).abs() > 1e-6 || ns.abs() > 9.0e18 {
            return Err(Error::System(format!(
                "{what} = {x} s is not a whole number of nanoseconds"
            )));
        }
        Ok(ns as i64)
    };
    let (start_ns, step_ns, stop_ns) = (
        whole_ns(start, "start")?,
        whole_ns(step, "step")?,
        whole_ns(stop, "stop")?,
    );
    if step_ns <= 0 {
        return Err(Error::System(format!(
            "step = {step} s must be at least 1 ns"
        )));
    }
    let span = stop_ns - start_ns;
    if span < 0 || span % step_ns != 0 {
        return Err(Error::System(format!(
            "stop - start = {} s is not a whole number of steps of {step} s",
            stop - start
        )));
    }
    Ok((start_ns, step_ns, (span / step_ns) as u64))
}

/// The communication point of tick `n`: (start + n·step) in nanoseconds, as seconds. The step passed
/// to fmi2DoStep is `tick_time(n + 1) - tick_time(n)`.
pub fn tick_time(start_ns: i64, step_ns: i64, n: u64) -> f64 {
    (start_ns + n as i64 * step_ns) as f64 / 1e9
}

impl Plan {
    fn time_of(&self, n: u64) -> f64 {
        tick_time(self.start_ns, self.step_ns, n)
    }

    fn instantiate(&self, echo: bool) -> Result<Vec<Instance>, Error> {
        let mut insts = Vec::with_capacity(self.names.len());
        for (k, name) in self.names.iter().enumerate() {
            let mut i = Instance::new(self.fmus[k].clone(), name, echo)?;
            i.setup_experiment(self.start, Some(self.stop))?;
            for (vr, ty, val, pname) in &self.parameters[k] {
                let r = match (ty, val) {
                    (BaseType::Real, Value::Real(x)) => i.set_real(&[*vr], &[*x]),
                    (BaseType::Real, Value::Integer(x)) => i.set_real(&[*vr], &[*x as f64]),
                    (BaseType::Integer, Value::Integer(x)) => {
                        let x = i32::try_from(*x).map_err(|_| {
                            Error::System(format!(
                                "{name}.{pname} = {x} does not fit a 32-bit Integer"
                            ))
                        })?;
                        i.set_integer(&[*vr], &[x])
                    }
                    (BaseType::Boolean, Value::Boolean(b)) => {
                        i.set_boolean(&[*vr], &[i32::from(*b)])
                    }
                    (BaseType::String, Value::String(s)) => i.set_string(*vr, s),
                    _ => Err(Error::System(format!(
                        "{name}.{pname}: value {val} does not fit"
                    ))),
                };
                r.map_err(|e| Error::System(format!("setting {name}.{pname} = {val}: {e}")))?;
            }
            insts.push(i);
        }
        Ok(insts)
    }

    fn sample(&mut self, insts: &mut [Instance], row: &mut Vec<f64>) -> Result<(), Error> {
        row.clear();
        row.resize(self.record.len(), 0.0);
        for g in self.record_groups.iter_mut() {
            match g.ty {
                BaseType::Real => {
                    insts[g.instance].get_real(&g.vrs, &mut g.reals)?;
                    for (p, x) in g.columns.iter().zip(&g.reals) {
                        row[*p] = *x;
                    }
                }
                BaseType::Boolean => {
                    insts[g.instance].get_boolean(&g.vrs, &mut g.ints)?;
                    for (p, x) in g.columns.iter().zip(&g.ints) {
                        row[*p] = f64::from(*x);
                    }
                }
                _ => {
                    insts[g.instance].get_integer(&g.vrs, &mut g.ints)?;
                    for (p, x) in g.columns.iter().zip(&g.ints) {
                        row[*p] = f64::from(*x);
                    }
                }
            }
        }
        Ok(())
    }

    /// Run the system, writing CSV rows to `out` if given. An FMU error or the deadline stops the
    /// run with [`Outcome::error`] set; the rows written so far stay.
    pub fn run(
        &mut self,
        mut out: Option<&mut dyn Write>,
        opts: &RunOptions,
    ) -> Result<Outcome, Error> {
        let t_wall = Instant::now();
        let mut insts = self.instantiate(opts.echo_log)?;
        if let Some(w) = out.as_mut() {
            let mut header = String::from("\"time\"");
            for c in &self.columns {
                header.push_str(&format!(",\"{}\"", c.replace('"', "\"\"")));
            }
            writeln!(w, "{header}").map_err(|e| Error::Io(e.to_string()))?;
        }
        let mut row = Vec::new();
        let mut rows = 0u64;
        let mut time = self.start;
        // Shortest round-trip formatting (ryu): every value reads back bit for bit.
        let mut fmt = ryu::Buffer::new();
        let mut line = String::with_capacity(32 * (self.columns.len() + 1));
        let mut write_row =
            |t: f64, row: &[f64], out: &mut Option<&mut dyn Write>| -> Result<(), Error> {
                if let Some(w) = out.as_mut() {
                    line.clear();
                    line.push_str(fmt.format(t));
                    for x in row {
                        line.push(',');
                        line.push_str(fmt.format(*x));
                    }
                    line.push('\n');
                    w.write_all(line.as_bytes())
                        .map_err(|e| Error::Io(e.to_string()))?;
                }
                Ok(())
            };
        let result: Result<(), Error> = (|| {
            for i in insts.iter_mut() {
                i.enter_initialization_mode()?;
            }
            for &k in &self.order {
                for t in self.transfers.iter_mut().filter(|t| t.dst == k) {
                    transfer(&mut insts, t)?;
                }
            }
            for i in insts.iter_mut() {
                i.exit_initialization_mode()?;
            }
            self.sample(&mut insts, &mut row)?;
            write_row(self.time_of(0), &row, &mut out)?;
            rows += 1;
            let mut last_progress = Instant::now();
            for n in 0..self.steps {
                let t = self.time_of(n);
                // The step is the difference of the two tick times, as libcosim passes it, so the
                // FMU's own end time t + h lands on the next tick.
                let h = self.time_of(n + 1) - t;
                match self.algorithm {
                    Algorithm::Jacobi => {
                        for tr in self.transfers.iter_mut() {
                            transfer(&mut insts, tr)?;
                        }
                        for i in insts.iter_mut() {
                            i.do_step(t, h).map_err(|e| e.at(t))?;
                        }
                    }
                    Algorithm::GaussSeidel => {
                        for &k in &self.order {
                            for tr in self.transfers.iter_mut().filter(|tr| tr.dst == k) {
                                transfer(&mut insts, tr)?;
                            }
                            insts[k].do_step(t, h).map_err(|e| e.at(t))?;
                        }
                    }
                }
                time = self.time_of(n + 1);
                self.sample(&mut insts, &mut row)?;
                write_row(time, &row, &mut out)?;
                rows += 1;
                if let Some(d) = opts.deadline
                    && Instant::now() > d
                {
                    return Err(Error::Deadline { time });
                }
                if opts.progress
                    && t_wall.elapsed() > Duration::from_secs(1)
                    && last_progress.elapsed() > Duration::from_millis(200)
                {
                    last_progress = Instant::now();
                    let frac = (n + 1) as f64 / self.steps as f64;
                    let bar = (frac * 30.0) as usize;
                    eprint!(
                        "\r[{}{}] {:5.1}% t = {time:.3} s",
                        "=".repeat(bar),
                        " ".repeat(30 - bar),
                        100.0 * frac
                    );
                }
            }
            for i in insts.iter_mut() {
                i.terminate()?;
            }
            Ok(())
        })();
        if opts.progress && t_wall.elapsed() > Duration::from_secs(1) {
            eprintln!();
        }
        if let Some(w) = out.as_mut() {
            w.flush().map_err(|e| Error::Io(e.to_string()))?;
        }
        Ok(Outcome {
            rows,
            time,
            wall: t_wall.elapsed(),
            counts: insts.iter().map(|i| (i.name.clone(), i.counts)).collect(),
            last_row: row,
            error: result.err(),
        })
    }
}
