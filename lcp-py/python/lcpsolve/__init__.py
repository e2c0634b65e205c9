"""lcpsolve: the linear complementarity problem LCP(q, M) from Python.

Find z >= 0 with w = M z + q >= 0 and z . w = 0. The solvers are the Rust
crate ``lcp`` (Lemke, Dantzig, block principal pivoting, a Clarabel QP,
enumeration, and the ``auto`` choice among them), called through a native
extension; the GIL is released while a problem is solved.

>>> import numpy as np, lcpsolve
>>> r = lcpsolve.solve_lcp(np.array([[2.0, 1.0], [1.0, 2.0]]), np.array([-5.0, -6.0]))
>>> r.status is lcpsolve.Status.SOLVED, r.z.round(6).tolist()
(True, [1.333333, 2.333333])
"""

from __future__ import annotations

import enum
import operator
import os
from dataclasses import dataclass, field
from typing import List, Optional, Tuple, Union

import numpy as np

from . import _lcpsolve
from ._lcpsolve import LcpError, __version__

__all__ = [
    "solve_lcp",
    "solve_mlcp",
    "solve_boxed",
    "MlcpResult",
    "read_siconos",
    "write_siconos",
    "methods",
    "Status",
    "LcpResult",
    "Attempt",
    "LcpError",
    "__version__",
]


class Status(str, enum.Enum):
    """What a solve achieved; the values are the Rust crate's status names
    (``lcp::LcpStatus::as_str``). Only ``SOLVED`` means that
    ``residual <= tolerance``."""

    SOLVED = "solved"
    """z solves the problem to the tolerance."""
    RAY_TERMINATION = "ray_termination"
    """The method found no solution (Lemke's secondary ray: for
    copositive-plus M a proof that none exists; Dantzig stalled on a PSD M)."""
    INFEASIBLE = "infeasible"
    """The problem was proven infeasible."""
    MAX_PIVOTS = "max_pivots"
    """The pivot (or iteration) limit was reached."""
    OUTSIDE_CLASS = "outside_class"
    """M is outside the class the method handles."""
    INACCURATE = "inaccurate"
    """The method ended, but its answer misses the residual bar."""
    NUMERICAL_FAILURE = "numerical_failure"
    """A pivot or factorisation broke down in floating point."""

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class Attempt:
    """One method tried by ``solve_lcp`` (``auto`` may try several)."""

    method: str
    status: Status
    residual: float
    pivots: int
    seconds: float


@dataclass(frozen=True)
class LcpResult:
    """The answer of :func:`solve_lcp`.

    ``z`` and ``w = M z + q`` (``w`` computed in about twice the working
    precision) are float64 arrays, also when not solved (the best
    candidate). ``residual`` is ``||min(z, w)||_inf / ||q||_inf`` on the
    original data (for q = 0 relative to ``||M||_inf ||z||_inf``);
    ``method`` is the method that produced z, ``pivots`` its pivot count,
    ``seconds`` the whole solve, ``attempts`` every method tried."""

    z: np.ndarray
    w: np.ndarray
    status: Status
    residual: float
    pivots: int
    method: str
    seconds: float
    attempts: List[Attempt] = field(default_factory=list)

    @property
    def solved(self) -> bool:
        """Whether ``status`` is ``Status.SOLVED``."""
        return self.status is Status.SOLVED


def methods() -> List[str]:
    """The method names :func:`solve_lcp` accepts:
    ``['auto', 'lemke', 'dantzig', 'bpp', 'qp', 'enumerate', 'pgs']``."""
    return list(_lcpsolve.method_names())


def _is_sparse(a) -> bool:
    # scipy.sparse matrices and arrays, without importing scipy when the
    # caller does not use it.
    module = type(a).__module__ or ""
    return module.startswith("scipy.sparse") and hasattr(a, "tocsc")


def _number(x, name: str) -> float:
    """A real number (not a str, bytes or bool, which float() would take)."""
    if isinstance(x, (str, bytes, bool, np.bool_)):
        raise LcpError(f"{name} must be a number, got {x!r}")
    try:
        return float(x)
    except (TypeError, ValueError):
        raise LcpError(f"{name} must be a number, got {x!r}") from None


def _real_array(a, name: str) -> np.ndarray:
    # np.asarray drops a mask and reads the hidden values.
    if isinstance(a, np.ma.MaskedArray):
        if np.ma.is_masked(a):
            raise LcpError(f"{name} has masked entries: fill them (np.ma.filled) first")
        a = a.data
    try:
        arr = np.asarray(a)
    except Exception as e:  # ragged lists and the like
        raise LcpError(f"{name} is not an array of numbers: {e}") from None
    if arr.dtype.kind not in "biuf":
        raise LcpError(
            f"{name} must hold real numbers, its dtype is {arr.dtype}"
        )
    return arr.astype(np.float64, copy=False)


