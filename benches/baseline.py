"""The plain NumPy/SciPy version of the benchmarked tasks, as a researcher would write it.

Run by `cargo bench --bench model` (which prints both sides and the ratio), or alone:
    python3 benches/baseline.py            # prints one JSON object of timings in seconds
Tasks (same as benches/model.rs):
  sweep8   sigma about the second mode for 1000 log-spaced lambdas in [1e-3, 1e3], N = 8, L_y = 2
  sweep64  the same at N = 64
  sims     200 simulations to t_p at N = 2 (rtol 1e-10, events), lambdas log-spaced in [1e-3, 1e3]
  big      the whole stability solve about the second mode at N = 512 (null_space, every
           eigenpair of the projected pencil, the eigenvector's volume), BLAS on one thread
"""
import json
import os
import time

# BLAS on one thread, as the Rust side uses one core per task (set before numpy loads BLAS).
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

PI = np.pi


def w_matrix(n, m):
    nn = np.arange(1, n + 1)[:, None].astype(float)
    mm = np.arange(0, m + 1)[None, :].astype(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = nn / PI * (1 - (-1.0) ** (nn + mm)) / (nn**2 - mm**2)
    w[nn == mm] = 0.0
    return w


def mass_matrix(n, lam, ly):
    """T = I/4 + W diag(coef) W^T: one matrix product, as a NumPy user writes it."""
    m = n - 1
    w = w_matrix(n, m)
    k = np.arange(1, m + 1)
    coef = np.concatenate(([ly / 2], 2 / (PI * k) * np.tanh(PI * k * ly / 2))) / lam
    return 0.25 * np.eye(n) + (w * coef) @ w.T


def growth_rate(n, lam, ly):
    nn = np.arange(1, n + 1)
    k = PI**4 / 4 * nn**4 - 4 * PI**2 * PI**2 / 4 * nn**2
    t = mass_matrix(n, lam, ly)
    keep = nn != 2  # the constraint C A0 . A_bar = 0 removes mode 2
    kr = np.diag(k[keep])
    tr = t[np.ix_(keep, keep)]
    mu = eigh(kr, tr, eigvals_only=True)
    return np.sqrt(-mu[0])


def sweep(n, points=1000):
    lams = np.logspace(-3, 3, points)
    return [growth_rate(n, lam, 2.0) for lam in lams]


def simulate(lam, ly=2.0, delta=0.01, ratio=0.01):
    n = 2
    t = mass_matrix(n, lam, ly)
    v = PI**4 / 4 * np.array([1.0, 16.0])
    c = PI**2 / 4 * np.array([1.0, 4.0])
    tinv = np.linalg.inv(t)
    vcr = 2 * (3 + PI**2) / (PI * np.sqrt(3 * (15 + 2 * PI**2))) * np.sqrt(delta)
    v0 = ratio * vcr
    a1 = 32 * v0 / (3 * PI + PI**3)
    a2 = np.sqrt(delta / PI**2 - a1**2 / 4)
    y0 = np.array([a1, a2, 0.0, 0.0])

    def rhs(_, y):
        a, ad = y[:2], y[2:]
        u = tinv @ (v * a)
        w = tinv @ (c * a)
        f = ((c * a) @ u - ad @ (c * ad)) / ((c * a) @ w)
        return np.concatenate([ad, -(u - f * w)])

    e0 = v @ y0[:2] ** 2
    thr = (e0 + PI**2 * delta) / 2

    def peak(_, y):
        a, ad = y[:2], y[2:]
        if v @ a**2 >= thr:
            return -1.0
        return 2 * (v * a) @ ad

    peak.terminal = True
    peak.direction = 1
    sigma = growth_rate(2, lam, ly)
    sol = solve_ivp(rhs, (0, 40 / sigma), y0, method="DOP853", rtol=1e-10, atol=1e-12, events=peak)
    return sol.t_events[0][0]


def sims(count=200):
    return [simulate(lam) for lam in np.logspace(-3, 3, count)]


def full_stability(n, lam, ly, delta=0.01):
    """The whole linear stability about the second mode as a researcher writes it with SciPy:
    the constraint's tangent space by null_space, every eigenpair of the projected pencil by
    eigh, the growth rate, the eigenvector and its volume and mean pressure (beta)."""
    from scipy.linalg import null_space

    nn = np.arange(1, n + 1)
    v = PI**4 / 4 * nn**4
    c = PI**2 / 4 * nn**2
    a0 = np.zeros(n)
    a0[1] = delta**0.5 / PI
    kdiag = v - 4 * PI**2 * c
    z = null_space((c * a0)[None, :])
    t = mass_matrix(n, lam, ly)
    mu, y = eigh(z.T @ (kdiag[:, None] * z), z.T @ t @ z)
    x = z @ y[:, 0]
    sigma = np.sqrt(-mu[0])
    volume = 2 * np.sum(x * (1 - (-1.0) ** nn) / (PI * nn))
    return sigma, volume


def big():
    return full_stability(512, 0.1, 2.0)


def kernel_lu(n=64, lx=0.99, ly=2.0, terms=12):
    """The nonlinear model's hot part in vectorized NumPy: the walled, y-periodic Green's
    function and its gradient for every node pair (direct and image), then an LU of the
    matrix. Same formulas as finite/fluid.rs; nodes on a flat sheet (the cost does not depend
    on the shape)."""
    import scipy.linalg
    p = 2.0 * lx
    t = np.arange(1, n) * np.pi / n
    x = lx * (1.0 - np.cos(t)) / 2.0
    y = 0.01 * np.sin(2.0 * np.pi * x / lx)
    k = 2.0 * np.pi * np.arange(1, terms + 1) / p
    c = 1.0 / (k * np.expm1(k * ly))

    def green(rx, ry):
        ry = ry - ly * np.round(ry / ly)
        a, b = np.pi * rx / p, np.pi * ry / p
        d = np.sinh(b) ** 2 + np.sin(a) ** 2
        d = np.where(d == 0.0, 1.0, d)
        g = np.log(4.0 * d) / (4.0 * np.pi) - ry ** 2 / (2.0 * p * ly) - ly / (12.0 * p)
        gx = np.sin(2 * a) / (4 * p * d)
        gy = np.sinh(2 * b) / (4 * p * d) - ry / (p * ly)
        kx = np.multiply.outer(rx, k)
        ky = np.multiply.outer(ry, k)
        g = g - 2.0 / p * np.sum(c * np.cos(kx) * np.cosh(ky), axis=-1)
        gx = gx + 2.0 / p * np.sum(c * k * np.sin(kx) * np.cosh(ky), axis=-1)
        gy = gy - 2.0 / p * np.sum(c * k * np.cos(kx) * np.sinh(ky), axis=-1)
        return g, gx, gy

    def assemble():
        rxd = x[:, None] - x[None, :]
        rxi = x[:, None] + x[None, :]
        ry = y[:, None] - y[None, :]
        gd, gdx, gdy = green(rxd, ry)
        gi, gix, giy = green(rxi, ry)
        np.fill_diagonal(gd, 0.0)
        a = np.pi / n * (gd - gi) + np.eye(n - 1)
        return scipy.linalg.lu_factor(a), gdx - gix, gdx + gix, gdy - giy

    return assemble


def timed(f, repeat):
    best = []
    for _ in range(repeat):
        s = time.perf_counter()
        f()
        best.append(time.perf_counter() - s)
    return sorted(best)[len(best) // 2]


if __name__ == "__main__":
    out = {
        "sweep8": timed(lambda: sweep(8), 3),
        "sweep64": timed(lambda: sweep(64), 1),
        "sims": timed(sims, 1),
        "big": timed(big, 3),
        "kernel_lu": timed(kernel_lu(), 51),
        "check": {"sigma8_lambda1": float(growth_rate(8, 1.0, 2.0)), "tp_lambda100": float(simulate(100.0))},
    }
    print(json.dumps(out))
