"""The Python package against the CLI's JSON, array shapes and dtypes, exceptions, the GIL and
Ctrl-C. The CLI binary is the one cargo built (target/release/fluttering)."""

import json
import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import fluttering

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLI = os.path.join(ROOT, "target", "release", "fluttering")


def cli(*args):
    out = subprocess.run([CLI, *args, "--format", "json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def close(a, b):
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=0, atol=0)


def test_stability_matches_the_cli_key_for_key():
    py = fluttering.stability(lam=0.1, n=8, ly=2.0, about=2)
    js = cli("stability", "--about", "2", "--lambda", "0.1", "--n", "8", "--ly", "2")
    assert set(py) == set(js)
    assert py["sigma"] == js["sigma"] and py["class"] == js["class"]
    assert close(py["amplitudes"], js["amplitudes"])
    eig = np.array([complex(e["re"], e["im"]) for e in js["eigenvalues"]])
    assert py["eigenvalues"].dtype == np.complex128 and np.array_equal(py["eigenvalues"], eig)
    assert py["mu"].shape == (7,) and py["mu"].dtype == np.float64


def test_large_n_routes_agree_and_carry_their_certificate():
    # N = 1300: where the old dense route returned sigma = 0 without a word.
    py = fluttering.stability(lam=0.1, n=1300, about=2)
    swept = fluttering.sweep(lam=[0.1], n=1300)
    assert abs(py["sigma"] - 4.060711559090) < 1e-11 and abs(swept[0] - py["sigma"]) < 1e-10 * py["sigma"]
    assert py["residual"] < 1e-8 and py["negative_modes"] == py["negative_stiffness"] == 1


def test_extensions_through_the_bindings():
    py = fluttering.stability(lam=0.1, about=1, viscous_eps=1e-3, channel_resistance=2.0)
    js = cli("stability", "--about", "1", "--lambda", "0.1", "--viscous-eps", "1e-3", "--channel-resistance", "2")
    assert py["decay_rate"] == js["decay_rate"] and py["quality_factor"] == js["quality_factor"]
    assert np.iscomplexobj(py["amplitudes"])


def test_matrices_statics_dimensional_verify():
    m = fluttering.matrices(n=3, lam=0.1, exact=True)
    js = cli("matrices", "--n", "3", "--lambda", "0.1", "--exact")
    assert m["t"].shape == (3, 3) and close(m["t"], js["t"]) and close(m["w"], js["w"])
    frac, power = fluttering.exact_value(m["v_exact"][1])
    assert (frac.numerator, frac.denominator, power) == (4, 1, 4)  # V_22 = 4 pi^4
    s = fluttering.statics(delta=0.01, v0_ratio=0.5)
    js = cli("statics", "--delta", "0.01", "--v0-ratio", "0.5")
    assert set(s) == set(js) and s["p_ud"] == js["p_ud"]
    pet = dict(sheet_length=5.5e-3, chamber_length=5e-3, chamber_height=5e-3, chamber_width=5e-3,
               thickness=1e-4, youngs_modulus=1e9, poisson_ratio=0.3, sheet_density=1500, fluid_density=1000)
    d = fluttering.dimensional(**pet)
    assert d["sigma_si"] == cli("dimensional", *sum(([f"--{k.replace('_', '-')}", str(v)] for k, v in pet.items()), []))["sigma_si"]
    v = fluttering.verify(only="LIN-2")
    assert [c["id"] for c in v["claims_summary"]] == ["LIN-2"] and v["claims_summary"][0]["verdict"] == "holds"


def test_sweep_is_the_cli_sweep_and_keeps_shape():
    lam = np.logspace(-3, 3, 41)
    sigma = fluttering.sweep(lam=lam, n=8, ly=2.0)
    assert sigma.shape == (41,) and sigma.dtype == np.float64
    out = subprocess.run([CLI, "sweep", "stability", "--about", "2", "--lambda-min", "1e-3", "--lambda-max", "1e3", "--points", "41", "--format", "csv"],
                         capture_output=True, text=True, check=True).stdout.strip().splitlines()
    col = out[0].split(",").index("sigma")
    assert np.allclose(sigma, [float(r.split(",")[col]) for r in out[1:]], rtol=1e-12, atol=0)
    grid = fluttering.sweep(lam=lam.reshape(41, 1) * np.ones((1, 2)), n=4)
    assert grid.shape == (41, 2)
    omega = fluttering.sweep(lam=[0.1, 1.0], n=8, about=1)
    assert np.allclose(omega[0], fluttering.stability(lam=0.1, about=1)["omega"], rtol=1e-12)


def test_simulate_series_are_arrays_for_pandas():
    pd = pytest.importorskip("pandas")
    r = fluttering.simulate(lam=0.1, n=8)
    js = cli("simulate", "--lambda", "0.1", "--n", "8")
    for k in ("t_peak", "sigma_t_peak", "p_bar_peak", "midpoint_max", "steps"):
        assert r[k] == js[k], k
    s = r["series"]
    assert s["a"].shape == (len(s["t"]), 8) and s["t"][-1] == r["t_peak"]
    frame = pd.DataFrame({k: v for k, v in s.items() if v.ndim == 1})
    assert list(frame.columns)[:2] == ["t", "fx"] and len(frame) == len(s["t"])


def test_errors_are_python_exceptions_with_the_librarys_message():
    with pytest.raises(fluttering.InputError, match="lambda = -1 is out of range"):
        fluttering.stability(lam=-1.0)
    with pytest.raises(ValueError, match="channel_resistance"):
        fluttering.simulate(lam=0.1, channel_resistance=-2.0)
    with pytest.raises(fluttering.InputError, match="about"):
        fluttering.sweep(lam=[0.1], about=3)
    with pytest.raises(fluttering.InputError, match="lambda"):
        fluttering.sweep(lam=[0.1, -1.0])
    # A numerical failure is a RuntimeError: no peak within a bound that is too short.
    with pytest.raises(RuntimeError):
        fluttering.simulate(lam=0.1, v0=0.0)


def test_the_gil_is_released_two_threads_overlap():
    """Two long sweeps in two threads against one alone, best of three each: a call that held
    the GIL would make the pair take 2x; released, they overlap on two cores (measured 1.0x to
    1.8x on a loaded 2-core machine, hence the bound)."""
    lam = np.logspace(-3, 3, 12000)

    def one():
        fluttering.sweep(lam=lam, n=64)

    def best(f):
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            f()
            times.append(time.perf_counter() - t0)
        return min(times)

    def pair():
        threads = [threading.Thread(target=one) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    serial, both = best(one), best(pair)
    print(f"one sweep {serial:.3f} s, two in threads {both:.3f} s (serialized would be {2 * serial:.3f} s)")
    assert both < 1.85 * serial


def test_python_threads_run_during_a_call():
    """While one thread is inside a long call, a pure-Python thread keeps running: the GIL is
    released (held, the counter could advance only at the 50 ms signal checks)."""
    lam = np.logspace(-3, 3, 80000)
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    t0 = time.perf_counter()
    fluttering.sweep(lam=lam, n=64)
    during = time.perf_counter() - t0
    stop.set()
    t.join()
    rate = count[0] / during
    print(f"the Python thread counted {count[0]} in {during:.3f} s ({rate:.3g}/s)")
    assert during > 0.2 and count[0] > 100_000


def test_keyboard_interrupt_stops_a_long_call():
    lam = np.logspace(-3, 3, 200000)
    timer = threading.Timer(0.3, lambda: signal.raise_signal(signal.SIGINT))
    timer.start()
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        fluttering.sweep(lam=lam, n=64)
    assert time.perf_counter() - t0 < 2.0


def test_own_claim_with_the_guard():
    import math

    def formula(case):
        x = case["lam"] / case["ly"]
        return math.sqrt(3 * math.pi**6 * x / 8) * (1 - math.pi**2 * x / 16)

    def eigen(case):
        return fluttering.stability(lam=case["lam"], ly=case["ly"], n=2)["sigma"]

    r = fluttering.check_claim("PY-1", "next order of the fluid-dominated sigma", formula, eigen,
                               "eigen-solve of the N = 2 pencil", 1e-5, [dict(lam=2e-3, ly=2.0), dict(lam=5e-3, ly=5.0)])
    assert [c["verdict"] for c in r["claims"]] == ["holds", "holds"]
    assert r["caught"] == 2 and r["survived"] == []

    def cheat(case):  # the "numeric" side evaluates the same closed form: the guard catches it
        return fluttering.claimed("PY-2", formula(case))

    r = fluttering.check_claim("PY-2", "a check that cannot fail", formula, cheat, "the formula itself", 1e-5, [dict(lam=2e-3)])
    assert len(r["survived"]) == 1


def test_simulate_integrators_agree_and_bad_names_are_input_errors():
    """The implicit integrator against DOP853 at N = 32 (tests/integrators.rs measures 1.7e-8
    for t_p there) and the summary naming the method that ran."""
    e = fluttering.simulate(lam=0.1, n=32, integrator="dop853")
    i = fluttering.simulate(lam=0.1, n=32, integrator="gauss-legendre")
    assert (e["integrator"], i["integrator"]) == ("dop853", "gauss-legendre-8")
    assert abs(i["t_peak"] / e["t_peak"] - 1) < 5e-8
    assert i["steps"] * 5 < e["steps"]
    with pytest.raises(fluttering.InputError, match="integrator"):
        fluttering.simulate(lam=0.1, n=4, integrator="rk45")
