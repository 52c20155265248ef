"""The named parameter spec and the immutable layout."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dwbopt.errors import LinkageError
from dwbopt.model import kinematics as km
from dwbopt.model.checks import check_linkage
from dwbopt.model.parameters import AXES, BUSHED_PICKUPS, CORNER, POINT_NAMES, SETTINGS


def test_every_field_has_its_own_slice():
    covered = np.zeros(CORNER.size, dtype=int)
    for f in CORNER.fields:
        covered[f.slice] += 1
    assert (covered == 1).all()
    design = sum(f.size for f in CORNER.design_fields())
    assert design == 3 * len(POINT_NAMES) + 4
    rates = 2 * len(BUSHED_PICKUPS)       # each bushing's radial and axial rate
    assert CORNER.size == design + sum(size for _, size, _, _ in SETTINGS) + rates
    assert sum(f.kind == "rate" for f in CORNER.fields) == rates


def test_the_model_reads_points_and_wheel_data_by_name(offset):
    p = offset.params()
    for name in offset.hardpoints:
        np.testing.assert_array_equal(km.hardpoint(p, name), offset.hardpoints[name])
        for i, axis in enumerate(AXES):
            assert p[CORNER.index(f"{name}.{axis}")] == offset.hardpoints[name][i]
    assert km.spindle_length(p) == offset.spindle_length
    assert km.static_camber(p) == pytest.approx(math.radians(offset.static_camber))
    assert km.static_toe(p) == pytest.approx(math.radians(offset.static_toe))
    assert km.tire_radius(p) == offset.tire_radius
    assert CORNER.unpack(p)["tire_radius"] == offset.tire_radius


def test_a_layout_cannot_be_changed_in_place(offset):
    with pytest.raises(Exception):  # noqa: B017 - frozen dataclass: FrozenInstanceError
        offset.name = "other"
    with pytest.raises(TypeError):
        offset.hardpoints["tie_rod_inner"] = np.zeros(3)
    with pytest.raises(ValueError):
        offset.hardpoints["tie_rod_inner"][2] = 0.0


def test_changed_layouts_are_new_values(offset):
    moved = offset.with_coordinates({"tie_rod_inner.z": -20.0, "damper_body": [1, 2, 3]})
    assert moved.coordinate("tie_rod_inner.z") == -20.0
    assert moved.hardpoints["damper_body"].tolist() == [1, 2, 3]
    assert offset.coordinate("tie_rod_inner.z") == -29.5
    assert moved != offset
    assert offset.with_params(offset.params()) == offset
    same = offset.with_params(moved.params())
    assert same == moved.replace(name=offset.name)


def test_linkage_checks_name_the_point(offset):
    bad = offset.with_coordinates({"lower_front_pivot": offset.hardpoints["lower_rear_pivot"]})
    with pytest.raises(LinkageError) as err:
        check_linkage(bad)
    assert err.value.point == "lower_rear_pivot" and "pivots coincide" in err.value.reason
