"""Vehicle parameters: the paper's values, derived quantities, and validation messages."""

import math

import pytest

from world.errors import VehicleParamsError
from world.vehicle import VehicleParams


def test_defaults_are_the_paper_vehicle():
    p = VehicleParams()
    assert (p.weight_lb, p.length_ft, p.width_ft, p.height_ft) == (100.0, 2.3, 2.0, 1.0)
    assert math.isclose(p.mass_slug, 100.0 / 32.174)  # 3.108 slug
    assert round(p.mass_slug, 3) == 3.108
    assert math.isclose(p.iz_slug_ft2, p.mass_slug * (2.3**2 + 2.0**2) / 12.0)
    assert round(p.iz_slug_ft2, 2) == 2.41
    assert math.isclose(p.turn_arm_ft, 2.3 / 4)
    assert math.isclose(p.max_yaw_moment_lb_ft, 1.6 * 75.0)
    # rho C_d A / 2 with A = B h = 2 ft^2 and L h = 2.3 ft^2 (sea water 1.99 slug/ft^3).
    assert math.isclose(p.surge_drag_lb_s2_ft2, 1.99)
    assert math.isclose(p.sway_drag_lb_s2_ft2, 0.5 * 1.99 * 2.3)
    assert math.isclose(p.yaw_drag_lb_ft_s2, 0.5 * 1.99 * (1.15**4 + 1.0**4))


def test_from_mapping_overrides_and_round_trips():
    p = VehicleParams.from_mapping({"weight_lb": 120, "mu_x0": 1.0}, source="m.yaml: vehicle")
    assert p.weight_lb == 120.0 and p.mu_x0 == 1.0 and p.length_ft == 2.3
    assert VehicleParams.from_mapping(p.to_mapping()) == p
    assert VehicleParams.from_mapping(None) == VehicleParams()


@pytest.mark.parametrize(
    ("mapping", "message"),
    [
        ({"weight_lb": "heavy"}, "m.yaml: vehicle: weight_lb: expected a number, got 'heavy'"),
        ({"weight_lb": True}, "m.yaml: vehicle: weight_lb: expected a number, got True"),
        ({"length_ft": 0}, "m.yaml: vehicle: length_ft: expected a finite number > 0, got 0.0"),
        ({"mu_y0": -0.1}, "m.yaml: vehicle: mu_y0: expected a finite number >= 0, got -0.1"),
        ({"mu_y0": float("nan")}, "m.yaml: vehicle: mu_y0: expected a finite number >= 0"),
        ({"wheels": 4}, "m.yaml: vehicle: wheels: unknown vehicle parameter"),
    ],
)
def test_bad_mapping_names_the_field(mapping, message):
    with pytest.raises(VehicleParamsError) as info:
        VehicleParams.from_mapping(mapping, source="m.yaml: vehicle")
    assert str(info.value).startswith(message)


def test_not_a_mapping():
    with pytest.raises(VehicleParamsError, match="m.yaml: vehicle: expected a mapping"):
        VehicleParams.from_mapping([1, 2], source="m.yaml: vehicle")