def _matrix(m, name: str = "M") -> np.ndarray:
    if _is_sparse(m):
        if m.ndim != 2:
            raise LcpError(f"{name} must be 2-D, it has shape {m.shape}")
        csc = m.tocsc()
        if csc.dtype.kind not in "biuf":
            raise LcpError(
                f"{name} must hold real numbers, its dtype is {csc.dtype}"
            )
        return _lcpsolve.densify_csc(
            (int(csc.shape[0]), int(csc.shape[1])),
            np.asarray(csc.indptr, dtype=np.int64),
            np.asarray(csc.indices, dtype=np.int64),
            np.asarray(csc.data, dtype=np.float64),
        )
    arr = _real_array(m, name)
    if arr.ndim != 2:
        raise LcpError(f"{name} must be a 2-D array, it has shape {arr.shape}")
    return arr


def _vector(q, name: str = "q") -> np.ndarray:
    if _is_sparse(q):
        raise LcpError(f"{name} must be a dense 1-D array, not a sparse matrix")
    arr = _real_array(q, name)
    if arr.ndim != 1:
        raise LcpError(f"{name} must be a 1-D array, it has shape {arr.shape}")
    return arr


def solve_lcp(
    M,
    q,
    method: str = "auto",
    tolerance: float = 1e-12,
    max_pivots: Optional[int] = None,
    equilibrate: bool = True,
    warm_start=None,
    relaxation: float = 1.0,
) -> LcpResult:
    """Solve LCP(q, M): z >= 0, w = M z + q >= 0, z . w = 0.

    ``M``: a square 2-D array-like of real numbers (any numeric dtype and
    memory order; converted to float64) or a scipy sparse matrix or array
    (CSR, CSC, COO, ...; densified). ``q``: a 1-D array-like of the same
    length. ``method``: one of :func:`methods`; ``"pgs"`` is projected
    Gauss-Seidel / SOR, the fast approximate end (not one of ``auto``'s
    methods: it proves nothing), with its sweep limit in ``max_pivots``
    (default 10 000), its ``relaxation`` omega in (0, 2) and no warm start.
    ``tolerance``: the bar ``residual <= tolerance`` for
    ``Status.SOLVED``, in (0, 1). ``max_pivots``: the pivot limit of Lemke
    and Dantzig (default ``50 n + 1000``). ``equilibrate``: solve the
    problem scaled by powers of 2 and certify on both (the Rust
    ``SolveOptions::equilibrate``). ``warm_start``: n booleans, the
    expected ``z_i > 0`` (e.g. of the previous solve of a nearby problem),
    used by block pivoting (``bpp`` and ``auto``); a wrong guess costs
    iterations, not the answer.

    An algorithm that runs and fails is a status, not an exception; bad
    input (shapes, NaN or infinite entries, unknown method, tolerance out of
    range) raises :class:`LcpError`, a ``ValueError``.
    """
    m = _matrix(M)
    qv = _vector(q)
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    tol = _number(tolerance, "tolerance")
    pivots: Optional[int] = None
    if max_pivots is not None:
        if isinstance(max_pivots, bool):
            raise LcpError("max_pivots must be a positive integer, got a bool")
        try:
            pivots = operator.index(max_pivots)
        except TypeError:
            raise LcpError(
                f"max_pivots must be a positive integer, got {max_pivots!r}"
            ) from None
        if pivots <= 0:
            raise LcpError(f"max_pivots must be a positive integer, got {pivots}")
        if pivots > 2**63 - 1:
            raise LcpError(f"max_pivots must be at most 2**63 - 1, got {pivots}")
    if not isinstance(equilibrate, bool):
        raise LcpError(f"equilibrate must be a bool, got {equilibrate!r}")
    start: Optional[List[bool]] = None
    if warm_start is not None:
        ws = np.asarray(warm_start)
        if ws.ndim != 1 or ws.dtype != np.bool_:
            raise LcpError(
                f"warm_start must be a 1-D sequence of bool, got {ws.dtype} of shape {ws.shape}"
            )
        start = [bool(v) for v in ws]
    omega = _number(relaxation, "relaxation")
    d = _lcpsolve.solve(m, qv, method, tol, pivots, equilibrate, start, omega)
    return LcpResult(
        z=d["z"],
        w=d["w"],
        status=Status(d["status"]),
        residual=d["residual"],
        pivots=d["pivots"],
        method=d["method"],
        seconds=d["seconds"],
        attempts=[
            Attempt(
                method=a["method"],
                status=Status(a["status"]),
                residual=a["residual"],
                pivots=a["pivots"],
                seconds=a["seconds"],
            )
            for a in d["attempts"]
        ],
    )


