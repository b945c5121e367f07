//! `fluttering._fluttering`: the compiled core of the Python package (PyO3, built by maturin).
//!
//! The package's Python layer (`python/fluttering/__init__.py`) turns keyword arguments into
//! the CLI's flags and runs the command in-process through [`run`], so names, ranges, errors
//! and JSON keys are the CLI's by construction; the calls where arrays are the point run here
//! natively: [`sweep`] (a lambda array in, sigma or omega out), [`simulate`] (the time series
//! as arrays), [`check_claim`] (a user's own claim with the registry's rules and mutation guard).
//!
//! Every call releases the GIL while it computes (threads and Dask or Ray workers run in
//! parallel) and checks for KeyboardInterrupt every 50 ms: on Ctrl-C it raises at once; a
//! command that cooperates (`sweep`, `verify`) also stops its work at the next safe point, any
//! other finishes in the background and its result is dropped.

use fluttering_runtime::claims::{self, guard, Case, Rule, Scope};
use fluttering_runtime::small::channel::Channel;
use fluttering_runtime::small::dynamics::{simulate_with_losses, Losses, Options, Until};
use fluttering_runtime::small::matrices::{AddedMass, ModalMatrices};
use fluttering_runtime::small::stability::{About, GrowthRates, Spectrum};
use fluttering_runtime::small::stokes::Viscous;
use fluttering_runtime::{Chamber, Coefficients, Error, Excess, InitialVolume, Truncation};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::mpsc;
use std::time::Duration;

pyo3::create_exception!(
    _fluttering,
    InputError,
    PyValueError,
    "A parameter out of its range: the message names the parameter (as its CLI flag) and the range."
);
pyo3::create_exception!(
    _fluttering,
    NumericalError,
    PyRuntimeError,
    "A numerical failure (no convergence, a singular matrix, an event never reached)."
);

/// The library's error as the Python exception of its kind: bad input InputError, an
/// interruption KeyboardInterrupt, a Python callback's own exception re-raised as it was, any
/// other failure NumericalError.
fn to_py(e: Error) -> PyErr {
    match &e {
        Error::Interrupted { .. } => PyKeyboardInterrupt::new_err(e.to_string()),
        Error::Callback { source, .. } => match source.0.downcast_ref::<PyErr>() {
            Some(original) => Python::attach(|py| original.clone_ref(py)),
            None => NumericalError::new_err(e.to_string()),
        },
        _ if e.is_input() => InputError::new_err(e.to_string()),
        _ => NumericalError::new_err(e.to_string()),
    }
}

/// Run `work` on a worker thread with the GIL released, checking for KeyboardInterrupt every
/// 50 ms; on Ctrl-C the CLI's interrupt flag is raised (cooperating commands stop) and
/// KeyboardInterrupt is returned at once.
fn interruptible<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(work());
    });
    // The receiver behind a mutex, so the closure that waits without the GIL is Send.
    let rx = std::sync::Mutex::new(rx);
    loop {
        let got = py.detach(|| {
            rx.lock()
                .map_err(|_| mpsc::RecvTimeoutError::Disconnected)
                .and_then(|r| r.recv_timeout(Duration::from_millis(50)))
        });
        match got {
            Ok(v) => return Ok(v),
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(NumericalError::new_err("the computation panicked"))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    fluttering::interrupt::interrupt_flag()
                        .store(true, std::sync::atomic::Ordering::SeqCst);
                    return Err(e);
                }
            }
        }
    }
}

/// Run one CLI command in-process: `argv` without the program name (e.g. `["stability",
/// "--about", "2", "--lambda", "0.1", "--format", "json"]`). Returns stdout; exit status 2 raises
/// InputError, any other failure NumericalError, with the CLI's one-line message.
#[pyfunction]
fn run(py: Python<'_>, argv: Vec<String>) -> PyResult<String> {
    fluttering::interrupt::interrupt_flag().store(false, std::sync::atomic::Ordering::SeqCst);
    // The command's warnings are in its JSON (`warnings`).
    let out = interruptible(py, move || {
        let mut full = vec!["fluttering".to_string()];
        full.extend(argv);
        fluttering::cli::run_args(full)
    })?;
    match out.code {
        0 => Ok(out.stdout),
        130 => Err(PyKeyboardInterrupt::new_err("interrupted")),
        code => {
            let msg = out
                .stderr
                .unwrap_or_default()
                .trim()
                .trim_start_matches("error: ")
                .to_string();
            if code == 2 {
                Err(InputError::new_err(msg))
            } else {
                Err(NumericalError::new_err(msg))
            }
        }
    }
}

