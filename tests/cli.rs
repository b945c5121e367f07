//! CLI behaviour: exit codes, JSON keys of the interface contract, one-line errors naming the
//! flag, `--cases` files, sweep shards.

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fluttering"))
        .args(args)
        .output()
        .expect("run fluttering")
}

fn json(args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    let out = run(&a);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn one_line_error(args: &[&str], flag: &str) {
    let out = run(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(flag), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn matrices_json_keys() {
    let v = json(&["matrices", "--n", "3", "--lambda", "0.1", "--exact"]);
    for key in [
        "n",
        "fluid_modes",
        "w",
        "t",
        "v",
        "c",
        "w_exact",
        "t_exact",
        "v_exact",
        "c_exact",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["w"].as_array().unwrap().len(), 3);
    assert_eq!(v["w"][0].as_array().unwrap().len(), 3);
    assert_eq!(v["w_exact"][0][0]["num"], "2");
    assert_eq!(v["w_exact"][0][0]["pi_power"], -1);
    let no_t = json(&["matrices", "--n", "2"]);
    assert!(no_t["t"].is_null());
}

#[test]
fn bad_values_name_the_flag_and_exit_2() {
    one_line_error(&["matrices", "--n", "0"], "--n");
    one_line_error(&["matrices", "--n", "3", "--lambda", "-1"], "--lambda");
    one_line_error(
        &["matrices", "--n", "3", "--fluid-modes", "100000"],
        "--fluid-modes",
    );
    one_line_error(
        &["stability", "--about", "2", "--lambda", "1", "--ly", "0"],
        "--ly",
    );
    one_line_error(&["statics", "--delta", "1.5"], "--delta");
    one_line_error(&["statics", "--v0-ratio", "2"], "--v0-ratio");
    one_line_error(&["simulate", "--lambda", "1", "--until", "never"], "until");
    one_line_error(
        &[
            "sweep",
            "stability",
            "--about",
            "2",
            "--lambda-min",
            "1",
            "--lambda-max",
            "10",
            "--shard",
            "3/2",
        ],
        "--shard",
    );
    one_line_error(&["verify", "--only", "XYZ-9"], "--only");
    one_line_error(&["stability", "--about", "3", "--lambda", "1"], "--about");
    one_line_error(
        &["stability", "--about", "2", "--lambda", "abc"],
        "--lambda",
    );
    one_line_error(&["matrices", "--n", "3", "--bogus"], "--bogus");
}

#[test]
fn stability_and_statics_keys() {
    let s = json(&["stability", "--about", "2", "--lambda", "0.1"]);
    for key in ["sigma", "mu", "eigenvalues", "class", "beta", "amplitudes"] {
        assert!(s.get(key).is_some(), "missing {key}");
    }
    assert_eq!(s["class"], "odd");
    let o = json(&["stability", "--about", "1", "--lambda", "0.1"]);
    assert!(o["omega"].as_f64().unwrap() > 0.0);
    assert!(o["beta"].is_null());
    let st = json(&[
        "statics",
        "--delta",
        "0.01",
        "--v0-ratio",
        "0.5",
        "--n",
        "4",
    ]);
    assert_eq!(st["branch"], "asymmetric");
    assert_eq!(st["amplitudes"].as_array().unwrap().len(), 4);
}

/// The JSON keys of `simulate`, the same for both models.
const SIMULATE_KEYS: [&str; 11] = [
    "sigma",
    "t_peak",
    "sigma_t_peak",
    "e_sheet_kinetic_peak",
    "e_fluid_peak",
    "e_sheet_potential_peak",
    "p_bar_peak",
    "midpoint_max_t",
    "midpoint_max",
    "energy_drift",
    "constraint_drift",
];

#[test]
fn simulate_summary_and_csv() {
    let s = json(&["simulate", "--lambda", "100", "--n", "2"]);
    for key in SIMULATE_KEYS {
        assert!(s.get(key).is_some(), "missing {key}");
    }
    assert!(s["energy_drift"].as_f64().unwrap() < 1e-10);
    let out = run(&["simulate", "--lambda", "100", "--n", "2", "--format", "csv"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let header = text.lines().next().unwrap();
    assert_eq!(
        header,
        "t,a_1,a_2,da_1,da_2,fx,e_sheet_kinetic,e_sheet_potential,e_fluid,p_bar,v_du,y_mid"
    );
    assert!(text.lines().count() > 10);
}

#[test]
fn finite_simulate_summary_and_csv() {
    let base = [
        "simulate", "--finite", "--lambda", "100", "--modes", "8", "--panels", "48", "--grid", "48",
    ];
    let s = json(&base);
    for key in SIMULATE_KEYS {
        assert!(s.get(key).is_some(), "missing {key}");
    }
    assert_eq!(s["model"], "finite");
    // Measured 5.52758531 (sigma t_p), energy drift 3.1e-6 at this resolution.
    assert!((s["sigma_t_peak"].as_f64().unwrap() - 5.5276).abs() < 1e-3);
    assert!(s["energy_drift"].as_f64().unwrap() < 1e-5);
    let mut csv = base.to_vec();
    csv.extend(["--format", "csv", "--until", "0.05"]);
    let out = run(&csv);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("t,q_0,q_1,") && header.contains("q_7,dq_0,"));
    assert!(header.ends_with("dq_7,fx,e_sheet_kinetic,e_sheet_potential,e_fluid,p_bar,v_du,y_mid"));
    assert!(text.lines().count() > 10);
    let mut bad = base.to_vec();
    bad[5] = "2";
    one_line_error(&bad, "modes");
    // A flag of the other model warns (the table in commands/mod.rs).
    let out = run(&[
        "simulate", "--lambda", "1", "--dt", "0.1", "--format", "json",
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("warning: --dt is ignored with --model small"));
}

#[test]
fn sweep_shards_tile_the_full_sweep() {
    let base = [
        "sweep",
        "stability",
        "--about",
        "2",
        "--lambda-min",
        "0.01",
        "--lambda-max",
        "100",
        "--points",
        "11",
    ];
    let full = String::from_utf8(run(&base).stdout).unwrap();
    let mut joined = vec!["lambda,sigma".to_string()];
    for i in 1..=3 {
        let mut a = base.to_vec();
        let shard = format!("{i}/3");
        a.extend(["--shard", &shard]);
        let out = String::from_utf8(run(&a).stdout).unwrap();
        joined.extend(out.lines().skip(1).map(String::from));
    }
    assert_eq!(full.lines().collect::<Vec<_>>(), joined);
    assert_eq!(full.lines().count(), 12);
}

#[test]
fn verify_default_runs_and_cases_files_parse() {
    let v = json(&["verify", "--only", "LIN-2"]);
    assert!(v["claims"]
        .as_array()
        .unwrap()
        .iter()
        .all(|e| e["id"].as_str().unwrap().starts_with("LIN-2")));
    assert_eq!(v["summary"]["LIN-2"], "holds");
    let dir = std::env::temp_dir().join(format!("fluttering-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let toml = dir.join("cases.toml");
    std::fs::write(
        &toml,
        "[[case]]\nlambda = 0.5\nly = 1.5\n\n[[case]]\nn = 4\n",
    )
    .unwrap();
    let v = json(&[
        "verify",
        "--only",
        "LIN-2",
        "--cases",
        toml.to_str().unwrap(),
    ]);
    assert_eq!(v["cases"].as_array().unwrap().len(), 2);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[[case]]\nlambda = 0.5\n\n[[case]]\nlamda = 2\n").unwrap();
    let out = run(&["verify", "--cases", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("line 5") && err.contains("lamda"), "{err}");
    let json_file = dir.join("cases.json");
    std::fs::write(&json_file, r#"[{"lambda": 2.0, "ly": -1}]"#).unwrap();
    let out = run(&["verify", "--cases", json_file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("L_y"));
}

/// The paper's PET-in-water example as `dimensional` flags.
const PET: [&str; 19] = [
    "dimensional",
    "--sheet-length",
    "5.5e-3",
    "--chamber-length",
    "5e-3",
    "--chamber-height",
    "5e-3",
    "--chamber-width",
    "5e-3",
    "--thickness",
    "1e-4",
    "--youngs-modulus",
    "1e9",
    "--poisson-ratio",
    "0.3",
    "--sheet-density",
    "1500",
    "--fluid-density",
    "1000",
];

#[test]
fn dimensional_keys() {
    let v = json(&PET);
    for key in [
        "lambda",
        "ly",
        "delta",
        "bending_modulus",
        "t_star",
        "sigma_si",
        "omega_si",
        "t_peak_si",
        "p_bar_peak_si",
        "reynolds",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["reynolds"].is_null());
}

#[test]
fn finite_stability_cross_checks_its_two_discretizations() {
    let v = json(&[
        "stability",
        "--finite",
        "--about",
        "2",
        "--lambda",
        "0.1",
        "--delta",
        "0.1",
        "--cross-check",
    ]);
    let sigma = v["sigma"].as_f64().unwrap();
    let strong = v["strong_form_rate"].as_f64().unwrap();
    // Rayleigh-Ritz at 32 cosines converges like Nb^-5 (measured 4.5e-9 from the strong form).
    assert!((sigma - strong).abs() < 2e-8 * sigma, "{sigma} vs {strong}");
    assert!(v["beta"].as_f64().unwrap() > 0.0);
    let plain = json(&["stability", "--finite", "--about", "1", "--lambda", "1"]);
    assert!(plain["strong_form_rate"].is_null() && plain["beta"].is_null());
    // --cross-check is of the finite model: ignored with a warning by the small one.
    let out = run(&[
        "stability",
        "--about",
        "2",
        "--lambda",
        "1",
        "--cross-check",
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("warning: --cross-check is ignored with --model small"));
    // --model finite is the same run as its alias --finite.
    let alias = json(&[
        "stability",
        "--model",
        "finite",
        "--about",
        "1",
        "--lambda",
        "1",
    ]);
    assert_eq!(alias, plain);
}

/// Ctrl-C (SIGINT) ends a long command within 2 s with status 130, whichever
/// command it is: the claims table, the convergence study, a nonlinear run.
#[test]
fn sigint_stops_long_commands_with_130() {
    for args in [
        vec!["verify"],
        vec!["convergence"],
        vec![
            "simulate", "--finite", "--lambda", "0.1", "--modes", "16", "--panels", "96",
        ],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_fluttering"))
            .args(&args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("spawn");
        std::thread::sleep(std::time::Duration::from_millis(400));
        let sent = std::time::Instant::now();
        let status = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .expect("kill");
        assert!(status.success());
        let code = loop {
            if let Some(s) = child.try_wait().expect("wait") {
                break s.code();
            }
            assert!(
                sent.elapsed().as_secs_f64() < 2.0,
                "{args:?} still running 2 s after SIGINT"
            );
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        assert_eq!(code, Some(130), "{args:?}");
    }
}

/// Warnings are on stderr in the table format too, one line each, and in JSON's `warnings`.
#[test]
fn warnings_reach_stderr_in_every_format() {
    let out = run(&["statics", "--delta", "0.5", "--v0-ratio", "0.1"]);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("warning: Delta = 0.5"), "{err}");
    assert!(!String::from_utf8_lossy(&out.stdout).contains("warning"));
    let v = json(&["statics", "--delta", "0.5", "--v0-ratio", "0.1"]);
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(1));
    let out = run(&[
        "stability",
        "--about",
        "2",
        "--lambda",
        "0.1",
        "--delta",
        "0.5",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--delta is ignored with --model small"));
}

/// Every error names its flag; misspellings get clap's suggestion; a numerical failure is not
/// bad input.
#[test]
fn errors_name_their_flag() {
    one_line_error(
        &["stability", "--about", "2", "--lambda", "0.1", "--n", "1"],
        "--n",
    );
    one_line_error(
        &["simulate", "--lambda", "1", "--until", "never"],
        "--until",
    );
    one_line_error(&["simulate", "--lambda", "1", "--rtol", "1"], "--rtol");
    one_line_error(
        &["simulate", "--finite", "--lambda", "1", "--modes", "99"],
        "--modes",
    );
    one_line_error(&["simulate", "--lambda", "1", "--lamda", "2"], "'--lambda'");
    one_line_error(&["stabilty"], "'stability'");
}

/// `docs` checks `--out` before computing, refuses a folder of something else, and `--check`
/// on a missing folder says so.
#[test]
fn docs_checks_its_folder_first() {
    let t = std::time::Instant::now();
    one_line_error(&["docs", "--out", "/proc/no-such-place/x"], "--out");
    assert!(
        t.elapsed().as_secs_f64() < 1.0,
        "computed before checking --out"
    );
    let dir = std::env::temp_dir().join(format!("fluttering-not-docs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    one_line_error(&["docs", "--out", dir.to_str().unwrap()], "--force");
    let missing = dir.join("missing");
    one_line_error(
        &["docs", "--check", "--out", missing.to_str().unwrap()],
        "no folder",
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The default `simulate` reports both events of its summary.
#[test]
fn simulate_reports_both_events_by_default() {
    for args in [
        vec!["simulate", "--lambda", "25", "--n", "2"],
        vec!["simulate", "--lambda", "0.1"],
    ] {
        let v = json(&args);
        assert!(
            v["t_peak"].is_f64() && v["midpoint_max"].is_f64(),
            "{args:?}: {v}"
        );
    }
}

/// Every CSV is one tidy table: one header, every row as wide, numeric columns that parse (the
/// text columns are named), no blank lines or second tables.
#[test]
fn every_csv_is_one_tidy_table() {
    let text_columns = [
        "class",
        "principal",
        "branch",
        "id",
        "verdict",
        "case",
        "what",
        "route",
        "rule",
        "label",
        "kind",
    ];
    let commands: Vec<Vec<&str>> = vec![
        vec!["stability", "--about", "2", "--lambda", "0.1"],
        vec!["stability", "--about", "1", "--lambda", "0.1", "--n", "4"],
        vec![
            "stability",
            "--finite",
            "--about",
            "2",
            "--lambda",
            "0.1",
            "--delta",
            "0.1",
            "--modes",
            "8",
        ],
        vec!["statics", "--delta", "0.01", "--v0-ratio", "0.5"],
        vec!["statics", "--finite", "--delta", "0.1", "--v0-ratio", "0.5"],
        vec!["convergence", "--n-max", "8"],
        vec!["simulate", "--lambda", "100", "--n", "2"],
        vec![
            "sweep",
            "stability",
            "--about",
            "2",
            "--lambda-min",
            "0.1",
            "--lambda-max",
            "10",
            "--points",
            "5",
        ],
        vec!["verify", "--only", "LIN-2"],
    ];
    for args in commands {
        let mut a = args.clone();
        a.extend(["--format", "csv"]);
        let out = run(&a);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().expect("header").split(',').collect();
        let mut rows = 0;
        for line in lines {
            assert!(!line.is_empty(), "{args:?}: a blank line (a second table?)");
            // Quoted cells (free text) may hold commas; only check unquoted rows' widths.
            if line.contains('"') {
                rows += 1;
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), header.len(), "{args:?}: {line}");
            for (h, c) in header.iter().zip(&cells) {
                if !text_columns.contains(h) && !c.is_empty() {
                    assert!(
                        c.parse::<f64>().is_ok(),
                        "{args:?}: column {h}: {c:?} is not a number"
                    );
                }
            }
            rows += 1;
        }
        assert!(rows > 0, "{args:?}: no rows");
    }
}

/// Extension A on the command line: the default output has no channel keys (the paper's model
/// is unchanged), a channel adds them, the quadratic eigenproblem agrees with the N = 2 closed
/// form (A.5) on the same line, and a bad or finite-model channel is an input error.
#[test]
fn channel_flags_on_stability_and_simulate() {
    let plain = json(&["simulate", "--lambda", "0.1", "--n", "2"]);
    assert!(plain.get("channel").is_none() && plain.get("dissipated_fraction").is_none());
    let s = json(&[
        "stability",
        "--about",
        "2",
        "--lambda",
        "0.1",
        "--n",
        "2",
        "--channel-inertance",
        "1.5",
        "--channel-resistance",
        "4",
    ]);
    let (sigma, closed) = (
        s["sigma"].as_f64().unwrap(),
        s["sigma_n2_closed_form"].as_f64().unwrap(),
    );
    assert!(
        (sigma - closed).abs() < 1e-12 * closed,
        "{sigma} vs {closed}"
    );
    assert!(sigma < plain["sigma"].as_f64().unwrap());
    assert_eq!(s["channel"]["resistance"].as_f64(), Some(4.0));
    let one = json(&[
        "stability",
        "--about",
        "1",
        "--lambda",
        "0.1",
        "--channel-resistance",
        "4",
    ]);
    assert_eq!(one["class"], "even");
    assert!(one["quality_factor"].is_null(), "the even mode is undamped");
    let sim = json(&[
        "simulate",
        "--lambda",
        "0.1",
        "--n",
        "2",
        "--channel-inertance",
        "1",
        "--channel-loss",
        "5",
    ]);
    let (drop, p) = (
        sim["channel_pressure_drop_peak"].as_f64().unwrap(),
        sim["p_bar_peak"].as_f64().unwrap(),
    );
    // Method A5.3: R = iota/(L_y + iota) = 1/3 at N = 2, whatever k.
    assert!((drop / p - 1.0 / 3.0).abs() < 1e-4, "R = {}", drop / p);
    let w = sim["dissipated_fraction"].as_f64().unwrap();
    assert!(w > 0.0 && w < 1.0, "{w}");
    one_line_error(
        &["simulate", "--lambda", "0.1", "--channel-resistance", "-2"],
        "channel_resistance",
    );
    one_line_error(
        &[
            "stability",
            "--about",
            "2",
            "--lambda",
            "0.1",
            "--finite",
            "--channel-inertance",
            "1",
        ],
        "channel_inertance",
    );
}

/// Extension B on the command line: the exact root beside its first-order value, the first
/// mode's decay and quality factor, the dissipated energy of a run, the device's eps, layer
/// thickness and cavitation margin; bad values are input errors.
#[test]
fn viscous_flags_on_stability_simulate_and_dimensional() {
    let plain = json(&["stability", "--about", "2", "--lambda", "0.1"]);
    let s = json(&[
        "stability",
        "--about",
        "2",
        "--lambda",
        "0.1",
        "--viscous-eps",
        "1e-3",
    ]);
    let (exact, first) = (
        s["sigma"].as_f64().unwrap(),
        s["sigma_first_order"].as_f64().unwrap(),
    );
    let sigma0 = plain["sigma"].as_f64().unwrap();
    assert!(exact < sigma0);
    // First order: the two corrections agree to O(eps) of themselves.
    assert!(
        ((exact - sigma0) / (first - sigma0) - 1.0).abs() < 0.05,
        "{exact} {first} {sigma0}"
    );
    let one = json(&[
        "stability",
        "--about",
        "1",
        "--lambda",
        "0.1",
        "--viscous-eps",
        "1e-3",
    ]);
    let (g, q) = (
        one["decay_rate"].as_f64().unwrap(),
        one["quality_factor"].as_f64().unwrap(),
    );
    assert!(g > 0.0 && (q - one["omega"].as_f64().unwrap() / (2.0 * g)).abs() < 1e-9 * q);
    let sim = json(&[
        "simulate",
        "--lambda",
        "0.1",
        "--n",
        "3",
        "--viscous-eps",
        "1e-3",
    ]);
    let w = sim["viscous_work_fraction"].as_f64().unwrap();
    assert!(w > 0.0 && w == sim["dissipated_fraction"].as_f64().unwrap());
    assert!(sim["layer_energy_fraction"].as_f64().unwrap() < w);
    assert!(sim["energy_drift"].as_f64().unwrap() < 1e-9);
    let d = json(&[&PET[..], &["--viscosity", "1e-3"]].concat());
    let eps = d["viscous"]["eps"].as_f64().unwrap();
    assert!((eps - 0.00636).abs() < 1e-5, "{eps}");
    assert!(d["viscous"]["first_order_valid"].as_bool().unwrap());
    assert!(d["cavitation"]["margin_si"].as_f64().is_some());
    one_line_error(
        &[
            "stability",
            "--about",
            "2",
            "--lambda",
            "0.1",
            "--viscous-eps",
            "-1",
        ],
        "viscous_eps",
    );
    one_line_error(
        &[
            "simulate",
            "--lambda",
            "0.1",
            "--finite",
            "--viscous-eps",
            "1e-3",
        ],
        "viscous_eps",
    );
}

/// Output that is lost is an error: a full device exits 1 with a message (it exited 0), in the
/// one-shot and the streaming commands alike.
#[test]
fn lost_output_is_an_error() {
    let full = std::path::Path::new("/dev/full");
    if !full.exists() {
        return; // not a Linux machine: nothing to write to that fills
    }
    for args in [
        &[
            "stability",
            "--about",
            "2",
            "--lambda",
            "0.1",
            "--format",
            "csv",
        ][..],
        &[
            "sweep",
            "stability",
            "--about",
            "2",
            "--lambda-min",
            "0.1",
            "--lambda-max",
            "1",
            "--points",
            "4",
        ][..],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_fluttering"))
            .args(args)
            .stdout(std::fs::OpenOptions::new().write(true).open(full).unwrap())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("could not be written"), "{args:?}: {err}");
    }
}

/// `--out` that cannot be written is bad input (exit 2, like `docs --out`), a typed error
/// naming the option; a sweep of unbounded size is refused up front with an estimate; the
/// finite model's flags given to the small-amplitude one warn alike.
#[test]
fn unwritable_out_unbounded_sweeps_and_ignored_flags() {
    let out = run(&[
        "stability",
        "--about",
        "2",
        "--lambda",
        "0.1",
        "--out",
        "/proc/fluttering-out",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out /proc/fluttering-out"));
    let out = run(&[
        "sweep",
        "stability",
        "--about",
        "2",
        "--lambda-min",
        "1e-3",
        "--lambda-max",
        "1e3",
        "--points",
        "100000000000",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--yes") && err.contains("one measured"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    for flag in [["--delta", "0.5"], ["--modes", "64"]] {
        let out = run(&[
            "stability",
            "--about",
            "2",
            "--lambda",
            "0.1",
            flag[0],
            flag[1],
        ]);
        assert!(out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!(
                "warning: {} is ignored with --model small",
                flag[0]
            )),
            "{err}"
        );
    }
}

/// Every stability result carries its certificate; at N = 2048, where the old route returned
/// sigma = 0 without a word, the value is the converged one.
#[test]
fn stability_json_carries_its_certificate() {
    let v = json(&[
        "stability",
        "--about",
        "2",
        "--lambda",
        "0.1",
        "--n",
        "2048",
    ]);
    assert!((v["sigma"].as_f64().unwrap() - 4.060711559090).abs() < 1e-11);
    assert!(v["residual"].as_f64().unwrap() < 1e-8);
    assert_eq!(v["negative_modes"], v["negative_stiffness"]);
    let d = json(&[
        "stability",
        "--about",
        "2",
        "--lambda",
        "0.1",
        "--viscous-eps",
        "0.01",
        "--n",
        "256",
    ]);
    assert!(d["residual"].as_f64().unwrap() < 1e-8);
    assert!(
        (d["sigma"].as_f64().unwrap() - 4.04378889).abs() < 1e-7,
        "{}",
        d["sigma"]
    );
}
