"""Terrain and friction fields: small serializable descriptions and fast numpy evaluation.

A :class:`FieldSpec` is what the world sends to an agent: the knot values of a bicubic spline
on a uniform grid over ``[0, size_x_ft] x [0, size_y_ft]``, an optional clip range, and the
seed it came from.  :func:`build_field` turns it into a :class:`Field` using numpy only (no
scipy), so every process rebuilds a bit-identical surface from the same dictionary.

Terrain: z = h(X, Y), ft (paper section 4: 500 x 300 ft, heights spanning exactly 0-30 ft).
Friction: a multiplier s(X, Y) of the nominal coefficients, clipped to its bounds (0.5-1.5).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from world import spline
from world.errors import FieldSpecError
from world.geometry import unit_normal

#: ``format`` and ``version`` written by :meth:`FieldSpec.to_dict`.
FORMAT = "uucv.field"
VERSION = 1
_MIN_KNOTS = 4  # not-a-knot cubic splines need four knots per axis


@dataclass(frozen=True)
class FieldSpec:
    """A bicubic spline field, fully described by its knot values.

    Attributes:
        size_x_ft, size_y_ft: the field spans [0, size_x_ft] x [0, size_y_ft], ft.
        knots: nx rows of ny knot values at x = i size_x/(nx-1), y = j size_y/(ny-1)
            (ft for terrain, dimensionless for friction).
        clip: (low, high) applied by :meth:`Field.value`, or None.
        seed: the seed the knots were drawn from (None for analytic fields).
        kind: a label: "random", "flat" or "plane".
    """

    size_x_ft: float
    size_y_ft: float
    knots: tuple[tuple[float, ...], ...]
    clip: tuple[float, float] | None = None
    seed: int | None = None
    kind: str = "random"

    def __post_init__(self) -> None:
        try:
            knots = tuple(tuple(float(v) for v in row) for row in self.knots)
        except (TypeError, ValueError):
            raise FieldSpecError("<FieldSpec>: knots: expected rows of numbers") from None
        object.__setattr__(self, "knots", knots)
        if self.clip is not None:
            try:
                lo, hi = (float(c) for c in self.clip)
            except (TypeError, ValueError):
                raise FieldSpecError(f"<FieldSpec>: clip: expected [low, high], got "
                                     f"{self.clip!r}") from None
            object.__setattr__(self, "clip", (lo, hi))
        _validate(self, "<FieldSpec>")

    @property
    def shape(self) -> tuple[int, int]:
        """(nx, ny), the number of knots along X and Y."""
        return len(self.knots), len(self.knots[0])

    def knot_array(self) -> np.ndarray:
        """float64[nx, ny] knot values."""
        return np.array(self.knots, dtype=np.float64)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serializable dictionary (floats round-trip exactly through ``json``)."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "kind": self.kind,
            "seed": self.seed,
            "size_x_ft": self.size_x_ft,
            "size_y_ft": self.size_y_ft,
            "clip": None if self.clip is None else list(self.clip),
            "knots": [list(row) for row in self.knots],
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, source: str = "<field>") -> FieldSpec:
        """Rebuild a spec from :meth:`to_dict` output; raises :class:`FieldSpecError`."""
        if not isinstance(d, Mapping):
            raise FieldSpecError(f"{source}: expected a mapping, got {type(d).__name__}")
        if d.get("format") != FORMAT:
            raise FieldSpecError(f"{source}: format: expected {FORMAT!r}, got {d.get('format')!r}")
        if d.get("version") != VERSION:
            raise FieldSpecError(
                f"{source}: version: expected {VERSION}, got {d.get('version')!r}"
            )
        unknown = set(d) - {"format", "version", "kind", "seed", "size_x_ft", "size_y_ft",
                            "clip", "knots"}
        if unknown:
            raise FieldSpecError(f"{source}: unknown field(s): {', '.join(sorted(unknown))}")
        if "knots" not in d:
            raise FieldSpecError(f"{source}: knots: missing")
        try:
            return cls(
                size_x_ft=_number(d, "size_x_ft", source),
                size_y_ft=_number(d, "size_y_ft", source),
                knots=d["knots"],
                clip=d.get("clip"),
                seed=None if d.get("seed") is None else int(d["seed"]),
                kind=str(d.get("kind", "random")),
            )
        except FieldSpecError as exc:
            raise FieldSpecError(str(exc).replace("<FieldSpec>", source, 1)) from None
        except (TypeError, ValueError) as exc:
            raise FieldSpecError(f"{source}: seed: expected an integer ({exc})") from None


def _number(d: Mapping[str, Any], key: str, source: str) -> float:
    value = d.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise FieldSpecError(f"{source}: {key}: expected a number, got {value!r}")
    return float(value)


def _validate(spec: FieldSpec, source: str) -> None:
    for name in ("size_x_ft", "size_y_ft"):
        value = getattr(spec, name)
        if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
            raise FieldSpecError(f"{source}: {name}: expected a finite number > 0, got {value!r}")
    rows = spec.knots
    if len(rows) < _MIN_KNOTS or any(len(r) != len(rows[0]) for r in rows):
        raise FieldSpecError(f"{source}: knots: expected a rectangular grid of at least "
                             f"{_MIN_KNOTS} x {_MIN_KNOTS} values")
    if len(rows[0]) < _MIN_KNOTS:
        raise FieldSpecError(f"{source}: knots: expected at least {_MIN_KNOTS} values per row")
    if not all(math.isfinite(v) for r in rows for v in r):
        raise FieldSpecError(f"{source}: knots: values must be finite")
    if spec.clip is not None:
        lo, hi = spec.clip
        if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
            raise FieldSpecError(f"{source}: clip: expected [low, high] with low <= high, "
                                 f"got {list(spec.clip)}")


class Field:
    """An evaluable spline field built from a :class:`FieldSpec` (read-only).

    All queries take arrays of X, Y (ft, broadcast together) and are vectorized.  Points
    outside the field are extrapolated from the edge cells; NaN in gives NaN out.
    """

    __slots__ = ("_spec", "_coef", "_hx", "_hy", "_ncx", "_ncy")

    def __init__(self, spec: FieldSpec) -> None:
        nx, ny = spec.shape
        self._spec = spec
        self._ncx, self._ncy = nx - 1, ny - 1
        self._hx = spec.size_x_ft / self._ncx
        self._hy = spec.size_y_ft / self._ncy
        self._coef = spline.bicubic_coefficients(spec.knot_array(), self._hx, self._hy)
        self._coef.setflags(write=False)

    def __repr__(self) -> str:
        nx, ny = self._spec.shape
        return (f"Field(kind={self._spec.kind!r}, seed={self._spec.seed}, knots={nx}x{ny}, "
                f"size={self._spec.size_x_ft:g}x{self._spec.size_y_ft:g} ft, "
                f"clip={self._spec.clip})")

    @property
    def spec(self) -> FieldSpec:
        return self._spec

    @property
    def x_range(self) -> tuple[float, float]:
        """(min, max) X of the field, ft."""
        return 0.0, self._spec.size_x_ft

    @property
    def y_range(self) -> tuple[float, float]:
        """(min, max) Y of the field, ft."""
        return 0.0, self._spec.size_y_ft

    def evaluate(self, x: np.ndarray, y: np.ndarray, order: int) -> tuple[np.ndarray, ...]:
        """Fast path on 1-D arrays: (f,), (f, fx, fy) or (f, fx, fy, fxx, fxy, fyy).

        Units: field units, per ft, per ft^2.  ``x`` and ``y`` must be float64[N].
        """
        cell, t, s = spline.cell_coordinates(x, y, self._hx, self._hy, self._ncx, self._ncy)
        return spline.evaluate(self._coef, cell, t, s, self._hx, self._hy, order)

    def _query(self, x, y, order: int) -> tuple[tuple[int, ...], tuple[np.ndarray, ...]]:
        xb, yb = np.broadcast_arrays(np.asarray(x, dtype=np.float64),
                                     np.asarray(y, dtype=np.float64))
        flat = self.evaluate(np.ascontiguousarray(xb).ravel(),
                             np.ascontiguousarray(yb).ravel(), order)
        return xb.shape, flat

    def height(self, x, y) -> np.ndarray:
        """The spline's value (unclipped): terrain height z, ft."""
        shape, (f,) = self._query(x, y, 0)
        return f.reshape(shape)

    def value(self, x, y) -> np.ndarray:
        """The spline's value clipped to ``spec.clip`` (friction multiplier s)."""
        v = self.height(x, y)
        if self._spec.clip is not None:
            v = np.clip(v, *self._spec.clip)
        return v

    def gradient(self, x, y) -> np.ndarray:
        """float[..., 2]: (dh/dx, dh/dy), ft/ft."""
        shape, (_, fx, fy) = self._query(x, y, 1)
        return np.stack([fx, fy], axis=-1).reshape(*shape, 2)

    def hessian(self, x, y) -> np.ndarray:
        """float[..., 2, 2]: [[h_xx, h_xy], [h_xy, h_yy]], 1/ft."""
        shape, (_, _, _, fxx, fxy, fyy) = self._query(x, y, 2)
        return np.stack([fxx, fxy, fxy, fyy], axis=-1).reshape(*shape, 2, 2)

    def normal(self, x, y) -> np.ndarray:
        """float[..., 3]: the upward unit normal (N_X, N_Y, N_Z) of z = h(x, y)."""
        shape, (_, fx, fy) = self._query(x, y, 1)
        return np.stack(unit_normal(fx, fy), axis=-1).reshape(*shape, 3)

    def height_grid(self, xs, ys) -> np.ndarray:
        """float[Nx, Ny]: :meth:`height` on the grid ``xs[Nx] x ys[Ny]`` (ft), bit for bit as
        on its meshgrid (``indexing="ij"``), in a few passes."""
        return spline.evaluate_grid(self._coef, np.ravel(xs), np.ravel(ys), self._hx, self._hy,
                                    self._ncx, self._ncy)

    def contains(self, x, y) -> np.ndarray:
        """bool[...]: True where (x, y) lies inside the field (edges included)."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        return (x >= 0.0) & (x <= self._spec.size_x_ft) & (y >= 0.0) & (y <= self._spec.size_y_ft)


class Fields(NamedTuple):
    """The two fields a world runs on: terrain height (ft) and friction multiplier."""

    terrain: Field
    friction: Field

    def to_dict(self) -> dict[str, Any]:
        """``{"terrain": spec dict, "friction": spec dict}``, what a world sends an agent."""
        return {"terrain": self.terrain.spec.to_dict(), "friction": self.friction.spec.to_dict()}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, source: str = "<fields>") -> Fields:
        """Rebuild both fields from :meth:`to_dict` output (numpy only)."""
        if not isinstance(d, Mapping) or set(d) != {"terrain", "friction"}:
            raise FieldSpecError(f"{source}: expected a mapping with keys 'terrain' and "
                                 f"'friction'")
        return cls(build_field(FieldSpec.from_dict(d["terrain"], source=f"{source}: terrain")),
                   build_field(FieldSpec.from_dict(d["friction"], source=f"{source}: friction")))


def build_field(spec: FieldSpec) -> Field:
    """Build the evaluable field of a spec (numpy only; bit-identical for equal specs)."""
    return Field(spec)


def _grid_counts(size_x_ft: float, size_y_ft: float, spacing_ft: float) -> tuple[int, int]:
    """Knots per axis for a nominal spacing (at least 4; the spacing is adjusted to fit)."""
    if not (math.isfinite(spacing_ft) and spacing_ft > 0):
        raise FieldSpecError(f"knot_spacing_ft: expected a number > 0, got {spacing_ft!r}")
    return (max(_MIN_KNOTS, round(size_x_ft / spacing_ft) + 1),
            max(_MIN_KNOTS, round(size_y_ft / spacing_ft) + 1))


def _as_knots(values: np.ndarray) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(float(v) for v in row) for row in values)


def spline_extremes(field: Field, *, samples_per_cell: int = 24, candidates: int = 8,
                    levels: int = 48) -> tuple[float, float]:
    """(min, max) of a field's unclipped spline over its domain, to ~1e-12 of the range.

    Dense sampling, then a vectorized shrinking-grid search around the best few samples of
    each sign (a 9 x 9 local grid clipped to the field, halved ``levels`` times), so interior
    and edge extremes are found alike.  numpy only, linear in the number of cells: the dense
    samples are a tensor grid (:meth:`Field.height_grid`) and the best few are selected, not
    sorted (:func:`_smallest`, the same samples as a stable sort would give).
    """
    nx, ny = field.spec.shape
    (x0, x1), (y0, y1) = field.x_range, field.y_range
    xs = np.linspace(x0, x1, (nx - 1) * samples_per_cell + 1)
    ys = np.linspace(y0, y1, (ny - 1) * samples_per_cell + 1)
    z = field.height_grid(xs, ys).ravel()  # sample k at (xs[k // len(ys)], ys[k % len(ys)])
    offsets = np.linspace(-1.0, 1.0, 9)
    ox, oy = (o.ravel() for o in np.meshgrid(offsets, offsets, indexing="ij"))
    result = []
    for sign in (1.0, -1.0):
        best = _smallest(sign * z, candidates)
        px, py = xs[best // ys.size], ys[best % ys.size]
        half_x, half_y = (x1 - x0) / (nx - 1) / samples_per_cell, (y1 - y0) / (ny - 1) / (
            samples_per_cell)
        for _ in range(levels):
            qx = np.clip(px[:, None] + half_x * ox, x0, x1)
            qy = np.clip(py[:, None] + half_y * oy, y0, y1)
            k = np.argmin(sign * field.height(qx, qy), axis=1)
            rows = np.arange(px.size)
            px, py = qx[rows, k], qy[rows, k]
            half_x, half_y = 0.5 * half_x, 0.5 * half_y
        values = np.concatenate([sign * field.height(px, py), sign * z[best]])
        result.append(sign * float(values.min()))
    return result[0], result[1]


def _smallest(v: np.ndarray, k: int) -> np.ndarray:
    """Indices of the ``k`` smallest values of ``v`` in the order of a stable sort (ties by
    index), i.e. ``np.argsort(v, kind="stable")[:k]``, in linear time (no NaN in ``v``)."""
    if v.size <= k:
        return np.argsort(v, kind="stable")
    kth = v[np.argpartition(v, k - 1)[k - 1]]  # the k-th smallest value
    below = np.flatnonzero(v < kth)
    tied = np.flatnonzero(v == kth)[: k - below.size]
    chosen = np.concatenate([below, tied])
    return chosen[np.lexsort((chosen, v[chosen]))]


def random_terrain_spec(
    seed: int, *, size_x_ft: float = 500.0, size_y_ft: float = 300.0,
    knot_spacing_ft: float = 100.0, z_min_ft: float = 0.0, z_max_ft: float = 30.0,
) -> FieldSpec:
    """A random bicubic terrain whose heights span exactly [z_min_ft, z_max_ft].

    Knot values are drawn uniformly from ``numpy.random.default_rng(seed)``; the spline
    through them overshoots, so the knots are mapped affinely so that the spline's own
    minimum and maximum over the field land on z_min_ft and z_max_ft (an interpolating
    spline commutes with affine maps of its data).
    """
    if not z_max_ft > z_min_ft:
        raise FieldSpecError(f"z_max_ft: expected > z_min_ft ({z_min_ft}), got {z_max_ft}")
    nx, ny = _grid_counts(size_x_ft, size_y_ft, knot_spacing_ft)
    raw = np.random.default_rng(seed).uniform(0.0, 1.0, size=(nx, ny))
    field = build_field(FieldSpec(float(size_x_ft), float(size_y_ft), _as_knots(raw)))
    lo, hi = spline_extremes(field)
    knots = z_min_ft + (raw - lo) * ((z_max_ft - z_min_ft) / (hi - lo))
    return FieldSpec(float(size_x_ft), float(size_y_ft), _as_knots(knots), seed=int(seed))


def random_friction_spec(
    seed: int, *, size_x_ft: float = 500.0, size_y_ft: float = 300.0,
    knot_spacing_ft: float = 50.0, bounds: tuple[float, float] = (0.5, 1.5),
) -> FieldSpec:
    """A random friction-multiplier field: uniform knots in ``bounds``, spline clipped to them."""
    lo, hi = float(bounds[0]), float(bounds[1])
    if not (0.0 <= lo <= hi):
        raise FieldSpecError(f"bounds: expected 0 <= low <= high, got {list(bounds)}")
    nx, ny = _grid_counts(size_x_ft, size_y_ft, knot_spacing_ft)
    knots = np.random.default_rng(seed).uniform(lo, hi, size=(nx, ny))
    return FieldSpec(float(size_x_ft), float(size_y_ft), _as_knots(knots), clip=(lo, hi),
                     seed=int(seed))


def plane_spec(
    *, slope_x: float = 0.0, slope_y: float = 0.0, z0_ft: float = 0.0,
    size_x_ft: float = 500.0, size_y_ft: float = 300.0,
) -> FieldSpec:
    """The plane z = z0 + slope_x X + slope_y Y (slopes in ft/ft), as a 4 x 4 knot spline.

    Cubic splines reproduce linear data, so the field is the plane to rounding.
    """
    xs = np.linspace(0.0, size_x_ft, _MIN_KNOTS)
    ys = np.linspace(0.0, size_y_ft, _MIN_KNOTS)
    knots = z0_ft + slope_x * xs[:, None] + slope_y * ys[None, :]
    return FieldSpec(float(size_x_ft), float(size_y_ft), _as_knots(knots), kind="plane")


def flat_spec(*, value: float = 0.0, size_x_ft: float = 500.0, size_y_ft: float = 300.0,
              clip: tuple[float, float] | None = None) -> FieldSpec:
    """A constant field (flat terrain at height ``value`` ft, or a uniform friction multiplier)."""
    knots = np.full((_MIN_KNOTS, _MIN_KNOTS), float(value))
    return FieldSpec(float(size_x_ft), float(size_y_ft), _as_knots(knots), clip=clip,
                     kind="flat")

