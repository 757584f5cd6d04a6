"""Constitutive updates as pure numba functions of one material point.

``elastic_plastic_update``: hypoelastic deviatoric stress with the Jaumann rate and von Mises yield
by radial return (Wilkins 1964; docs/references.md §5e), perfectly plastic at Y:

    s* = s + dt (2 G (D - tr(D) I/3) + s W^T + W s)      D, W: symmetric / skew parts of L
    J2 = s* : s* / 2;   if sqrt(3 J2) > Y:  s = s* Y / sqrt(3 J2),  d eps_p = (sqrt(3 J2) - Y) / (3 G)

It returns the plastic strain increment; the plastic work Y d eps_p / rho goes to heat (the caller
adds it to e).  Stress layout as everywhere: (xx, yy, zz, xy, xz, yz); L row-major dv_i/dx_j.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def elastic_plastic_update(s, L, G, Y, dt):
    """Update the deviatoric stress s (6,) in place over dt with velocity gradient L (9,)."""
    Dxx, Dyy, Dzz = L[0], L[4], L[8]
    Dxy = 0.5 * (L[1] + L[3])
    Dxz = 0.5 * (L[2] + L[6])
    Dyz = 0.5 * (L[5] + L[7])
    Wxy = 0.5 * (L[1] - L[3])
    Wxz = 0.5 * (L[2] - L[6])
    Wyz = 0.5 * (L[5] - L[7])
    tr = (Dxx + Dyy + Dzz) / 3.0
    sxx, syy, szz, sxy, sxz, syz = s[0], s[1], s[2], s[3], s[4], s[5]
    # Jaumann terms s W^T + W s for the symmetric s and skew W (W_yx = -W_xy, ...)
    jxx = 2.0 * (sxy * Wxy + sxz * Wxz)
    jyy = 2.0 * (-sxy * Wxy + syz * Wyz)
    jzz = 2.0 * (-sxz * Wxz - syz * Wyz)
    jxy = (syy - sxx) * Wxy + syz * Wxz + sxz * Wyz
    jxz = (szz - sxx) * Wxz + syz * Wxy - sxy * Wyz
    jyz = (szz - syy) * Wyz - sxz * Wxy - sxy * Wxz
    s[0] = sxx + dt * (2.0 * G * (Dxx - tr) + jxx)
    s[1] = syy + dt * (2.0 * G * (Dyy - tr) + jyy)
    s[2] = szz + dt * (2.0 * G * (Dzz - tr) + jzz)
    s[3] = sxy + dt * (2.0 * G * Dxy + jxy)
    s[4] = sxz + dt * (2.0 * G * Dxz + jxz)
    s[5] = syz + dt * (2.0 * G * Dyz + jyz)
    # keep it deviatoric against round-off
    m = (s[0] + s[1] + s[2]) / 3.0
    s[0] -= m
    s[1] -= m
    s[2] -= m
    J2 = 0.5 * (s[0] ** 2 + s[1] ** 2 + s[2] ** 2) + s[3] ** 2 + s[4] ** 2 + s[5] ** 2
    q = np.sqrt(3.0 * J2)
    if q > Y:
        f = Y / q
        for k in range(6):
            s[k] *= f
        return (q - Y) / (3.0 * G)
    return 0.0
