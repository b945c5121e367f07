"""Type stubs of the fluttering package (see the module docstring for the conventions)."""

from typing import Any, Callable, Dict, Iterable, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt
from fractions import Fraction

class InputError(ValueError):
    """A parameter out of its range; the message names the parameter (its CLI flag) and the range."""

class NumericalError(RuntimeError):
    """A numerical failure (no convergence, a singular matrix, an event never reached)."""

def claimed(id: str, value: float) -> float:
    """The guard's mutation point: ``value``, multiplied while the guard perturbs ``id``."""

def matrices(n: int = 8, lam: Optional[float] = None, ly: float = 2.0, fluid_modes: Optional[int] = None, exact: bool = False) -> Dict[str, Any]:
    """W, T (2-D arrays), V, C (diagonals) of eq. TVC-matrices; ``exact=True`` adds ``*_exact``."""

def exact_value(form: Dict[str, Any]) -> Tuple[Fraction, int]:
    """An exact form as (Fraction, power of pi)."""

def statics(*, delta: float = ..., v0: Optional[float] = ..., v0_ratio: Optional[float] = ..., n: int = ..., finite: bool = ...) -> Dict[str, Any]:
    """The static shape for a volume difference (eqs. asym-branch-static, sym-branch-static)."""

def stability(lam: float, about: int = 2, *, n: int = ..., fluid_modes: Optional[int] = ..., ly: float = ..., finite: bool = ..., modes: int = ..., delta: Optional[float] = ..., channel_inertance: float = ..., channel_resistance: float = ..., channel_loss: float = ..., viscous_eps: float = ..., viscous_span: Optional[float] = ...) -> Dict[str, Any]:
    """Linear stability about mode 2 (sigma, eq. growth-rate-2nd-app) or mode 1 (omega, eq. omega-1st-mode-N2)."""

def sweep(lam: npt.ArrayLike, n: int = 8, ly: float = 2.0, about: int = 2, fluid_modes: Optional[int] = None) -> npt.NDArray[np.float64]:
    """sigma (about = 2) or omega (about = 1) at every lambda of ``lam``, same shape."""

def simulate(lam: float, n: int = 8, ly: float = 2.0, delta: float = 0.01, v0: Optional[float] = None, v0_ratio: Optional[float] = None, until: Union[str, float] = "peak", finite: bool = False, model: str = "small", **kwargs: Any) -> Dict[str, Any]:
    """The dynamics of eq. eom-An to t_p: the summary's keys and ``series`` (arrays)."""

def dimensional(**kwargs: Any) -> Dict[str, Any]:
    """A physical chamber in SI units (sec. discussion), with the extensions' outputs."""

def convergence(**kwargs: Any) -> Dict[str, Any]:
    """The convergence study in N and M."""

def verify(only: Optional[str] = None, cases: Optional[str] = None) -> Dict[str, Any]:
    """The verdict table as dicts (the keys of ``fluttering verify --format json``)."""

def check_claim(id: str, statement: str, closed_form: Callable[[dict], float], numeric: Callable[[dict], float], route: str, rtol: float, cases: Iterable[dict], why: Optional[str] = None) -> Dict[str, Any]:
    """Your own closed form against an independent route, with the registry's rules and guard."""
