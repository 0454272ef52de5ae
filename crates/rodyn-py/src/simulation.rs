//! `rodyn.simulate` (a forward-dynamics run, as arrays) and `rodyn.trajectory` (a joint-space
//! trajectory through way points, sampled).
//!
//! Controllers are given by name and parameters (run with the GIL released) or as a Python
//! callable `controller(t, q, qd) -> tau` (run with the GIL held; its exceptions propagate).

use crate::arrays::{fmt_shape, read};
use crate::errors::{rodyn_err, value_error};
use crate::model::PyModel;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};
use rodyn::simulation::{
    sample_count, simulate as run_simulation, Controller, ControllerKind, ControllerSpec, Integrator, Limits, Options,
    Profile, Reference, Sampled, SimulationError as RunError, Trajectory,
};
use rodyn::Model;

pyo3::create_exception!(
    rodyn,
    SimulationError,
    PyRuntimeError,
    "A simulation that stopped before its end: it diverged (a non-finite value) or blew up \
     (energy growth), a joint reached a position limit with limits=\"stop\", or the adaptive \
     step underflowed. The message names the time and the joint."
);

/// The most values a run may return (q, qd, qdd, tau per joint and t, K, P per sample): 10⁹ (8 GB).
const MAX_VALUES: f64 = 1e9;

/// A finite array of `shape` (a vector (n,), or (rows, n) with rows ≥ 1 when `rows` is None).
fn array(obj: &Bound<'_, PyAny>, name: &str, shape: &[Option<usize>]) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let a = read(obj, name, false)?;
    let got = a.shape();
    let fits = got.len() == shape.len() && got.iter().zip(shape).all(|(g, s)| s.is_none_or(|s| *g == s));
    if !fits || got.contains(&0) {
        let want: Vec<String> = shape
            .iter()
            .zip(["N", "M"])
            .map(|(s, free)| s.map_or(free.to_string(), |s| s.to_string()))
            .collect();
        let want = if want.len() == 1 {
            format!("({},)", want[0])
        } else {
            format!("({})", want.join(", "))
        };
        return Err(value_error(format!(
            "{name}: expected shape {want}, got {}",
            fmt_shape(got)
        )));
    }
    let values = a.values();
    if let Some(i) = values.iter().position(|x| !x.is_finite()) {
        return Err(value_error(format!(
            "{name}: value {i} (flat index) is not finite: {}",
            values[i]
        )));
    }
    Ok((values.to_vec(), got.to_vec()))
}

/// A joint-space vector (n,) of finite values.
fn vector(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    Ok(array(obj, name, &[Some(n)])?.0)
}

/// A gain: a number (the same on every joint) or a vector (n,).
fn gain(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    match obj.extract::<f64>() {
        Ok(x) => Ok(vec![x; n]),
        Err(_) => vector(obj, name, n),
    }
}

/// The controllers `controller=` accepts, for the messages: the library's kinds with their
/// parameters, and a callable.
fn controllers() -> String {
    let named: Vec<String> = ControllerKind::ALL[1..]
        .iter()
        .map(|k| format!("(\"{}\", {})", k.name(), k.parameters()))
        .collect();
    format!(
        "None, \"passive\", {} or a callable controller(t, q, qd) -> tau",
        named.join(", ")
    )
}

