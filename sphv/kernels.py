"""Smoothing kernels W(r, h) in 1D, 2D and 3D (registry kind ``kernel``).

Each kernel is a pure numba function of q = r/h, DualSPHysics-style: ``kernel_w(kid, dim, q)`` gives
the dimensionless shape w(q) and ``kernel_fac(kid, dim, q)`` gives (dw/dq)/q, so that

    W(r, h)      = sigma_d / h^d       * w(q)
    grad_i W_ij  = sigma_d / h^(d + 2) * fac(q) * x_ij          (x_ij = x_i - x_j; no square root)

``kid`` selects the kernel inside jitted loops.  For sphv's own kernels it is an integer and one
branch chain serves them all (numba caches the loops across runs; a function-valued argument would
not cache).  ``kernel_w`` and ``kernel_fac`` are generic functions overloaded on the type of
``kid``, so a package adds a kernel without editing this file: :func:`new_kernel` takes its two
jitted shape functions and gives it a named-tuple ``kid`` of its own type, and every sweep then
compiles (and caches) a version for it.  The Python-side :class:`Kernel` objects are what the
registry hands out; they carry the support radius (in units of h) and the normalisations sigma_d.

Conventions: cubic spline (M4) and both Wendland kernels have support 2h; the quintic spline (M6) 3h.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, types
from numba.extending import overload

from .registry import register
from .jit import INLINE

CUBIC, QUINTIC, WENDLAND2, WENDLAND4 = 0, 1, 2, 3


@njit(cache=True, inline=INLINE)
def _p4(a):
    """a^4 as (a^2)^2: the same bits as numba's integer power, without its loop."""
    a2 = a * a
    return a2 * a2


@njit(cache=True, inline=INLINE)
def _p5(a):
    return a * _p4(a)


@njit(cache=True, inline=INLINE)
def _p6(a):
    return (a * a) * _p4(a)


@njit(cache=True, inline=INLINE)
def _quintic_w(q):
    """The quintic spline's w(q) without a branch on q: every piece is computed and the one that applies is
    selected (on the ranges 1-2, 2-3 and beyond the support the truncated powers max(2 - q, 0)^5 and
    max(3 - q, 0)^5 are exactly the pieces' terms or +0.0, so each value has the bits of the piecewise
    form).  A neighbour's q is random from pair to pair, so the three-way branch was mispredicted about
    every other pair: 19 % of a normal sweep over the preview drop's lists (issue 14)."""
    q2 = q * q
    inner = 66.0 - 60.0 * q2 + 30.0 * q2 * q2 - 10.0 * q2 * q2 * q
    outer = _p5(max(3.0 - q, 0.0)) - 6.0 * _p5(max(2.0 - q, 0.0))
    return inner if q < 1.0 else outer


@njit(cache=True, inline=INLINE)
def _quintic_fac(q):
    """The quintic's (dw/dq)/q, selected as :func:`_quintic_w`: the outer piece divides by max(q, 1), which
    is q wherever it is selected (q = 0 divides by nothing), and is written as 5 (6 b^4 - a^4) / q, the
    same bits as -5 (a^4 - 6 b^4) / q, so that beyond the support it is +0.0, not -0.0."""
    q2 = q * q
    inner = -120.0 + 120.0 * q2 - 50.0 * q2 * q
    outer = 5.0 * (6.0 * _p4(max(2.0 - q, 0.0)) - _p4(max(3.0 - q, 0.0))) / max(q, 1.0)   # +0.0 beyond the support
    return inner if q < 1.0 else outer


@njit(cache=True, inline=INLINE)
def _builtin_w(kid, dim, q):
    """Dimensionless kernel shape w(q); zero outside the support."""
    if kid == CUBIC:
        if q < 1.0:
            return 1.0 - 1.5 * q * q + 0.75 * q * q * q
        if q < 2.0:
            t = 2.0 - q
            return 0.25 * t * t * t
        return 0.0
    if kid == QUINTIC:
        return _quintic_w(q)
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    if kid == WENDLAND2:
        if dim == 1:
            return t * t * t * (1.0 + 1.5 * q)
        return _p4(t) * (1.0 + 2.0 * q)
    # WENDLAND4
    if dim == 1:
        return _p5(t) * (1.0 + 2.5 * q + 2.0 * q * q)
    return _p6(t) * (1.0 + 3.0 * q + 35.0 / 12.0 * q * q)


@njit(cache=True, inline=INLINE)
def _builtin_fac(kid, dim, q):
    """(dw/dq)/q, finite at q = 0; zero outside the support."""
    if kid == CUBIC:
        if q < 1.0:
            return -3.0 + 2.25 * q
        if q < 2.0:
            t = 2.0 - q
            return -0.75 * t * t / q
        return 0.0
    if kid == QUINTIC:
        return _quintic_fac(q)
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    if kid == WENDLAND2:
        if dim == 1:
            return -3.0 * t * t
        return -5.0 * t * t * t
    if dim == 1:
        return -3.5 * _p4(t) * (1.0 + 2.0 * q)
    return -14.0 / 3.0 * _p5(t) * (1.0 + 2.5 * q)


def kernel_w(kid, dim, q):
    """Dimensionless kernel shape w(q); zero outside the support (jitted code: the overloads below)."""
    if isinstance(kid, (int, np.integer)):
        return _builtin_w.py_func(kid, dim, q)
    return _PLUGIN_SHAPES[type(kid)][0](dim, q)


