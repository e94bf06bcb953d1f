"""The complementary error function on Python floats, bit-identical to ``scipy.special.erfc``.

The single-point inference path must give the same bits as the batched path, which uses
scipy's erfc (Cephes' ``ndtr.c`` algorithm, as translated in scipy's ``xsf`` library), but it
must not import scipy (about 0.2 s of an agent's start-up).  :func:`erfc_float` is the same
algorithm on Python floats: the same rational approximations (Moshier's published
coefficients), evaluated by Horner's rule in the same order, with the C library's ``exp``
(which ``math.exp`` calls too).  tests/fuzzylang/test_bitwise.py checks it against scipy on a
few hundred thousand arguments, the branch edges included.

Accuracy (Moshier): relative error 5.7e-14 peak on [0, 26.6]; erf 3.7e-16 on [0, 1].
"""

from __future__ import annotations

import math

# erfc(x) = exp(-x^2) P(x) / Q(x) for 1 <= x < 8, exp(-x^2) R(x) / S(x) for x >= 8;
# erf(x) = x T(x^2) / U(x^2) for |x| <= 1.  Highest power first; Q, S, U have an implicit
# leading coefficient 1.
_P = (2.46196981473530512524e-10, 5.64189564831068821977e-1, 7.46321056442269912687e0,
      4.86371970985681366614e1, 1.96520832956077098242e2, 5.26445194995477358631e2,
      9.34528527171957607540e2, 1.02755188689515710272e3, 5.57535335369399327526e2)
_Q = (1.32281951154744992508e1, 8.67072140885989742329e1, 3.54937778887819891062e2,
      9.75708501743205489753e2, 1.82390916687909736289e3, 2.24633760818710981792e3,
      1.65666309194161350182e3, 5.57535340817727675546e2)
_R = (5.64189583547755073984e-1, 1.27536670759978104416e0, 5.01905042251180477414e0,
      6.16021097993053585195e0, 7.40974269950448939160e0, 2.97886665372100240670e0)
_S = (2.26052863220117276590e0, 9.39603524938001434673e0, 1.20489539808096656605e1,
      1.70814450747565897222e1, 9.60896809063285878198e0, 3.36907645100081516050e0)
_T = (9.60497373987051638749e0, 9.00260197203842689217e1, 2.23200534594684319226e3,
      7.00332514112805075473e3, 5.55923013010394962768e4)
_U = (3.35617141647503099647e1, 5.21357949780152679795e2, 4.59432382970980127987e3,
      2.26290000613890934246e4, 4.92673942608635921086e4)
_MAXLOG = 7.09782712893383996843e2  # ln(largest double)


# Horner's rule written out (highest power first; a loop costs 3x more per call).
# P and Q are written out in erfc_float.


def _r(x: float, c=_R) -> float:
    return ((((c[0] * x + c[1]) * x + c[2]) * x + c[3]) * x + c[4]) * x + c[5]


def _s(x: float, c=_S) -> float:
    return (((((x + c[0]) * x + c[1]) * x + c[2]) * x + c[3]) * x + c[4]) * x + c[5]


def _t(x: float, c=_T) -> float:
    return (((c[0] * x + c[1]) * x + c[2]) * x + c[3]) * x + c[4]


def _u(x: float, c=_U) -> float:
    return ((((x + c[0]) * x + c[1]) * x + c[2]) * x + c[3]) * x + c[4]


def erf_float(x: float) -> float:
    """erf(x) (dimensionless)."""
    if x != x:
        return x
    if x < 0.0:
        return -erf_float(-x)
    if x > 1.0:
        return 1.0 - erfc_float(x)
    z = x * x
    return x * _t(z) / _u(z)


def erfc_float(a: float, P=_P, Q=_Q, T=_T, U=_U) -> float:
    """erfc(a) = 1 - erf(a) (dimensionless), equal to ``scipy.special.erfc(a)`` bit for bit.

    The branches of :func:`erf_float` and the polynomials are written out here: the
    single-point centroid calls this a few times per inference.
    """
    if a != a:
        return a
    x = -a if a < 0.0 else a
    if x < 1.0:  # 1 - erf(a), erf(a) = x T(x^2) / U(x^2), odd
        z = x * x
        t = (((T[0] * z + T[1]) * z + T[2]) * z + T[3]) * z + T[4]
        u = ((((z + U[0]) * z + U[1]) * z + U[2]) * z + U[3]) * z + U[4]
        e = x * t / u
        return 1.0 - (-e if a < 0.0 else e)
    z = -a * a
    if z < -_MAXLOG:
        return 2.0 if a < 0.0 else 0.0
    z = math.exp(z)
    if x < 8.0:
        p = (((P[0] * x + P[1]) * x + P[2]) * x + P[3]) * x + P[4]
        p = (((p * x + P[5]) * x + P[6]) * x + P[7]) * x + P[8]
        q = (((x + Q[0]) * x + Q[1]) * x + Q[2]) * x + Q[3]
        q = (((q * x + Q[4]) * x + Q[5]) * x + Q[6]) * x + Q[7]
        y = (z * p) / q
    else:
        y = (z * _r(x)) / _s(x)
    if a < 0.0:
        y = 2.0 - y
    if y != 0.0:
        return y
    return 2.0 if a < 0.0 else 0.0