fn truncation(n: usize, fluid_modes: Option<usize>) -> Result<Truncation, Error> {
    Ok(match fluid_modes {
        None => Truncation::new(n)?,
        Some(m) => Truncation::with_fluid_modes(n, m)?,
    })
}

/// sigma (about = 2) or omega (about = 1) of the small-amplitude model at every lambda of
/// `lam`, as a float64 array of the same length: the added mass is assembled once and the
/// growth rates come from the parity-reduced pencil (about 2), the frequencies from the full
/// spectrum (about 1). Released GIL; one lambda out of range raises InputError naming it.
#[pyfunction]
#[pyo3(signature = (lam, n = 8, ly = 2.0, about = 2, fluid_modes = None))]
fn sweep<'py>(
    py: Python<'py>,
    lam: PyReadonlyArray1<'py, f64>,
    n: usize,
    ly: f64,
    about: u8,
    fluid_modes: Option<usize>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let lambdas = lam.as_slice()?.to_vec();
    let about = match about {
        1 => About::First,
        2 => About::Second,
        a => {
            return Err(InputError::new_err(format!(
                "about = {a} is out of range: 1 or 2"
            )))
        }
    };
    let values = interruptible(py, move || -> Result<Vec<f64>, Error> {
        let tr = truncation(n, fluid_modes)?;
        let added = AddedMass::new(Coefficients::new(tr), ly)?;
        let mut rates = GrowthRates::new(&added)?;
        let delta = Excess::new(0.01)?;
        let mut out = Vec::with_capacity(lambdas.len());
        for &l in &lambdas {
            if fluttering::interrupt::interrupt_flag().load(std::sync::atomic::Ordering::SeqCst) {
                return Err(Error::Interrupted { what: "sweep" });
            }
            let chamber = Chamber::new(l, ly)?;
            out.push(match about {
                About::Second => rates.at(l)?,
                About::First => Spectrum::new(
                    &ModalMatrices::from_added_mass(&added, chamber),
                    about,
                    delta,
                )?
                .principal()
                .map_or(f64::NAN, |m| m.sigma.im),
            });
        }
        Ok(out)
    })?
    .map_err(to_py)?;
    Ok(values.into_pyarray(py))
}

