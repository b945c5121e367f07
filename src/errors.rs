//! The command line's view of the library's errors: the flag each parameter name is reported
//! under, the one-line message led by that flag, and the exit status of each kind. Used by the
//! dispatcher and by the commands that stream (`sweep`), so it sits apart from both.

/// The exit status of a library error: 2 bad input, 3 a numerical failure.
pub fn exit_code(e: &fluttering_runtime::Error) -> u8 {
    if e.is_input() {
        2
    } else {
        3
    }
}

/// The flag of each parameter name the library reports ([`fluttering_runtime::Error::OutOfRange`]
/// names the parameter as the paper writes it): one table for every subcommand.
const FLAGS: &[(&str, &str)] = &[
    ("lambda", "--lambda"),
    ("L_y", "--ly"),
    ("Delta", "--delta"),
    ("v_du(0)", "--v0"),
    ("v0_ratio", "--v0-ratio"),
    ("N", "--n"),
    ("n", "--n"),
    ("rtol", "--rtol"),
    ("until", "--until"),
    ("dt", "--dt"),
    ("n_max", "--n-max"),
    ("sample_dt", "--sample-dt"),
    ("modes", "--modes"),
    ("basis", "--basis"),
    ("fluid panels", "--panels"),
    ("grid degree", "--grid"),
    ("base degree", "--grid"),
    // The CLI sets the strong form's collocation degree to 2 --basis.
    ("collocation degree", "--basis"),
    ("mode", "--about"),
    ("sheet_length", "--sheet-length"),
    ("chamber_length", "--chamber-length"),
    ("chamber_height", "--chamber-height"),
    ("chamber_width", "--chamber-width"),
    ("thickness", "--thickness"),
    ("youngs_modulus", "--youngs-modulus"),
    ("poisson_ratio", "--poisson-ratio"),
    ("sheet_density", "--sheet-density"),
    ("fluid_density", "--fluid-density"),
    ("viscosity", "--viscosity"),
    ("channel_inertance", "--channel-inertance"),
    ("channel_resistance", "--channel-resistance"),
    ("channel_loss", "--channel-loss"),
    ("channel_length", "--channel-length"),
    ("channel_gap", "--channel-gap"),
    ("channel_width", "--channel-width"),
    ("channel_loss_coefficient", "--channel-loss-coefficient"),
    ("viscous_eps", "--viscous-eps"),
    ("viscous_span", "--viscous-span"),
    ("ambient_pressure", "--ambient-pressure"),
    ("vapour_pressure", "--vapour-pressure"),
    ("integrator", "--integrator"),
    // Parameters of the library's Gauss-Legendre stepper that the CLI fixes (4 stages, the
    // Newton tolerance 1e-3 rtol, (A, A') of one length): no flag, the message alone.
    ("stages", ""),
    ("tol", ""),
    ("qdot0", ""),
    // The degree of a matrix polynomial the library's damped solvers build themselves.
    ("degree", ""),
];

/// The library's parameter name of `flag` (the inverse of [`FLAGS`]); the flag itself when it
/// has none.
pub fn parameter_of(flag: &'static str) -> &'static str {
    FLAGS
        .iter()
        .find(|(_, f)| *f == flag)
        .map_or(flag, |(n, _)| n)
}

/// The error in one line, led by the flag it concerns.
pub fn flagged(e: &fluttering_runtime::Error) -> String {
    use fluttering_derive::Error as Derive;
    use fluttering_runtime::Error;
    let flag = match e {
        Error::OutOfRange { name, .. } => {
            FLAGS.iter().find(|(n, _)| n == name).map_or("", |(_, f)| f)
        }
        Error::Truncation(Derive::SheetModes { .. }) => "--n",
        Error::Truncation(Derive::FluidModes { .. }) => "--fluid-modes",
        Error::Truncation(Derive::TooLarge { .. }) => "--n",
        _ => "",
    };
    if flag.is_empty() {
        e.to_string()
    } else {
        format!("{flag}: {e}")
    }
}

#[cfg(test)]
mod tests {
    /// Every parameter name the library can report has a flag in [`super::FLAGS`].
    #[test]
    fn every_reported_parameter_has_a_flag() {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/runtime/src");
        let mut names = Vec::new();
        let mut stack = vec![std::path::PathBuf::from(root)];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).unwrap();
                    for key in ["out_of_range(", "positive(", "within(", "non_negative("] {
                        for part in text.split(key).skip(1) {
                            let part = part.trim_start();
                            if let Some(rest) = part.strip_prefix('"') {
                                names.push(rest.split('"').next().unwrap().to_string());
                            }
                        }
                    }
                }
            }
        }
        assert!(names.len() > 20, "found only {names:?}");
        for n in names {
            assert!(
                super::FLAGS.iter().any(|(p, _)| *p == n),
                "parameter {n:?} has no flag"
            );
        }
    }
}
