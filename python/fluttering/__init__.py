"""fluttering: the paper "Fluttering induced flow in a closed chamber" as a library.

Every function runs the Rust core in-process, with the GIL released (threads and Dask or Ray
workers run in parallel) and Ctrl-C honoured. Names follow the command-line interface: keyword
arguments are its flags with ``-`` as ``_`` and ``lambda`` as ``lam``; results are dicts with
the keys of its JSON output (``fluttering <command> --format json``), with lists of numbers
turned into NumPy arrays. Bad input raises :class:`InputError` (a ``ValueError``) whose message
names the parameter and its range; a numerical failure raises :class:`NumericalError` (a
``RuntimeError``).

>>> import fluttering, numpy
>>> round(fluttering.stability(lam=0.1, n=8, ly=2.0, about=2)["sigma"], 4)
4.0608
>>> fluttering.sweep(lam=numpy.logspace(-3, 3, 5), n=8, ly=2.0).shape
(5,)

Thread safety: every function may be called from several threads at once; the only shared
state is the Ctrl-C flag (a KeyboardInterrupt in one call also stops a concurrent ``sweep`` or
``verify``).
"""

from __future__ import annotations

import json as _json
from typing import Any, Callable, Dict, Iterable, List, Optional

import numpy as _np

from . import _fluttering as _core
from ._fluttering import InputError, NumericalError, claimed

__all__ = [
    "InputError",
    "NumericalError",
    "claimed",
    "check_claim",
    "convergence",
    "dimensional",
    "matrices",
    "simulate",
    "stability",
    "statics",
    "sweep",
    "verify",
]

_RENAME = {"lam": "lambda"}


def _argv(command: str, kwargs: Dict[str, Any]) -> List[str]:
    """The CLI's argv for ``command`` and keyword arguments (None and False are left out)."""
    argv = [command]
    for key, value in kwargs.items():
        if value is None or value is False:
            continue
        flag = "--" + _RENAME.get(key, key).replace("_", "-")
        if value is True:
            argv.append(flag)
        else:
            argv += [flag, str(value)]
    return argv + ["--format", "json"]


def _json_of(command: str, kwargs: Dict[str, Any]) -> Dict[str, Any]:
    return _json.loads(_core.run(_argv(command, kwargs)))


def _arrays(d: Dict[str, Any], keys: Iterable[str]) -> Dict[str, Any]:
    for k in keys:
        if isinstance(d.get(k), list):
            d[k] = _np.asarray(d[k], dtype=float)
    return d


def matrices(n: int = 8, lam: Optional[float] = None, ly: float = 2.0, fluid_modes: Optional[int] = None, exact: bool = False) -> Dict[str, Any]:
    """W, T, V, C of eq. TVC-matrices for N sheet modes (``w``, ``t`` as 2-D arrays, ``v``, ``c``
    as the diagonals); with ``exact=True`` also their exact forms (``*_exact``: rationals times
    powers of pi, as ``{"num", "den", "pi_power"}``; see :func:`exact_value`)."""
    d = _json_of("matrices", dict(n=n, fluid_modes=fluid_modes, lam=lam, ly=ly, exact=exact))
    return _arrays(d, ["w", "t", "v", "c"])


def exact_value(form: Dict[str, Any]):
    """An exact form of :func:`matrices` as ``(fractions.Fraction, pi_power)``."""
    from fractions import Fraction

    return Fraction(int(form["num"]), int(form["den"])), int(form["pi_power"])


def statics(**kwargs: Any) -> Dict[str, Any]:
    """The static shape and pressure for a volume difference (``fluttering statics``):
    ``delta``, ``v0`` or ``v0_ratio``, ``n``; ``finite=True`` for the elastica."""
    return _arrays(_json_of("statics", kwargs), ["amplitudes", "shape"])


def stability(lam: float, about: int = 2, **kwargs: Any) -> Dict[str, Any]:
    """Linear stability about the second (``about=2``, growth rate ``sigma``) or first mode
    (``about=1``, frequency ``omega``), sec. early-time: every eigenvalue (``eigenvalues`` as a
    complex array of sigma = sqrt(-mu)), the principal eigenvector (``amplitudes``), its class
    and beta (eq. compressibility-N2). Keyword arguments: ``n``, ``fluid_modes``, ``ly``,
    ``finite``, ``modes``, ``delta``, and the extensions' ``channel_inertance``,
    ``channel_resistance``, ``channel_loss``, ``viscous_eps``, ``viscous_span``."""
    d = _json_of("stability", dict(about=about, lam=lam, **kwargs))
    if isinstance(d.get("eigenvalues"), list) and d["eigenvalues"] and isinstance(d["eigenvalues"][0], dict):
        d["eigenvalues"] = _np.array([complex(e["re"], e["im"]) for e in d["eigenvalues"]])
    if "amplitudes_imag" in d:
        d["amplitudes"] = _np.asarray(d["amplitudes"]) + 1j * _np.asarray(d.pop("amplitudes_imag"))
    return _arrays(d, ["mu", "amplitudes", "shape"])


