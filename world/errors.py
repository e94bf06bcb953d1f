"""Errors raised by the world package for bad input (field descriptions, vehicle parameters)."""

from __future__ import annotations

from uucv_common.errors import UucvError


class WorldError(UucvError):
    """Bad input to the world package; the message names the source and the field."""


class FieldSpecError(WorldError):
    """A field description (``FieldSpec`` dictionary) that cannot be used."""


class VehicleParamsError(WorldError):
    """A ``vehicle:`` mapping with a missing, unknown or out-of-range entry."""