/// Reads `controller=`: `None` / a name / a tuple (name, parameters...).
fn named(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<ControllerSpec> {
    if obj.is_none() {
        return Ok(ControllerSpec::Passive);
    }
    if obj.is_instance_of::<PyString>() {
        let s: String = obj.extract()?;
        return match ControllerKind::from_name(&s) {
            Some(ControllerKind::Passive) => Ok(ControllerSpec::Passive),
            _ => Err(value_error(format!(
                "controller: unknown name `{s}` (a name with parameters is a tuple); expected {}",
                controllers()
            ))),
        };
    }
    let Ok(t) = obj.cast::<PyTuple>() else {
        return Err(value_error(format!("controller: expected {}", controllers())));
    };
    let name: String = t.get_item(0).and_then(|x| x.extract()).map_err(|_| {
        value_error(format!(
            "controller: a tuple starts with the controller's name; expected {}",
            controllers()
        ))
    })?;
    let Some(kind) = ControllerKind::from_name(&name) else {
        return Err(value_error(format!(
            "controller: unknown name `{name}`; expected {}",
            controllers()
        )));
    };
    let args: Vec<Bound<'_, PyAny>> = t.iter().skip(1).collect();
    if !kind.arity().contains(&args.len()) {
        return Err(value_error(format!(
            "controller (\"{name}\", ...): expected {} parameters, got {}; expected {}",
            kind.arity()
                .iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(" or "),
            args.len(),
            controllers()
        )));
    }
    Ok(match kind {
        ControllerKind::Passive => ControllerSpec::Passive,
        ControllerKind::Constant => ControllerSpec::Constant {
            tau: vector(&args[0], "controller constant: tau", n)?,
        },
        ControllerKind::Torque => {
            let (times, shape) = array(&args[0], "controller torque: t", &[None])?;
            let (torques, _) = array(&args[1], "controller torque: tau", &[Some(shape[0]), Some(n)])?;
            ControllerSpec::Torque { times, torques }
        }
        ControllerKind::Pd => ControllerSpec::Pd {
            kp: gain(&args[0], "controller pd: kp", n)?,
            kd: gain(&args[1], "controller pd: kd", n)?,
            target: vector(&args[2], "controller pd: q_target", n)?,
        },
        ControllerKind::ComputedTorque => {
            let (times, shape) = array(&args[0], "controller computed-torque: t", &[None])?;
            let rows = Some(shape[0]);
            let mut cols = Vec::with_capacity(3);
            for (k, what) in ["q", "qd", "qdd"].into_iter().enumerate() {
                let name = format!("controller computed-torque: {what}");
                cols.push(array(&args[k + 1], &name, &[rows, Some(n)])?.0);
            }
            let mut flat = Vec::with_capacity(3 * n * shape[0]);
            for r in 0..shape[0] {
                for c in &cols {
                    flat.extend_from_slice(&c[r * n..(r + 1) * n]);
                }
            }
            let reference = Sampled::new(n, times, flat).map_err(rodyn_err)?;
            let gains = match args.len() {
                6 => Some((
                    gain(&args[4], "controller computed-torque: kp", n)?,
                    gain(&args[5], "controller computed-torque: kd", n)?,
                )),
                _ => None,
            };
            ControllerSpec::computed_torque(reference, gains)
        }
    })
}

/// A Python callable `controller(t, q, qd) -> tau`. An exception it raises, or a result of the
/// wrong shape, is kept and the torques set to NaN, which stops the run at once; the kept error
/// is then raised instead of the divergence.
struct Callable<'py> {
    f: Bound<'py, PyAny>,
    error: Option<PyErr>,
}

impl Controller for Callable<'_> {
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64], tau: &mut [f64]) {
        if self.error.is_some() {
            tau.fill(f64::NAN);
            return;
        }
        let py = self.f.py();
        let n = tau.len();
        let result = (|| -> PyResult<()> {
            let out = self
                .f
                .call1((t, PyArray1::from_slice(py, q), PyArray1::from_slice(py, qd)))?;
            let values = read(&out, "controller result", false)?;
            if values.shape() != [n] {
                return Err(value_error(format!(
                    "controller(t, q, qd) must return {n} torques (shape ({n},)), got shape {} at t = {t} s",
                    fmt_shape(values.shape())
                )));
            }
            tau.copy_from_slice(values.values());
            Ok(())
        })();
        if let Err(e) = result {
            self.error = Some(e);
            tau.fill(f64::NAN);
        }
    }
}

/// The run's samples, column by column.
#[derive(Default)]
struct Columns {
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    kinetic: Vec<f64>,
    potential: Vec<f64>,
}