def kernel_fac(kid, dim, q):
    """(dw/dq)/q, finite at q = 0; zero outside the support (jitted code: the overloads below)."""
    if isinstance(kid, (int, np.integer)):
        return _builtin_fac.py_func(kid, dim, q)
    return _PLUGIN_SHAPES[type(kid)][1](dim, q)


@overload(kernel_w, inline=INLINE)
def _ov_builtin_w(kid, dim, q):
    if isinstance(kid, types.Integer):
        return lambda kid, dim, q: _builtin_w(kid, dim, q)


@overload(kernel_fac, inline=INLINE)
def _ov_builtin_fac(kid, dim, q):
    if isinstance(kid, types.Integer):
        return lambda kid, dim, q: _builtin_fac(kid, dim, q)


_PLUGIN_SHAPES: dict = {}      # named-tuple type of a plug-in kernel's kid -> (w, fac)


def _w_vec(kid, dim, q):
    return np.vectorize(lambda t: kernel_w(kid, dim, t), otypes=[float])(q)


def _f_vec(kid, dim, q):
    return np.vectorize(lambda t: kernel_fac(kid, dim, t), otypes=[float])(q)


@dataclass(frozen=True)
class Kernel:
    """A smoothing kernel: ``kid`` for jitted loops, ``support`` in units of h, ``sigma[d]``."""

    name: str
    kid: object                        # int for sphv's kernels, a plug-in's named tuple otherwise
    support: float
    sigma: tuple[float, float, float]  # normalisation in 1D, 2D, 3D
    h_factor: float = 1.3              # default h / dx for this kernel

    def norm(self, dim: int, h: float) -> float:
        return self.sigma[dim - 1] / h ** dim

    def shape(self, dim: int, q: float) -> float:
        """The dimensionless shape w(q) (Python)."""
        return float(kernel_w(self.kid, dim, q))

    def w(self, r, h, dim):
        """W(r, h) for an array of distances (NumPy, for tests and plotting)."""
        r = np.asarray(r, float)
        return self.norm(dim, h) * _w_vec(self.kid, dim, r / h)

    def grad(self, xij, h, dim):
        """grad_i W_ij for separation vectors xij of shape (..., dim)."""
        xij = np.asarray(xij, float)
        r = np.sqrt((xij ** 2).sum(-1))
        return (self.norm(dim, h) / h ** 2 * _f_vec(self.kid, dim, r / h))[..., None] * xij


def _make(name, kid, support, sigma, doc, h_factor):
    k = Kernel(name, kid, support, sigma, h_factor)
    register("kernel", name, doc=doc)(k)
    return k


cubic = _make("cubic", CUBIC, 2.0, (2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi),
              "Cubic B-spline M4 (Monaghan & Lattanzio 1985), support 2h.", 1.3)
quintic = _make("quintic", QUINTIC, 3.0, (1.0 / 120.0, 7.0 / (478.0 * math.pi), 1.0 / (120.0 * math.pi)),
                "Quintic B-spline M6 (Morris 1996), support 3h.", 1.0)
wendland2 = _make("wendland2", WENDLAND2, 2.0, (5.0 / 8.0, 7.0 / (4.0 * math.pi), 21.0 / (16.0 * math.pi)),
                  "Wendland C2 (Wendland 1995; Dehnen & Aly 2012), support 2h.", 1.5)
wendland4 = _make("wendland4", WENDLAND4, 2.0, (3.0 / 4.0, 9.0 / (4.0 * math.pi), 495.0 / (256.0 * math.pi)),
                  "Wendland C4 (Wendland 1995; Dehnen & Aly 2012), support 2h.", 1.8)

KERNELS = {k.name: k for k in (cubic, quintic, wendland2, wendland4)}


def new_kernel(name: str, w, fac, *, kid_type, support: float, sigma, h_factor: float = 1.3,
               doc: str = "") -> Kernel:
    """Register a plug-in kernel from its two jitted shape functions ``w(dim, q)`` and
    ``fac(dim, q)`` (= (dw/dq)/q, finite at 0), with its support (in h), normalisations
    ``sigma = (sigma_1, sigma_2, sigma_3)`` and default h/dx.  ``kid_type``: a named-tuple class
    with no fields, defined at module level in the plug-in's own file (so compiled sweeps that use
    it can be cached and found again); its instance is the kernel's ``kid``, and ``kernel_w`` /
    ``kernel_fac`` are overloaded on its type.  Example (a package's ``mykernel.py``)::

        from sphv.jit import INLINE          # sphv's compile flavour (the test suite's: "never")

        Gauss = namedtuple("Gauss", ())

        @njit(inline=INLINE)
        def w(dim, q): ...
        @njit(inline=INLINE)
        def fac(dim, q): ...

        new_kernel("gauss", w, fac, kid_type=Gauss, support=3.0, sigma=(...), h_factor=1.0)
    """
    if kid_type in _PLUGIN_SHAPES:
        raise ValueError(f"kernel type {kid_type.__name__} is registered twice")
    _PLUGIN_SHAPES[kid_type] = (w, fac)

    @overload(kernel_w, inline=INLINE)
    def _ov_w(kid, dim, q):
        if isinstance(kid, types.BaseNamedTuple) and kid.instance_class is kid_type:
            return lambda kid, dim, q: w(dim, q)

    @overload(kernel_fac, inline=INLINE)
    def _ov_fac(kid, dim, q):
        if isinstance(kid, types.BaseNamedTuple) and kid.instance_class is kid_type:
            return lambda kid, dim, q: fac(dim, q)

    k = Kernel(name, kid_type(), float(support), tuple(float(s) for s in sigma), float(h_factor))
    register("kernel", name, doc=doc or (w.__doc__ or "").strip())(k)
    return k