def sweep(lam, n: int = 8, ly: float = 2.0, about: int = 2, fluid_modes: Optional[int] = None) -> _np.ndarray:
    """sigma (``about=2``, eq. growth-rate-2nd-app at N = 2) or omega (``about=1``) at every
    lambda of the array ``lam``, in one call at the Rust speed; returns a float64 array of the
    same shape."""
    lam = _np.asarray(lam, dtype=float)
    return _core.sweep(_np.ascontiguousarray(lam.ravel()), n, ly, about, fluid_modes).reshape(lam.shape)


def simulate(lam: float, n: int = 8, ly: float = 2.0, delta: float = 0.01, v0: Optional[float] = None, v0_ratio: Optional[float] = None, until="peak", finite: bool = False, model: str = "small", **kwargs: Any) -> Dict[str, Any]:
    """The moderate-time dynamics (eq. eom-An, sec. moderate-time) from the static shape at
    rest, to ``until`` (``"peak"``: t_p and the first maximum of y(1/2, t); ``"first-max"``; or
    a time). Returns the summary's keys (those of ``fluttering simulate --format json``) and
    ``series``: a dict of arrays ready for ``pandas.DataFrame`` (``t``, ``fx``, the energies,
    ``p_bar``, ``v_du``, ``y_mid``; ``a`` and ``da`` as 2-D arrays, one column per mode).
    Small-amplitude keywords: ``fluid_modes``, ``rtol``, ``sample_dt``, ``channel_*``,
    ``viscous_eps``, ``viscous_span``, ``integrator`` (``"auto"``, ``"dop853"``,
    ``"gauss-legendre"``; the summary's ``integrator`` names the one that ran). ``model="finite"``
    (or its alias ``finite=True``) runs the nonlinear model (keywords
    ``modes``, ``panels``, ``grid``, ``dt``) and returns its summary and, with
    ``series=True``, its series."""
    if model not in ("small", "finite"):
        raise InputError(f"model: {model!r} is not 'small' or 'finite'")
    if finite or model == "finite":
        series = kwargs.pop("series", False)
        args = dict(lam=lam, ly=ly, delta=delta, v0=v0, v0_ratio=v0_ratio, until=until, model="finite", **kwargs)
        d = _json_of("simulate", args)
        if series:
            argv = _argv("simulate", args)[:-2] + ["--format", "csv"]
            lines = _core.run(argv).strip().splitlines()
            header = lines[0].split(",")
            data = _np.array([[float(x) for x in line.split(",")] for line in lines[1:]]) if len(lines) > 1 else _np.zeros((0, len(header)))
            d["series"] = {h: data[:, i] for i, h in enumerate(header)}
        return d
    summary, series = _core.simulate(lam, n, ly, delta, v0, v0_ratio, str(until), **kwargs)
    d = _json.loads(summary)
    d.update({"model": "small-amplitude", "n": n, "lambda": lam, "ly": ly, "delta": delta})
    d["series"] = series
    return d


def dimensional(**kwargs: Any) -> Dict[str, Any]:
    """A physical chamber in SI units (sec. discussion): ``sheet_length``, ``chamber_length``,
    ``chamber_height``, ``chamber_width``, ``thickness``, ``youngs_modulus``,
    ``poisson_ratio``, ``sheet_density``, ``fluid_density``, and optionally ``viscosity`` (Stokes
    layers, eps, Re), a slit channel (``channel_length``, ``channel_gap``, ``channel_width``,
    ``channel_loss_coefficient``), ``ambient_pressure``, ``vapour_pressure``."""
    return _json_of("dimensional", kwargs)


def convergence(**kwargs: Any) -> Dict[str, Any]:
    """The convergence study in N and M (``fluttering convergence``)."""
    return _json_of("convergence", kwargs)


def verify(only: Optional[str] = None, cases: Optional[str] = None) -> Dict[str, Any]:
    """The verdict table (``fluttering verify --format json``): ``claims`` (every check as a dict
    with its route, rule and verdict), ``claims_summary`` (one per claim), ``diagnostics``,
    ``beyond_the_paper``, ``errors``. ``only`` selects claims by id prefix (``"LIN-2"``);
    ``cases`` is the path of a TOML cases file."""
    return _json_of("verify", dict(only=only, cases=cases))


def check_claim(id: str, statement: str, closed_form: Callable[[dict], float], numeric: Callable[[dict], float], route: str, rtol: float, cases: Iterable[dict], why: Optional[str] = None) -> Dict[str, Any]:
    """Check a closed form of your own the way the registry checks the paper's: at every case
    (a dict of ``lam``, ``ly``, ``delta``, ``v0_ratio``, ``n``, ``fluid_modes``), ``closed_form``
    against ``numeric`` (the independent route, named by ``route``) under the relative
    tolerance ``rtol``; then the mutation guard multiplies the closed form beyond the rule and
    requires every verdict to change. Returns ``claims`` (the checks), ``caught`` (mutations that
    changed the verdict) and ``survived`` (checks that did not: a numeric side that reuses the
    closed form through :func:`claimed` is caught this way)."""
    return _json.loads(_core.check_claim(id, statement, closed_form, numeric, route, rtol, [dict(c) for c in cases], why))
