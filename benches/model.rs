//! Benchmark of the model against the plain NumPy/SciPy baseline (`benches/baseline.py`), run in
//! the same session: `cargo bench --bench model`. Prints each task's time on both sides and the
//! ratio. Needs `python3` with numpy and scipy for the baseline column (`pip install numpy
//! scipy`); without them only the Rust column is printed.
//!
//! Tasks: sigma about the second mode for 1000 log-spaced lambdas in [1e-3, 1e3] at N = 8 and
//! N = 64 (L_y = 2); 200 simulations to t_p at N = 2 (rtol 1e-10, events); one stability solve
//! at N = 512; and the finite-Delta model (no baseline): one Rayleigh-Ritz solve converged to
//! ~1e-8, the strong-form cross-check, and a sweep of 100 lambdas reusing the fluid operator;
//! the nonlinear model: the figure-7 runs (Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr, to the
//! first maximum of y(1/2, t)) at the default resolution (12 modes, 64 panels: sigma t_p
//! converged to 4e-5), the time per right-hand side and where it goes (against the NumPy
//! kernel assembly and LU of the baseline, the part a researcher would vectorize); the
//! small-amplitude dynamics to t_p at N = 64 with both integrators and at N = 128, 256 with
//! the implicit one.

use fluttering_runtime::small::dynamics::{simulate, Options};
use fluttering_runtime::small::matrices::{AddedMass, ModalMatrices};
use fluttering_runtime::small::stability::{About, GrowthRates, Spectrum};
use fluttering_runtime::{Chamber, Coefficients, Excess, InitialVolume, Truncation};
use std::hint::black_box;
use std::time::Instant;

