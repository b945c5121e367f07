//! A sheet shape in the chamber: the one check, for every finite-Δ solver, that it lies inside.

use super::statics::Elastica;
use crate::Error;

/// [`inside_the_chamber`] for a static elastica, sampled at 401 points of arclength.
pub(crate) fn elastica_inside(what: &'static str, base: &Elastica, ly: f64) -> Result<(), Error> {
    let points = (0..=400).map(|i| base.position(i as f64 / 400.0));
    inside_the_chamber(what, points, 1.0 - base.delta, ly, None)
}

/// A typed error ([`Error::LeftChamber`]) unless the sheet through `points` lies inside the
/// chamber: its excursion in $y$ less than $L_y$ (the periodic images of the boundary-integral
/// fluid must not touch it) and $0 \le x \le L_x$ between the walls (past an end angle of 90
/// degrees the sheet would cross them). The walls get a slack of $10^{-6}L_x$: the ends are held
/// at the walls only to the constraint solves' tolerance, and a sheet that close to a wall is at
/// it for either discretization. `t` is the time of a run, for the message.
pub(crate) fn inside_the_chamber(
    what: &'static str,
    points: impl IntoIterator<Item = (f64, f64)>,
    lx: f64,
    ly: f64,
    t: Option<f64>,
) -> Result<(), Error> {
    let (mut x_min, mut x_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut y_min, mut y_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut finite = true;
    for (x, y) in points {
        finite &= x.is_finite() && y.is_finite();
        x_min = x_min.min(x);
        x_max = x_max.max(x);
        y_min = y_min.min(y);
        y_max = y_max.max(y);
    }
    let span = y_max - y_min;
    let tol = 1e-6 * lx;
    if finite && span < ly && x_min >= -tol && x_max <= lx + tol {
        Ok(())
    } else {
        Err(Error::LeftChamber {
            what,
            t,
            span,
            ly,
            x_min,
            x_max,
            lx,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_a_sheet_through_the_wall_or_the_roof() {
        let arc = |h: f64| {
            (0..=100).map(move |i| {
                let s = i as f64 / 100.0;
                (0.99 * s, h * (std::f64::consts::PI * s).sin())
            })
        };
        assert!(inside_the_chamber("t", arc(0.1), 0.99, 2.0, None).is_ok());
        let e = inside_the_chamber("t", arc(2.5), 0.99, 2.0, Some(1.5)).unwrap_err();
        assert!(matches!(e, Error::LeftChamber { t: Some(t), .. } if t == 1.5));
        let through = [(0.0, 0.0), (1.0, 0.1), (0.99, 0.0)];
        assert!(inside_the_chamber("t", through, 0.99, 2.0, None).is_err());
    }
}
