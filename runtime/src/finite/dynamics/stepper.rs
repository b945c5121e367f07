//! One RK4 step, the quintic Hermite interpolant of a step and event location on it.

use crate::run::{self, Sample};
use crate::Error;
use nalgebra::DVector;

use super::model::{Evaluation, Model};

/// One step's end: state and its evaluation.
#[derive(Clone, Debug)]
pub(super) struct Point {
    pub(super) t: f64,
    pub(super) q: DVector<f64>,
    pub(super) qd: DVector<f64>,
    pub(super) ev: Evaluation,
}

/// The quintic Hermite interpolant of $q$ (and its derivative) between `a` and `b` at `t`.
pub(super) fn hermite(a: &Point, b: &Point, t: f64) -> (DVector<f64>, DVector<f64>) {
    let h = b.t - a.t;
    let s = (t - a.t) / h;
    let (s2, s3, s4, s5) = (s * s, s * s * s, s.powi(4), s.powi(5));
    // Basis for values, first and second derivatives at both ends (and their s-derivatives).
    let h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
    let h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
    let h2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
    let h3 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
    let h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
    let h5 = 0.5 * s3 - s4 + 0.5 * s5;
    let d0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
    let d1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
    let d2 = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4;
    let d3 = 30.0 * s2 - 60.0 * s3 + 30.0 * s4;
    let d4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
    let d5 = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
    let q = &a.q * h0
        + &a.qd * (h * h1)
        + &a.ev.qdd * (h * h * h2)
        + &b.q * h3
        + &b.qd * (h * h4)
        + &b.ev.qdd * (h * h * h5);
    let qd = (&a.q * d0 + &b.q * d3) / h
        + &a.qd * d1
        + &a.ev.qdd * (h * d2)
        + &b.qd * d4
        + &b.ev.qdd * (h * d5);
    (q, qd)
}

/// The root of `f(q, qd)` on the interpolant of the step `a` to `b`.
pub(super) fn locate(
    a: &Point,
    b: &Point,
    f: impl Fn(&DVector<f64>, &DVector<f64>) -> f64,
) -> Result<f64, Error> {
    let g = |t: f64| {
        let (q, qd) = hermite(a, b, t);
        f(&q, &qd)
    };
    run::locate(a.t, b.t, g)
}

pub(super) fn sample(p: &Point) -> Sample {
    Sample {
        t: p.t,
        a: p.q.iter().copied().collect(),
        da: p.qd.iter().copied().collect(),
        fx: p.ev.multipliers[0],
        energies: p.ev.energies,
        p_bar: p.ev.p_bar,
        v_du: p.ev.v_du,
        y_mid: p.ev.y_mid,
    }
}

/// One RK4 step of size `dt` from `p`.
pub(super) fn rk4(
    model: &Model,
    p: &Point,
    dt: f64,
) -> Result<(DVector<f64>, DVector<f64>), Error> {
    let (q, qd, a1) = (&p.q, &p.qd, &p.ev.qdd);
    let stage = |dq: &DVector<f64>, dv: &DVector<f64>, f: f64| {
        model.evaluate(&(q + dq * f), &(qd + dv * f)).map(|e| e.qdd)
    };
    let (k1q, k1v) = (qd.clone(), a1.clone());
    let k2v = stage(&k1q, &k1v, dt / 2.0)?;
    let k2q = qd + &k1v * (dt / 2.0);
    let k3v = stage(&k2q, &k2v, dt / 2.0)?;
    let k3q = qd + &k2v * (dt / 2.0);
    let k4v = stage(&k3q, &k3v, dt)?;
    let k4q = qd + &k3v * dt;
    let q1 = q + (k1q + &k2q * 2.0 + &k3q * 2.0 + k4q) * (dt / 6.0);
    let v1 = qd + (k1v + &k2v * 2.0 + &k3v * 2.0 + k4v) * (dt / 6.0);
    Ok((q1, v1))
}

#[cfg(test)]
mod tests {
    use crate::finite::dynamics::*;

    use nalgebra::DVector;

    use super::super::testing::*;
    use super::*;

    #[test]
    fn the_event_interpolant_is_exact_for_quintics() {
        // q(t) = t^5 - 2 t^3 + t on [0.3, 0.7], both components.
        let f = |t: f64| t.powi(5) - 2.0 * t.powi(3) + t;
        let df = |t: f64| 5.0 * t.powi(4) - 6.0 * t * t + 1.0;
        let ddf = |t: f64| 20.0 * t.powi(3) - 12.0 * t;
        let m = model(0.01, 1.0, Resolution::COARSE);
        let q0 = asymmetric_state(&m, 0.01, 0.5);
        let ev = m.evaluate(&q0, &DVector::zeros(8)).unwrap();
        let at = |t: f64| Point {
            t,
            q: DVector::from_element(2, f(t)),
            qd: DVector::from_element(2, df(t)),
            ev: Evaluation {
                qdd: DVector::from_element(2, ddf(t)),
                ..ev.clone()
            },
        };
        let (a, b) = (at(0.3), at(0.7));
        for t in [0.3, 0.41, 0.5, 0.66, 0.7] {
            let (q, qd) = hermite(&a, &b, t);
            assert!(
                (q[0] - f(t)).abs() < 1e-14 && (qd[1] - df(t)).abs() < 1e-13,
                "t = {t}"
            );
        }
    }
}