fn median(mut f: impl FnMut(), repeat: usize) -> f64 {
    let mut t: Vec<f64> = (0..repeat)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn lambdas(k: usize) -> Vec<f64> {
    fluttering_runtime::sampling::logspace(1e-3, 1e3, k)
}

fn sweep(n: usize) -> f64 {
    let added = AddedMass::new(Coefficients::new(Truncation::new(n).unwrap()), 2.0).unwrap();
    let mut rates = GrowthRates::new(&added).unwrap();
    lambdas(1000)
        .into_iter()
        .map(|l| rates.at(l).unwrap())
        .sum()
}

fn sims() -> f64 {
    let d = Excess::new(0.01).unwrap();
    let v0 = InitialVolume::from_ratio(d, 0.01).unwrap();
    let tr = Truncation::new(2).unwrap();
    let opts = Options {
        rtol: 1e-10,
        ..Options::default()
    };
    lambdas(200)
        .into_iter()
        .map(|lambda| {
            let m = ModalMatrices::new(tr, Chamber::new(lambda, 2.0).unwrap());
            simulate(&m, v0, opts).unwrap().0.t_peak.unwrap()
        })
        .sum()
}

fn big() -> f64 {
    big_n(512)
}

fn big_n(n: usize) -> f64 {
    let m = ModalMatrices::new(Truncation::new(n).unwrap(), Chamber::new(0.1, 2.0).unwrap());
    let s = Spectrum::new(&m, About::Second, Excess::new(0.01).unwrap()).unwrap();
    s.principal().unwrap().sigma.re
}

/// One run to t_p at lambda = 0.1 with `method` (the dynamics' two integrators).
fn dynamics(n: usize, method: fluttering_runtime::small::stepper::Method) -> f64 {
    let m = ModalMatrices::new(Truncation::new(n).unwrap(), Chamber::new(0.1, 2.0).unwrap());
    let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
    let opts = Options {
        method,
        ..Options::default()
    };
    simulate(&m, v0, opts).unwrap().0.t_peak.unwrap()
}

/// The finite-Delta resolution that converges sigma to ~1e-8 (48 cosines or Chebyshev
/// intervals, 240 fluid panels).
const FINITE: fluttering_runtime::finite::stability::Resolution =
    fluttering_runtime::finite::stability::Resolution {
        modes: 48,
        panels: 240,
        grid: 64,
    };

/// One finite-Delta Rayleigh-Ritz solve at [`FINITE`].
fn finite_one() -> f64 {
    use fluttering_runtime::finite::stability::{rayleigh_ritz, Kinematics};
    rayleigh_ritz(
        Excess::new(0.1).unwrap(),
        Chamber::new(0.1, 2.0).unwrap(),
        About::Second,
        FINITE,
        Kinematics::Consistent,
    )
    .unwrap()
    .rate
}

/// The same solve in strong form (collocation degree 48, 240 panels): the cross-check's cost.
fn finite_strong() -> f64 {
    use fluttering_runtime::finite::strong_form::strong_form;
    strong_form(
        Excess::new(0.1).unwrap(),
        Chamber::new(0.1, 2.0).unwrap(),
        About::Second,
        48,
        FINITE,
    )
    .unwrap()
    .rate
}

/// 100 lambdas at one Delta, reusing the lambda-independent fluid operator and masses.
fn finite_sweep() -> f64 {
    use fluttering_runtime::finite::stability::{FiniteProblem, Kinematics};
    let p = FiniteProblem::new(
        Excess::new(0.1).unwrap(),
        2.0,
        About::Second,
        FINITE,
        Kinematics::Consistent,
    )
    .unwrap();
    lambdas(100)
        .into_iter()
        .map(|l| p.at(l).unwrap().rate)
        .sum()
}

/// One figure-7 run to the first maximum; returns (seconds, right-hand sides).
fn nonlinear_run(lambda: f64) -> (f64, usize) {
    use fluttering_runtime::finite::dynamics::{simulate, Options, Resolution};
    use fluttering_runtime::small::dynamics::Until;
    let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
    let t = Instant::now();
    let run = simulate(
        Chamber::new(lambda, 2.0).unwrap(),
        v0,
        Resolution::DYNAMICS,
        Options {
            until: Until::FirstMax,
            ..Options::default()
        },
    )
    .unwrap();
    (t.elapsed().as_secs_f64(), run.summary.evaluations)
}

/// Where one right-hand side goes (default resolution, the asymmetric state of a figure-7
/// run with a velocity): the kernel with its gradients, its LU, the whole fluid part (both
/// multi-right-hand-side solves and the shape derivative), and the full evaluation.
fn rhs_breakdown() -> Vec<(&'static str, f64)> {
    use fluttering_runtime::finite::dynamics::{Model, Resolution};
    use fluttering_runtime::finite::fluid::{KernelGradients, Panels};
    use fluttering_runtime::finite::statics::Elastica;
    use fluttering_runtime::nalgebra::DVector;
    let d = Excess::new(0.01).unwrap();
    let res = Resolution::DYNAMICS;
    let model = Model::new(d, Chamber::new(0.1, 2.0).unwrap(), res).unwrap();
    let v0 = InitialVolume::from_ratio(d, 0.01).unwrap();
    let e = Elastica::with_volume(v0, 64).unwrap();
    let (q, _) = model.equilibrium(&e, v0.get()).unwrap();
    let qd = DVector::from_fn(res.modes, |k, _| 0.1 / (1.0 + k as f64));
    let panels = Panels::new(0.99, 2.0, res.panels, 6.0);
    let x: Vec<(f64, f64)> = panels.s.iter().map(|&s| e.position(s)).collect();
    let mut g = KernelGradients::default();
    let a = panels.matrix(&x, Some(&mut g));
    vec![
        (
            "kernel and gradients (63 nodes)",
            median(
                || {
                    black_box(panels.matrix(&x, Some(&mut g)));
                },
                201,
            ),
        ),
        (
            "kernel only",
            median(
                || {
                    black_box(panels.matrix(&x, None));
                },
                201,
            ),
        ),
        (
            "LU of the kernel",
            median(
                || {
                    black_box(a.clone().lu());
                },
                201,
            ),
        ),
        (
            "fluid terms (M_f, shape derivative)",
            median(
                || {
                    black_box(model.fluid_terms(&q, &qd).unwrap());
                },
                201,
            ),
        ),
        (
            "one right-hand side (all of it)",
            median(
                || {
                    black_box(model.evaluate(&q, &qd).unwrap());
                },
                201,
            ),
        ),
    ]
}

fn baseline() -> Option<serde_json::Value> {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/baseline.py");
    let out = std::process::Command::new("python3")
        .arg(script)
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!("baseline failed: {}", String::from_utf8_lossy(&out.stderr));
        return None;
    }
    serde_json::from_slice(&out.stdout).ok()
}