impl Columns {
    fn with_capacity(rows: usize, n: usize) -> Columns {
        Columns {
            t: Vec::with_capacity(rows),
            q: Vec::with_capacity(rows * n),
            qd: Vec::with_capacity(rows * n),
            qdd: Vec::with_capacity(rows * n),
            tau: Vec::with_capacity(rows * n),
            kinetic: Vec::with_capacity(rows),
            potential: Vec::with_capacity(rows),
        }
    }

    /// Runs the simulation, appending every sample.
    #[allow(clippy::too_many_arguments)]
    fn run<C: Controller + ?Sized>(
        &mut self,
        model: &Model,
        q0: &[f64],
        qd0: &[f64],
        controller: &mut C,
        integrator: Integrator,
        duration: f64,
        dt: f64,
        options: &Options,
    ) -> Result<(), RunError> {
        run_simulation(model, q0, qd0, controller, integrator, duration, dt, options, |s| {
            self.t.push(s.t);
            self.q.extend_from_slice(s.q);
            self.qd.extend_from_slice(s.qd);
            self.qdd.extend_from_slice(s.qdd);
            self.tau.extend_from_slice(s.tau);
            self.kinetic.push(s.kinetic);
            self.potential.push(s.potential);
            Ok(())
        })
        .map(|_| ())
    }

    /// (t, q, qd, qdd, tau, kinetic, potential) as NumPy arrays.
    fn into_tuple<'py>(self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyTuple>> {
        let rows = self.t.len();
        let matrix = |v: Vec<f64>| PyArray1::from_vec(py, v).reshape([rows, n]);
        PyTuple::new(
            py,
            [
                PyArray1::from_vec(py, self.t).into_any(),
                matrix(self.q)?.into_any(),
                matrix(self.qd)?.into_any(),
                matrix(self.qdd)?.into_any(),
                matrix(self.tau)?.into_any(),
                PyArray1::from_vec(py, self.kinetic).into_any(),
                PyArray1::from_vec(py, self.potential).into_any(),
            ],
        )
    }
}

/// A stopped run as a Python exception: bad input `ValueError`, anything else
/// [`SimulationError`].
fn run_error(e: RunError) -> PyErr {
    match e {
        RunError::Input(e) => rodyn_err(e),
        other => SimulationError::new_err(other.to_string()),
    }
}

