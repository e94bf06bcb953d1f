"""Several fields on one knot grid, evaluated per vehicle (Monte Carlo over worlds)."""

from __future__ import annotations

import numpy as np

from world import spline
from world.errors import FieldSpecError
from world.fields import Field


class FieldBatch:
    """Several fields on one knot grid, evaluated per vehicle: row k reads ``fields[member[k]]``.

    Lets one ``step`` call advance vehicles that live on different worlds (Monte Carlo over
    seeds).  The arithmetic is the single-field arithmetic on concatenated cell coefficients,
    so each vehicle's values are bit-identical to evaluating its own field.  Queries must pass
    exactly one point per vehicle, in vehicle order.
    """

    __slots__ = ("_first", "_coef", "_offset", "_lo", "_hi", "_n")

    def __init__(self, fields: list[Field], member) -> None:
        if not fields:
            raise FieldSpecError("FieldBatch: fields: expected at least one field")
        first = fields[0]
        for k, f in enumerate(fields):
            if f.spec.shape != first.spec.shape or (f.x_range, f.y_range) != (
                    first.x_range, first.y_range):
                raise FieldSpecError(f"FieldBatch: fields[{k}]: grid or size differs from "
                                     "fields[0]")
        member = np.asarray(member, dtype=np.intp)
        if member.ndim != 1 or member.size == 0 or member.min() < 0 or member.max() >= len(
                fields):
            raise FieldSpecError(f"FieldBatch: member: expected indices in [0, {len(fields)})")
        ncells = first._ncx * first._ncy
        self._first = first
        self._coef = np.ascontiguousarray(np.concatenate([f._coef for f in fields], axis=1))
        self._offset = member * ncells
        inf = np.inf
        self._lo = np.array([-inf if f.spec.clip is None else f.spec.clip[0] for f in fields])[
            member]
        self._hi = np.array([inf if f.spec.clip is None else f.spec.clip[1] for f in fields])[
            member]
        self._n = member.size

    @property
    def x_range(self) -> tuple[float, float]:
        return self._first.x_range

    @property
    def y_range(self) -> tuple[float, float]:
        return self._first.y_range

    def check_points(self, x: np.ndarray) -> None:
        """Raise FieldSpecError unless ``x`` holds one point per member row, float[N]."""
        if x.shape != (self._n,):
            raise FieldSpecError(f"FieldBatch: expected {self._n} points, got shape {x.shape}")

    def evaluate(self, x: np.ndarray, y: np.ndarray, order: int) -> tuple[np.ndarray, ...]:
        """As :meth:`Field.evaluate`, vehicle k on its own member field."""
        self.check_points(x)
        f = self._first
        cell, t, s = spline.cell_coordinates(x, y, f._hx, f._hy, f._ncx, f._ncy)
        return spline.evaluate(self._coef, cell + self._offset, t, s, f._hx, f._hy, order)

    def height(self, x, y) -> np.ndarray:
        x = np.ascontiguousarray(x, dtype=np.float64)
        return self.evaluate(x, np.ascontiguousarray(y, dtype=np.float64), 0)[0]

    def value(self, x, y) -> np.ndarray:
        """Each member's spline value clipped to that member's bounds."""
        return np.clip(self.height(x, y), self._lo, self._hi)

    def contains(self, x, y) -> np.ndarray:
        return self._first.contains(x, y)
