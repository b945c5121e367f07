//! The generated code for N in {1, 2, 3, 8, 33} compiles (build.rs emits it, this module
//! includes it), its constants equal the run-time values bit for bit, its `assemble_t` equals
//! the run-time T, and the committed copy for the default N is fresh.

use crate::small::matrices::ModalMatrices;
use crate::{Chamber, Coefficients, Truncation};

macro_rules! generated {
    ($($name:ident => $file:literal),* $(,)?) => {
        $(mod $name {
            include!(concat!(env!("OUT_DIR"), "/", $file));
        })*
    };
}

generated! {
    n1 => "modal_n1.rs",
    n2 => "modal_n2.rs",
    n3 => "modal_n3.rs",
    n8 => "modal_n8.rs",
    n33 => "modal_n33.rs",
}

macro_rules! check_module {
    ($m:ident) => {{
        use $m as g;
        let tr = Truncation::new(g::N).unwrap();
        assert_eq!(tr.fluid_modes(), g::M);
        let c = Coefficients::new(tr);
        for n in 1..=g::N {
            for m in 0..=g::M {
                assert_eq!(g::W[n - 1][m].to_bits(), c.w(n, m).to_bits(), "W({n},{m})");
                let e = fluttering_derive::w(n, m);
                let ge = g::w_exact(n, m).unwrap();
                assert_eq!(
                    (ge.num as i128, ge.den as i128, ge.pi_power),
                    (e.num(), e.den(), e.pi_power()),
                    "exact W({n},{m})"
                );
            }
        }
        assert!(g::w_exact(g::N + 1, 0).is_none() && g::w_exact(1, g::M + 1).is_none());
        for k in 0..=(g::N + g::M) {
            let e = fluttering_derive::h(k as i64);
            assert_eq!(
                (g::H_EXACT[k].num as i128, g::H_EXACT[k].den as i128),
                (e.num(), e.den())
            );
        }
        for (i, d) in g::FLUID_WEIGHTS.iter().enumerate() {
            assert_eq!(d.to_bits(), c.fluid_weights()[i].to_bits());
            let e = fluttering_derive::fluid_mode_weight(i + 1);
            let ge = g::FLUID_WEIGHTS_EXACT[i];
            assert_eq!(
                (ge.num as i128, ge.den as i128, ge.pi_power),
                (e.num(), e.den(), e.pi_power())
            );
        }
        let (sheet, uniform) = (
            fluttering_derive::sheet_mass(),
            fluttering_derive::uniform_flow_weight(),
        );
        assert_eq!(
            (
                g::SHEET_MASS_EXACT.num as i128,
                g::SHEET_MASS_EXACT.den as i128
            ),
            (sheet.num(), sheet.den())
        );
        assert_eq!(g::SHEET_MASS, sheet.to_f64());
        assert_eq!(
            (
                g::UNIFORM_FLOW_WEIGHT_EXACT.num as i128,
                g::UNIFORM_FLOW_WEIGHT_EXACT.den as i128
            ),
            (uniform.num(), uniform.den())
        );
        assert_eq!(g::UNIFORM_FLOW_WEIGHT, uniform.to_f64());
        for i in 0..g::N {
            assert_eq!(g::V[i].to_bits(), c.v()[i].to_bits());
            assert_eq!(g::C[i].to_bits(), c.c()[i].to_bits());
            assert_eq!(g::V_EXACT[i].num as i128, fluttering_derive::v(i + 1).num());
            assert_eq!(g::C_EXACT[i].num as i128, fluttering_derive::c(i + 1).num());
        }
        for (lambda, ly) in [(1e-3, 0.5), (0.1, 2.0), (100.0, 5.0)] {
            let mut t = [[0.0; g::N]; g::N];
            g::assemble_t(lambda, ly, &mut t);
            let runtime = ModalMatrices::new(tr, Chamber::new(lambda, ly).unwrap());
            let r = runtime.t();
            let scale = r.amax();
            for i in 0..g::N {
                for k in 0..g::N {
                    assert!((t[i][k] - r[(i, k)]).abs() <= 1e-14 * scale, "T[{i}][{k}]");
                }
            }
        }
    }};
}

#[test]
fn generated_constants_equal_run_time_values() {
    check_module!(n1);
    check_module!(n2);
    check_module!(n3);
    check_module!(n8);
    check_module!(n33);
}

#[test]
fn the_build_time_module_matches_its_truncation() {
    use crate::modal;
    let expected = std::env::var("FLUTTERING_N")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(8usize);
    assert_eq!(modal::N, expected);
    assert_eq!(modal::M, modal::N - 1);
}

/// The committed copy of the default truncation's constants is what the generator emits now
/// (the pattern of rust-analyzer's codegen check: a stale file is rewritten, and the test fails
/// so the new file gets committed).
#[test]
fn committed_generated_file_is_fresh() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/generated/modal_n8.rs");
    let fresh = fluttering_derive::Generator::new(8).generate().unwrap();
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        std::fs::write(&path, &fresh).unwrap();
        panic!(
            "{} was stale and has been regenerated: review and commit it \
             (it is rewritten by `cargo test -p fluttering-runtime committed_generated_file_is_fresh`)",
            path.display()
        );
    }
}