/// Simulates the forward dynamics from (q0, qd0) at t = 0 for ``duration`` s.
///
/// Samples at t = k·dt, k = 0..=N with N·dt ≤ duration (one in ``every`` kept). ``dt`` (s) is
/// also the step of the fixed-step integrators: ``integrator`` is ``"semi-implicit-euler"``
/// (velocity form), ``"symplectic-euler"`` (in (q, p = M q̇): bounded energy error for any M(q)),
/// ``"rk4"`` (default) or ``"rk45"`` (adaptive Dormand–Prince 5(4) with ``rtol``, ``atol``,
/// sampled by its dense output).
///
/// ``controller``: ``None`` or ``"passive"`` (τ = 0); ``("constant", tau)``;
/// ``("torque", t, tau)`` (t of shape (K,) increasing, tau (K, n): linear between samples, held
/// before the first and after the last); ``("pd", kp, kd, q_target)`` (PD with gravity
/// compensation; gains a number or (n,)); ``("computed-torque", t, q, qd, qdd[, kp, kd])``
/// (tracks the sampled reference, quintic Hermite between samples; default gains 100 1/s² and
/// 20 1/s); or a callable ``controller(t, q, qd) -> tau`` (shape (n,)), whose exceptions
/// propagate (a wrong shape is a ``ValueError``).
///
/// ``friction="model"`` applies the model's joint damping and Coulomb friction, ``"none"``
/// ignores them; ``damping`` (N·m·s/rad or N·s/m) and ``coulomb`` (N·m or N), shape (n,),
/// replace them. ``saturate``: ``False``, ``True`` (the model's effort limits) or the limits
/// (n,), N·m or N. ``limits``: ``"ignore"``, ``"stop"`` (raise at the first limit reached) or
/// ``"clamp"`` (a stiff spring-damper, time constant max(5 ms, 2·dt)).
///
/// Returns ``(t, q, qd, qdd, tau, kinetic, potential)``: t (N,), s; q, qd, qdd, tau (N, n) in
/// rad or m (per s, per s²) and N·m or N (the controller's, after saturation); kinetic and
/// potential energy (N,), J. A run that diverges, blows up (energy growing without bound) or
/// reaches a limit with ``limits="stop"`` raises ``rodyn.SimulationError`` naming the time and
/// the joint.
#[pyfunction]
#[pyo3(signature = (
    model, q0, qd0, duration, dt, integrator="rk4", controller=None, *,
    rtol=1e-8, atol=1e-8, friction="model", damping=None, coulomb=None, saturate=None, limits="ignore", every=1
))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    model: &Bound<'py, PyModel>,
    q0: &Bound<'py, PyAny>,
    qd0: Option<&Bound<'py, PyAny>>,
    duration: f64,
    dt: f64,
    integrator: &str,
    controller: Option<&Bound<'py, PyAny>>,
    rtol: f64,
    atol: f64,
    friction: &str,
    damping: Option<&Bound<'py, PyAny>>,
    coulomb: Option<&Bound<'py, PyAny>>,
    saturate: Option<&Bound<'py, PyAny>>,
    limits: &str,
    every: usize,
) -> PyResult<Bound<'py, PyTuple>> {
    let py = model.py();
    let model = &model.get().model;
    let n = model.nv();
    let q0 = vector(q0, "q0", n)?;
    let qd0 = match qd0 {
        Some(v) if !v.is_none() => vector(v, "qd0", n)?,
        _ => vec![0.0; n],
    };
    let integrator = match integrator {
        "semi-implicit-euler" => Integrator::SemiImplicitEuler,
        "symplectic-euler" => Integrator::SymplecticEuler,
        "rk4" => Integrator::Rk4,
        "rk45" => Integrator::Rk45 { rtol, atol },
        other => {
            return Err(value_error(format!(
                "integrator: unknown `{other}`; expected \"semi-implicit-euler\", \"symplectic-euler\", \"rk4\" or \"rk45\""
            )))
        }
    };
    let mut options = match friction {
        "model" => Options::from_model(model),
        "none" => Options::default(),
        other => {
            return Err(value_error(format!(
                "friction: unknown `{other}`; expected \"model\" or \"none\""
            )))
        }
    };
    if let Some(d) = damping.filter(|d| !d.is_none()) {
        options.damping = vector(d, "damping", n)?;
    }
    if let Some(c) = coulomb.filter(|c| !c.is_none()) {
        options.coulomb = vector(c, "coulomb", n)?;
    }
    options.effort_limits = match saturate {
        None => None,
        Some(s) if s.is_none() => None,
        Some(s) => match s.extract::<bool>() {
            Ok(false) => None,
            Ok(true) => Some(Options::model_effort_limits(model).ok_or_else(|| {
                value_error(format!(
                    "saturate=True: the model `{}` gives no effort limits; pass them as an array of {n} values",
                    model.name()
                ))
            })?),
            Err(_) => Some(vector(s, "saturate", n)?),
        },
    };
    options.limits = match limits {
        "ignore" => Limits::Ignore,
        "stop" => Limits::Stop,
        "clamp" => Limits::Clamp,
        other => {
            return Err(value_error(format!(
                "limits: unknown `{other}`; expected \"ignore\", \"stop\" or \"clamp\""
            )))
        }
    };
    options.every = every;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(value_error(format!("dt: must be finite and > 0 s, got {dt}")));
    }
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(value_error(format!(
            "duration: must be finite and ≥ 0 s, got {duration}"
        )));
    }
    let rows = (sample_count(duration, dt) as f64 / every.max(1) as f64).floor() + 1.0;
    let values = rows * (4 * n + 3) as f64;
    if values > MAX_VALUES {
        return Err(value_error(format!(
            "duration {duration} s at dt {dt} s would return {values:e} values (at most {MAX_VALUES:e}); raise dt or every"
        )));
    }
    let mut columns = Columns::with_capacity(rows as usize, n);
    let result = match controller.filter(|c| !c.is_none() && c.is_callable()) {
        Some(f) => {
            let mut c = Callable {
                f: f.clone(),
                error: None,
            };
            let r = columns.run(model, &q0, &qd0, &mut c, integrator, duration, dt, &options);
            if let Some(e) = c.error {
                return Err(e);
            }
            r
        }
        None => {
            let spec = match controller {
                Some(c) => named(c, n)?,
                None => ControllerSpec::Passive,
            };
            let mut c = spec.build(model).map_err(rodyn_err)?;
            let columns = &mut columns;
            py.detach(|| columns.run(model, &q0, &qd0, c.as_mut(), integrator, duration, dt, &options))
        }
    };
    result.map_err(run_error)?;
    columns.into_tuple(py, n)
}

