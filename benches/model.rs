//! Benchmark of the model against the plain NumPy/SciPy baseline (`benches/baseline.py`), run in
//! the same session: `cargo bench --bench model`. Prints each task's time on both sides and the
//! ratio. Needs `python3` with numpy and scipy for the baseline column (`pip install numpy
//! scipy`); without them only the Rust column is printed.
//!
//! Tasks: sigma about the second mode for 1000 log-spaced lambdas in [1e-3, 1e3] at N = 8 and
//! N = 64 (L_y = 2); 200 simulations to t_p at N = 2 (rtol 1e-10, events); one stability solve
//! at N = 512; and the finite-Delta model (no baseline): one Rayleigh-Ritz solve converged to
//! ~1e-8, the strong-form cross-check, and a sweep of 100 lambdas reusing the fluid operator.

use fluttering_runtime::dynamics::{simulate, Options};
use fluttering_runtime::matrices::{AddedMass, ModalMatrices};
use fluttering_runtime::stability::{About, GrowthRates, Spectrum};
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
    (0..k)
        .map(|i| 1e-3 * 1e6f64.powf(i as f64 / (k - 1) as f64))
        .collect()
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
    let m = ModalMatrices::new(
        Truncation::new(512).unwrap(),
        Chamber::new(0.1, 2.0).unwrap(),
    );
    let s = Spectrum::new(&m, About::Second, Excess::new(0.01).unwrap()).unwrap();
    s.principal().unwrap().sigma.re
}

/// The finite-Delta resolution that converges sigma to ~1e-8 (48 cosines or Chebyshev
/// intervals, 240 fluid panels).
const FINITE: fluttering_runtime::finite::stability::Resolution =
    fluttering_runtime::finite::stability::Resolution {
        basis: 48,
        fluid: 240,
        base: 64,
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
}
