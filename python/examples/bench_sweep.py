"""The 1000-lambda sweep called from Python against the plain NumPy/SciPy version (the fair
baseline of benches/baseline.py: T by one matrix product, BLAS on one thread), in one session.
Usage: `python bench_sweep.py` from the repository root (OPENBLAS_NUM_THREADS=1 is set here)."""

import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "benches"))

import numpy as np

import baseline  # noqa: E402
import fluttering  # noqa: E402


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


lam = np.logspace(-3, 3, 1000)
for n in (8, 64):
    ours = best(lambda: fluttering.sweep(lam=lam, n=n, ly=2.0), 20)
    theirs = best(lambda: baseline.sweep(n, 1000), 3)
    a = fluttering.sweep(lam=lam, n=n, ly=2.0)
    b = np.array([baseline.growth_rate(n, l, 2.0) for l in lam[::100]])
    agree = np.max(np.abs(a[::100] / b - 1))
    print(f"N = {n}: fluttering.sweep {ours * 1e3:.2f} ms, NumPy/SciPy {theirs * 1e3:.1f} ms, ratio {theirs / ours:.0f}x (agree to {agree:.1e})")