/// A joint-space trajectory through way points, sampled.
///
/// ``via``: the way points, shape (K, n) with K ≥ 2 (rad or m); ``times``: when each is reached,
/// shape (K,), strictly increasing (default 0, 1, ..., K − 1 s); ``profile``: ``"cubic"``,
/// ``"quintic"`` (default) or ``"trapezoidal"`` per segment, at rest at every way point;
/// ``rate``: samples per second (the last way point's time is always a sample).
///
/// Returns ``(t, q, qd, qdd)``: t (N,) in s, q, qd, qdd (N, n) — what ``rodyn trajectory``
/// writes, and what ``simulate(..., controller=("computed-torque", t, q, qd, qdd))`` tracks.
#[pyfunction]
#[pyo3(signature = (via, times=None, *, profile="quintic", rate))]
pub fn trajectory<'py>(
    py: Python<'py>,
    via: &Bound<'py, PyAny>,
    times: Option<&Bound<'py, PyAny>>,
    profile: &str,
    rate: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let (points, shape) = array(via, "via", &[None, None])?;
    let (k, n) = (shape[0], shape[1]);
    let times = match times.filter(|t| !t.is_none()) {
        Some(t) => array(t, "times", &[Some(k)])?.0,
        None => (0..k).map(|i| i as f64).collect(),
    };
    let profile = match profile {
        "cubic" => Profile::Cubic,
        "quintic" => Profile::Quintic,
        "trapezoidal" => Profile::Trapezoidal,
        other => {
            return Err(value_error(format!(
                "profile: unknown `{other}`; expected \"cubic\", \"quintic\" or \"trapezoidal\""
            )))
        }
    };
    let via: Vec<Vec<f64>> = points.chunks_exact(n).map(|p| p.to_vec()).collect();
    let traj = Trajectory::new(n, profile, via, times).map_err(rodyn_err)?;
    let t = traj.sample_times(rate).map_err(rodyn_err)?;
    let rows = t.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; rows * n], vec![0.0; rows * n], vec![0.0; rows * n]);
    for (r, &tr) in t.iter().enumerate() {
        let s = r * n..(r + 1) * n;
        traj.eval(tr, &mut q[s.clone()], &mut qd[s.clone()], &mut qdd[s]);
    }
    let matrix = |v: Vec<f64>| PyArray1::from_vec(py, v).reshape([rows, n]);
    PyTuple::new(
        py,
        [
            PyArray1::from_vec(py, t).into_any(),
            matrix(q)?.into_any(),
            matrix(qd)?.into_any(),
            matrix(qdd)?.into_any(),
        ],
    )
}

/// Registers `simulate`, `trajectory` and `SimulationError` in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(trajectory, m)?)?;
    Ok(())
}
