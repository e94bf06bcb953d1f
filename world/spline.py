"""Bicubic interpolating splines on a uniform knot grid, in pure numpy.

The spline is the tensor product of 1-D cubic interpolating splines with not-a-knot end
conditions (the same surface as ``scipy.interpolate.RectBivariateSpline(kx=3, ky=3, s=0)``).
It is stored as 16 monomial coefficients per cell, in local coordinates ``t, s`` in [0, 1],
so an evaluation is a direct cell index, one gather and Horner's rule.  Only elementwise IEEE
operations are used (no BLAS, no LAPACK, no reductions over points), so the same knots give
bit-identical coefficients and values on any machine, and a point's value does not depend on
the batch it is evaluated in.
"""

from __future__ import annotations

import numpy as np

#: Hermite (p0, p1, h m0, h m1) -> monomial (1, t, t^2, t^3) coefficients.
_HERMITE = np.array(
    [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [-3.0, 3.0, -2.0, -1.0], [2.0, -2.0, 1.0, 1.0]]
)


def not_a_knot_slopes(values: np.ndarray, spacing: float) -> np.ndarray:
    """First derivatives at the knots of the not-a-knot cubic spline along axis 0.

    Args:
        values: float[n, k], n >= 4 knot values (k independent splines side by side).
        spacing: knot spacing along axis 0 (units of the abscissa).

    Returns:
        float[n, k], the slopes (value units per abscissa unit).  The tridiagonal system is
        solved with the Thomas algorithm, one elementwise numpy operation per row.
    """
    y = np.asarray(values, dtype=np.float64)
    n = y.shape[0]
    d = np.diff(y, axis=0)  # d[i] = y[i+1] - y[i]
    lower = np.ones(n)
    diag = np.full(n, 4.0)
    upper = np.ones(n)
    rhs = np.empty_like(y)
    rhs[1:-1] = 3.0 * (d[:-1] + d[1:]) / spacing
    # Not-a-knot (continuous third derivative at the second and the second-last knot),
    # combined with the neighbouring interior row so that the system stays tridiagonal.
    diag[0], upper[0] = 1.0, 2.0
    rhs[0] = (5.0 * d[0] + d[1]) / (2.0 * spacing)
    lower[-1], diag[-1] = 2.0, 1.0
    rhs[-1] = (5.0 * d[-1] + d[-2]) / (2.0 * spacing)
    c = np.empty(n)
    g = np.empty_like(y)
    c[0] = upper[0] / diag[0]
    g[0] = rhs[0] / diag[0]
    for i in range(1, n):
        denom = diag[i] - lower[i] * c[i - 1]
        c[i] = upper[i] / denom
        g[i] = (rhs[i] - lower[i] * g[i - 1]) / denom
    m = np.empty_like(y)
    m[-1] = g[-1]
    for i in range(n - 2, -1, -1):
        m[i] = g[i] - c[i] * m[i + 1]
    return m


def bicubic_coefficients(knots: np.ndarray, hx: float, hy: float) -> np.ndarray:
    """Monomial coefficients of the not-a-knot bicubic spline through ``knots``.

    Args:
        knots: float[nx, ny] values at x = i hx, y = j hy (nx, ny >= 4).
        hx, hy: knot spacings, ft.

    Returns:
        float[16, (nx-1) * (ny-1)]: row ``4 a + b`` holds the coefficient of ``t^a s^b``
        of each cell, cells numbered ``i * (ny - 1) + j``; ``t = x / hx - i``, ``s = y / hy - j``.
    """
    f = np.asarray(knots, dtype=np.float64)
    fx = not_a_knot_slopes(f, hx) * hx
    fy = not_a_knot_slopes(f.T, hy).T * hy
    fxy = not_a_knot_slopes(fx.T, hy).T * hy
    nx, ny = f.shape
    corner = np.empty((4, 4, nx - 1, ny - 1))
    for a, ga in enumerate((f, fx)):
        for b, gab in enumerate((ga, fy if a == 0 else fxy)):
            corner[2 * a, 2 * b] = gab[:-1, :-1]
            corner[2 * a, 2 * b + 1] = gab[:-1, 1:]
            corner[2 * a + 1, 2 * b] = gab[1:, :-1]
            corner[2 * a + 1, 2 * b + 1] = gab[1:, 1:]
    # corner[p, q]: p, q in Hermite order (value at 0, value at 1, slope at 0, slope at 1).
    coef = np.zeros((4, 4, nx - 1, ny - 1))
    for a in range(4):
        for b in range(4):
            acc = np.zeros((nx - 1, ny - 1))
            for p in range(4):
                for q in range(4):
                    w = _HERMITE[a, p] * _HERMITE[b, q]
                    if w != 0.0:
                        acc = acc + w * corner[p, q]
            coef[a, b] = acc
    return np.ascontiguousarray(coef.reshape(16, -1))