/// The small-amplitude run of eq. eom-An (with the extensions' losses when given): returns the
/// summary as JSON text (the keys of `fluttering simulate --format json`'s summary) and the
/// recorded series as arrays: `t`, `a` and `da` (rows: times, columns: modes), `fx`,
/// `e_sheet_kinetic`, `e_sheet_potential`, `e_fluid`, `p_bar`, `v_du`, `y_mid`.
#[pyfunction]
#[pyo3(signature = (lam, n = 8, ly = 2.0, delta = 0.01, v0 = None, v0_ratio = None, until = "peak", rtol = 1e-12, sample_dt = None, fluid_modes = None, channel_inertance = 0.0, channel_resistance = 0.0, channel_loss = 0.0, viscous_eps = 0.0, viscous_span = None, integrator = "auto"))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    lam: f64,
    n: usize,
    ly: f64,
    delta: f64,
    v0: Option<f64>,
    v0_ratio: Option<f64>,
    until: &str,
    rtol: f64,
    sample_dt: Option<f64>,
    fluid_modes: Option<usize>,
    channel_inertance: f64,
    channel_resistance: f64,
    channel_loss: f64,
    viscous_eps: f64,
    viscous_span: Option<f64>,
    integrator: &str,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    use fluttering_runtime::small::stepper::Method;
    // The CLI's names (`simulate --integrator`).
    let method = match integrator {
        "auto" => Method::Auto,
        "dop853" => Method::Explicit,
        "gauss-legendre" => Method::Implicit,
        other => {
            return Err(InputError::new_err(format!(
                "integrator = {other:?} is out of range: auto, dop853 or gauss-legendre"
            )))
        }
    };
    let until = match until {
        "peak" => Until::Both,
        "first-max" => Until::FirstMax,
        t => match t.parse::<f64>() {
            Ok(t) if t.is_finite() && t > 0.0 => Until::Time(t),
            _ => {
                return Err(InputError::new_err(format!(
                    "until = {t:?} is out of range: peak, first-max or a finite time > 0"
                )))
            }
        },
    };
    let cut_at_peak = matches!(until, Until::Both);
    let run = interruptible(py, move || -> Result<_, Error> {
        if !(rtol.is_finite() && (1e-14..=1e-3).contains(&rtol)) {
            return Err(Error::OutOfRange {
                name: "rtol",
                value: rtol,
                range: "in [1e-14, 1e-3]".into(),
            });
        }
        let m = ModalMatrices::new(truncation(n, fluid_modes)?, Chamber::new(lam, ly)?);
        let d = Excess::new(delta)?;
        let v0 = match (v0, v0_ratio) {
            (Some(v), None) => InitialVolume::new(d, v)?,
            (None, r) => InitialVolume::from_ratio(d, r.unwrap_or(0.01))?,
            (Some(v), Some(_)) => {
                return Err(Error::OutOfRange {
                    name: "v_du(0)",
                    value: v,
                    range: "v0 or v0_ratio, not both".into(),
                })
            }
        };
        let losses = Losses {
            channel: Channel::new(channel_inertance, channel_resistance, channel_loss)?,
            viscous: Viscous::new(viscous_eps, viscous_span)?,
        };
        let options = Options {
            until,
            record: true,
            sample_dt,
            rtol,
            method,
            ..Options::default()
        };
        simulate_with_losses(&m, losses, v0, options, &mut |_, _| {})
    })?
    .map_err(to_py)?;
    let (summary, mut samples) = run;
    if let (true, Some(tp)) = (cut_at_peak, summary.t_peak) {
        samples.retain(|s| s.t <= tp);
    }
    let json =
        serde_json::to_string(&summary).map_err(|e| NumericalError::new_err(e.to_string()))?;
    let series = PyDict::new(py);
    let col = |f: &dyn Fn(&fluttering_runtime::run::Sample) -> f64| -> Vec<f64> {
        samples.iter().map(f).collect()
    };
    let modes = samples.first().map_or(0, |s| s.a.len());
    let matrix = |f: &dyn Fn(&fluttering_runtime::run::Sample) -> &Vec<f64>| -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = samples.iter().map(|s| f(s).clone()).collect();
        if rows.is_empty() {
            return Ok(numpy::PyArray2::zeros(py, [0, modes], false));
        }
        PyArray2::from_vec2(py, &rows).map_err(|e| NumericalError::new_err(e.to_string()))
    };
    series.set_item("t", col(&|s| s.t).into_pyarray(py))?;
    series.set_item("a", matrix(&|s| &s.a)?)?;
    series.set_item("da", matrix(&|s| &s.da)?)?;
    series.set_item("fx", col(&|s| s.fx).into_pyarray(py))?;
    series.set_item(
        "e_sheet_kinetic",
        col(&|s| s.energies.sheet_kinetic).into_pyarray(py),
    )?;
    series.set_item(
        "e_sheet_potential",
        col(&|s| s.energies.sheet_potential).into_pyarray(py),
    )?;
    series.set_item("e_fluid", col(&|s| s.energies.fluid).into_pyarray(py))?;
    series.set_item("p_bar", col(&|s| s.p_bar).into_pyarray(py))?;
    series.set_item("v_du", col(&|s| s.v_du).into_pyarray(py))?;
    series.set_item("y_mid", col(&|s| s.y_mid).into_pyarray(py))?;
    Ok((json, series))
}