PathLike = Union[str, "os.PathLike[str]"]


def read_siconos(path: PathLike) -> Tuple[np.ndarray, np.ndarray]:
    """Read a Siconos LCP file (dense or sparse-block storage) as
    ``(M, q)``, float64 arrays. A malformed file raises :class:`LcpError`
    naming the line; a missing one ``FileNotFoundError``."""
    return _lcpsolve.read_siconos(os.fspath(path))


def write_siconos(path: PathLike, M, q) -> None:
    """Write LCP(q, M) as a dense Siconos file (values round-trip exactly).
    ``M`` and ``q`` as for :func:`solve_lcp`."""
    _lcpsolve.write_siconos(os.fspath(path), _matrix(M), _vector(q))


@dataclass(frozen=True)
class MlcpResult:
    """The answer of :func:`solve_mlcp`: the free ``u``, the complementary
    ``v`` and ``w = D u + B v + b`` (float64 arrays, also when not solved),
    ``residual`` and ``residual_row_relative`` (``MlcpResidual`` of the
    Rust crate: the equality and complementarity errors relative to the
    data), ``method`` (``schur`` or ``pivot``), ``pivots``, ``seconds``."""

    u: np.ndarray
    v: np.ndarray
    w: np.ndarray
    status: Status
    residual: float
    residual_row_relative: float
    pivots: int
    method: str
    seconds: float

    @property
    def solved(self) -> bool:
        """Whether ``status`` is ``Status.SOLVED``."""
        return self.status is Status.SOLVED


def _tolerance(tolerance) -> float:
    return _number(tolerance, "tolerance")


def _block(a, name: str, rows: int, cols: int) -> np.ndarray:
    """A 2-D block; ``None`` or an empty array-like for an empty block."""
    if a is None:
        return np.zeros((rows, cols))
    # scipy sparse blocks as solve_lcp's M (they read "dtype object").
    arr = _matrix(a, name) if _is_sparse(a) else _real_array(a, name)
    if arr.size == 0 and rows * cols == 0:
        return np.zeros((rows, cols))
    if arr.ndim != 2:
        raise LcpError(f"{name} must be a 2-D array, it has shape {arr.shape}")
    return arr


def solve_mlcp(
    A, C, D, B, a, b, method: str = "auto", tolerance: float = 1e-12
) -> MlcpResult:
    """Solve the mixed LCP (Siconos' form): free ``u`` (n) and ``v >= 0``
    (m) with ``A u + C v + a = 0``, ``w = D u + B v + b >= 0``,
    ``v . w = 0``. ``A`` n x n (may be singular, e.g. zero), ``C`` n x m,
    ``D`` m x n, ``B`` m x m, ``a`` (n), ``b`` (m); the blocks of an empty
    side (n = 0 or m = 0) may be ``None``. ``method``: ``auto``, ``schur``
    (A invertible) or ``pivot`` (A singular). Bad input raises
    :class:`LcpError`."""
    av, bv = _vector(a, "a"), _vector(b, "b")
    n, m = len(av), len(bv)
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    d = _lcpsolve.solve_mlcp(
        _block(A, "A", n, n),
        _block(C, "C", n, m),
        _block(D, "D", m, n),
        _block(B, "B", m, m),
        av,
        bv,
        method,
        _tolerance(tolerance),
    )
    return MlcpResult(
        u=d["u"],
        v=d["v"],
        w=d["w"],
        status=Status(d["status"]),
        residual=d["residual"],
        residual_row_relative=d["residual_row_relative"],
        pivots=d["pivots"],
        method=d["method"],
        seconds=d["seconds"],
    )


def solve_boxed(
    M, q, lo, hi, method: str = "auto", tolerance: float = 1e-12
) -> LcpResult:
    """Solve the boxed LCP: ``lo <= z <= hi``, ``w = M z + q`` with
    ``w >= 0`` where ``z = lo``, ``w <= 0`` where ``z = hi``, ``w = 0``
    between. Bounds may be ``-inf``/``inf`` and equal; ``lo > hi`` or NaN
    raises :class:`LcpError`. ``method``: ``auto``, ``bpp``, ``mlcp`` or
    ``pgs``. ``residual`` is the box's natural-map error relative to the
    data (``BoxedResidual`` of the Rust crate)."""
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    d = _lcpsolve.solve_boxed(
        _matrix(M),
        _vector(q),
        _vector(lo, "lo"),
        _vector(hi, "hi"),
        method,
        _tolerance(tolerance),
    )
    return LcpResult(
        z=d["z"],
        w=d["w"],
        status=Status(d["status"]),
        residual=d["residual"],
        pivots=d["pivots"],
        method=d["method"],
        seconds=d["seconds"],
    )