def cell_coordinates(
    x: np.ndarray, y: np.ndarray, hx: float, hy: float, ncx: int, ncy: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cell number and local coordinates of points (x, y), ft.

    Points outside the grid use the nearest edge cell (polynomial extrapolation); NaN
    coordinates map to cell 0 and stay NaN in ``t``/``s`` so the values come out NaN.

    Returns:
        (cell int[N], t float[N], s float[N]).
    """
    gx = x / hx
    gy = y / hy
    # fmax maps NaN to 0; truncation after clamping at 0 is floor.
    ix = np.minimum(np.fmax(gx, 0.0), ncx - 1).astype(np.intp)
    iy = np.minimum(np.fmax(gy, 0.0), ncy - 1).astype(np.intp)
    return ix * ncy + iy, gx - ix, gy - iy


def evaluate(
    coef: np.ndarray, cell: np.ndarray, t: np.ndarray, s: np.ndarray, hx: float, hy: float,
    order: int,
) -> tuple[np.ndarray, ...]:
    """Value and derivatives of the bicubic spline at local coordinates, by Horner's rule.

    Args:
        coef: float[16, cells] from :func:`bicubic_coefficients`.
        cell, t, s: from :func:`cell_coordinates`.
        hx, hy: knot spacings, ft.
        order: 0 -> (f,); 1 -> (f, f_x, f_y); 2 -> (f, f_x, f_y, f_xx, f_xy, f_yy).

    Returns:
        Tuple of float[N] arrays; derivatives per ft (per ft^2 for second derivatives).
    """
    # a[i, j] is the coefficient of t^i s^j: [4, 4, N].  Each Horner step below runs over the
    # four rows i at once (one array pass instead of four; the same operations per element,
    # so the same bits as one polynomial at a time).
    a = np.take(coef, cell, axis=1).reshape(4, 4, -1)
    b = a[:, 0] + s * (a[:, 1] + s * (a[:, 2] + s * a[:, 3]))  # [4, N], polynomials in s
    f = b[0] + t * (b[1] + t * (b[2] + t * b[3]))
    if order == 0:
        return (f,)
    bs = a[:, 1] + s * (2.0 * a[:, 2] + s * (3.0 * a[:, 3]))
    f_t = b[1] + t * (2.0 * b[2] + t * (3.0 * b[3]))
    f_s = bs[0] + t * (bs[1] + t * (bs[2] + t * bs[3]))
    fx = f_t / hx
    fy = f_s / hy
    if order == 1:
        return f, fx, fy
    bss = 2.0 * a[:, 2] + s * (6.0 * a[:, 3])
    f_tt = 2.0 * b[2] + t * (6.0 * b[3])
    f_ts = bs[1] + t * (2.0 * bs[2] + t * (3.0 * bs[3]))
    f_ss = bss[0] + t * (bss[1] + t * (bss[2] + t * bss[3]))
    return f, fx, fy, f_tt / (hx * hx), f_ts / (hx * hy), f_ss / (hy * hy)


#: Points per block in :func:`evaluate_grid` (a few hundred kB per temporary array).
_GRID_BLOCK = 1 << 15


def axis_coordinates(v: np.ndarray, h: float, nc: int) -> tuple[np.ndarray, np.ndarray]:
    """Cell index and local coordinate along one axis: :func:`cell_coordinates` per axis.

    Returns (index int[N], local float[N]), the same numbers :func:`cell_coordinates` gives
    for that axis.
    """
    g = v / h
    i = np.minimum(np.fmax(g, 0.0), nc - 1).astype(np.intp)
    return i, g - i


def evaluate_grid(
    coef: np.ndarray, x: np.ndarray, y: np.ndarray, hx: float, hy: float, ncx: int, ncy: int,
) -> np.ndarray:
    """Spline values on the tensor grid ``x[Nx] x y[Ny]``: float[Nx, Ny], ``[i, j]`` at
    ``(x[i], y[j])``.

    Bit-identical to :func:`evaluate` (order 0) on the meshgrid of the same points: the same
    operations per point, but the inner Horner polynomial in ``s`` depends on the cell column
    and ``y`` only, so it is computed once per (cell column, y) and shared by every ``x``:
    about 5 array passes over the grid instead of 30, and no [16, Nx Ny] gather.
    """
    ix, t = axis_coordinates(np.asarray(x, dtype=np.float64), hx, ncx)
    iy, s = axis_coordinates(np.asarray(y, dtype=np.float64), hy, ncy)
    cols = np.arange(ncx)[:, None] * ncy + iy[None, :]  # [ncx, Ny] cell of each column, y
    a = coef[:, cols]  # [16, ncx, Ny]
    b = [a[4 * i] + s * (a[4 * i + 1] + s * (a[4 * i + 2] + s * a[4 * i + 3])) for i in range(4)]
    out = np.empty((ix.size, iy.size))
    step = max(1, _GRID_BLOCK // max(1, iy.size))  # rows of x per block: cache-sized passes
    for start in range(0, ix.size, step):
        rows = slice(start, start + step)
        c, tc = ix[rows], t[rows, None]  # each x's own cell column
        out[rows] = b[0][c] + tc * (b[1][c] + tc * (b[2][c] + tc * b[3][c]))
    return out