fn main() {
    // The Rust column on one core per solve, as the baseline's BLAS (faer's kernels
    // sequential; the stability solve's two parity blocks still run on two rayon threads, which
    // the `1 thread` row below turns off too).
    fluttering_runtime::linalg::single_threaded(true);
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map(|pool| {
            median(
                || {
                    black_box(pool.install(big));
                },
                5,
            )
        })
        .ok();
    let n1024 = median(
        || {
            black_box(big_n(1024));
        },
        3,
    );
    let rust = [
        (
            "sweep8",
            "sigma, 1000 lambdas, N = 8",
            median(
                || {
                    black_box(sweep(8));
                },
                7,
            ),
        ),
        (
            "sweep64",
            "sigma, 1000 lambdas, N = 64",
            median(
                || {
                    black_box(sweep(64));
                },
                3,
            ),
        ),
        (
            "sims",
            "200 simulations to t_p, N = 2",
            median(
                || {
                    black_box(sims());
                },
                3,
            ),
        ),
        (
            "big",
            "one stability solve, N = 512",
            median(
                || {
                    black_box(big());
                },
                3,
            ),
        ),
        (
            "finite",
            "finite-Delta solve (basis 48)",
            median(
                || {
                    black_box(finite_one());
                },
                5,
            ),
        ),
        (
            "finite_strong",
            "finite-Delta strong form (deg 48)",
            median(
                || {
                    black_box(finite_strong());
                },
                5,
            ),
        ),
        (
            "finite_sweep",
            "finite-Delta, 100 lambdas",
            median(
                || {
                    black_box(finite_sweep());
                },
                3,
            ),
        ),
    ];
    let nonlinear: Vec<(f64, (f64, usize))> = [100.0, 0.1]
        .into_iter()
        .map(|l| {
            let runs: Vec<(f64, usize)> = (0..3).map(|_| nonlinear_run(l)).collect();
            let mut t: Vec<f64> = runs.iter().map(|r| r.0).collect();
            t.sort_by(f64::total_cmp);
            (l, (t[1], runs[0].1))
        })
        .collect();
    // The pair as a user runs it on this machine: both runs at once, one per core.
    let pair = median(
        || {
            black_box(rayon::join(|| nonlinear_run(100.0), || nonlinear_run(0.1)));
        },
        3,
    );
    let breakdown = rhs_breakdown();
    use fluttering_runtime::small::stepper::Method;
    let integrators: Vec<(String, f64)> = [
        (64, Method::Explicit, 1),
        (64, Method::Implicit, 5),
        (128, Method::Implicit, 3),
        (256, Method::Implicit, 1),
    ]
    .into_iter()
    .map(|(n, method, repeat)| {
        (
            format!("N = {n:<3}, {}", method.name()),
            median(
                || {
                    black_box(dynamics(n, method));
                },
                repeat,
            ),
        )
    })
    .collect();
    let base = baseline();
    println!(
        "{:<34} {:>12} {:>12} {:>9}",
        "task", "rust [s]", "scipy [s]", "ratio"
    );
    for (key, what, t) in rust {
        let py = base.as_ref().and_then(|b| b[key].as_f64());
        match py {
            Some(p) => println!("{what:<34} {t:>12.3e} {p:>12.3e} {:>8.1}x", p / t),
            None => println!("{what:<34} {t:>12.3e} {:>12} {:>9}", "n/a", "n/a"),
        }
    }
    if let (Some(t1), Some(p)) = (one_thread, base.as_ref().and_then(|b| b["big"].as_f64())) {
        println!(
            "{:<34} {t1:>12.3e} {p:>12.3e} {:>8.1}x",
            "the N = 512 solve on 1 thread",
            p / t1
        );
    }
    println!(
        "{:<34} {n1024:>12.3e} {:>12} {:>9}",
        "one stability solve, N = 1024", "", ""
    );
    println!("\nsmall-amplitude dynamics to t_p, lambda = 0.1, rtol 1e-12 (no SciPy column: its");
    println!("solve_ivp would need the N-mode static shape; DOP853 is the explicit reference):");
    for (what, t) in &integrators {
        println!("  {what:<30} {t:>9.3} s");
    }
    println!("\nnonlinear model, figure-7 runs to the first maximum (12 modes, 64 panels):");
    for (l, (t, evals)) in &nonlinear {
        println!(
            "  lambda = {l:<5}: {t:.3} s, {evals} right-hand sides, {:.3} ms each",
            1e3 * t / *evals as f64
        );
    }
    let sequential: f64 = nonlinear.iter().map(|(_, (t, _))| t).sum();
    println!(
        "  the pair: {sequential:.3} s one after the other, {pair:.3} s side by side (rayon::join)"
    );
    println!("one right-hand side, where it goes:");
    let py = base.as_ref().and_then(|b| b["kernel_lu"].as_f64());
    for (what, t) in &breakdown {
        println!("  {what:<38} {:>9.3} ms", 1e3 * t);
    }
    if let Some(p) = py {
        let rust: f64 = breakdown[0].1 + breakdown[2].1;
        println!(
            "  NumPy kernel and gradients + LU: {:.3} ms against {:.3} ms here ({:.1}x)",
            1e3 * p,
            1e3 * rust,
            p / rust
        );
    }
}