/// Check a closed form of your own the way the registry checks the paper's (the downstream
/// claim API of `fluttering_runtime::claims::custom`): `closed_form(case)` and `numeric(case)`
/// are Python callables of a case dict (`n`, `fluid_modes`, `lam`, `ly`, `delta`, `v0_ratio`);
/// the closed form's value passes through the mutation point `id` (use `fluttering.claimed(id,
/// value)` inside `numeric` only if it truly evaluates the same closed form: the guard then
/// catches it). Returns JSON text: the checks (`claims`) and the guard's verdict (`caught`,
/// `survived`). The id and texts are kept for the life of the process (claims are few).
#[pyfunction]
#[pyo3(signature = (id, statement, closed_form, numeric, route, rtol, cases, why = None))]
#[allow(clippy::too_many_arguments)]
fn check_claim(
    py: Python<'_>,
    id: String,
    statement: String,
    closed_form: Py<PyAny>,
    numeric: Py<PyAny>,
    route: String,
    rtol: f64,
    cases: Vec<Bound<'_, PyDict>>,
    why: Option<String>,
) -> PyResult<String> {
    let why = why.unwrap_or_else(|| "the user's stated tolerance".into());
    if !(rtol.is_finite() && rtol > 0.0) {
        return Err(InputError::new_err(format!(
            "rtol = {rtol} is out of range: finite and > 0"
        )));
    }
    let leak = |s: String| -> &'static str { Box::leak(s.into_boxed_str()) };
    let (id, statement, route, why) = (leak(id), leak(statement), leak(route), leak(why));
    let cites: &'static [&'static str] = Box::leak(vec![id].into_boxed_slice());
    let get = |d: &Bound<'_, PyDict>, k: &str| -> PyResult<Option<f64>> {
        d.get_item(k)?.map(|v| v.extract::<f64>()).transpose()
    };
    let mut parsed = Vec::new();
    for d in &cases {
        let mut c = Case::default();
        if let Some(v) = get(d, "lam")? {
            c.lambda = v;
        }
        if let Some(v) = get(d, "ly")? {
            c.ly = v;
        }
        if let Some(v) = get(d, "delta")? {
            c.delta = v;
        }
        if let Some(v) = get(d, "v0_ratio")? {
            c.v0_ratio = v;
        }
        if let Some(v) = d.get_item("n")? {
            c.n = v.extract()?;
        }
        if let Some(v) = d.get_item("fluid_modes")? {
            c.fluid_modes = v.extract()?;
        }
        parsed.push(c);
    }
    // Calls into Python take the GIL on whichever thread the registry runs them.
    let call = |f: &Py<PyAny>, c: &Case| -> Result<f64, Error> {
        Python::attach(|py| {
            let d = PyDict::new(py);
            let filled = d
                .set_item("n", c.n)
                .and_then(|_| d.set_item("fluid_modes", c.fluid_modes))
                .and_then(|_| d.set_item("lam", c.lambda))
                .and_then(|_| d.set_item("ly", c.ly))
                .and_then(|_| d.set_item("delta", c.delta))
                .and_then(|_| d.set_item("v0_ratio", c.v0_ratio));
            filled.map_err(|e| Error::Callback {
                what: "user claim",
                source: fluttering_runtime::error::Foreign::new(e),
            })?;
            f.call1(py, (d,))
                .and_then(|v| v.extract::<f64>(py))
                .map_err(|e| Error::Callback {
                    what: "user claim",
                    source: fluttering_runtime::error::Foreign::new(e),
                })
        })
    };
    let (cf, nf) = (closed_form.clone_ref(py), numeric.clone_ref(py));
    let claim = claims::custom(
        id,
        statement,
        Scope::PerCase,
        Rule::Identity { rtol, why },
        cites,
        move |c| fluttering_runtime::closed_form::claimed(id, call(&cf, c).unwrap_or(f64::NAN)),
        route,
        move |c| call(&nf, c),
    );
    let out = py.detach(move || {
        let report = claims::run_claims(std::slice::from_ref(&claim), &parsed);
        let g = guard::guard_claims(std::slice::from_ref(&claim), &parsed);
        serde_json::json!({
            "claims": report.claims,
            "errors": report.errors,
            "caught": g.caught.len(),
            "survived": g.survived.iter().map(|m| m.check.clone()).collect::<Vec<_>>(),
        })
        .to_string()
    });
    Ok(out)
}

/// The mutation point of the registry's guard: `value`, multiplied by the guard's factor while
/// it perturbs the closed form `id` (on this thread).
#[pyfunction]
fn claimed(id: String, value: f64) -> f64 {
    let id: &'static str = Box::leak(id.into_boxed_str());
    fluttering_runtime::closed_form::claimed(id, value)
}

#[pymodule]
fn _fluttering(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // As the CLI: faer on one thread, so results are the CLI's bits (src/main.rs).
    fluttering_runtime::linalg::single_threaded(true);
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("NumericalError", m.py().get_type::<NumericalError>())?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(check_claim, m)?)?;
    m.add_function(wrap_pyfunction!(claimed, m)?)?;
    Ok(())
}
