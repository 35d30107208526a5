"""The one interface of the alternative formulations (alternatives.py): a registry that is the
parameter's choices, in order, each module with the names its package asks for."""

from types import SimpleNamespace

import pytest

from saltation.alternatives import Alternatives
from saltation.beds.bed_height_readings import READINGS
from saltation.flow.fluid_closures import CLOSURES as FLUID_CLOSURES
from saltation.grain_count_closures import CLOSURES as GRAIN_COUNTS
from saltation.parameters import FLUID_CLOSURES as FLUID_CHOICES
from saltation.parameters import GRAIN_COUNT_CLOSURES, IRREGULAR_BED_READINGS


def module(**names):
    return SimpleNamespace(__name__="planted", **names)


def test_a_registry_is_the_parameters_choices_in_order():
    assert tuple(FLUID_CLOSURES) == FLUID_CHOICES
    assert tuple(GRAIN_COUNTS) == GRAIN_COUNT_CLOSURES
    assert tuple(READINGS) == IRREGULAR_BED_READINGS


def test_an_unknown_value_names_the_parameter_and_its_choices():
    # arrange
    registry = Alternatives("fluid_closure", ("a", "b"), {"a": module(solve=1), "b": module(solve=2)}, names=("solve",))
    # act, assert
    with pytest.raises(ValueError, match=r"fluid_closure must be one of a, b, got 'c'"):
        registry["c"]


def test_a_module_missing_from_the_choices_or_out_of_order_is_refused_on_import():
    with pytest.raises(ImportError, match="differ from the parameter's choices"):
        Alternatives("p", ("a", "b"), {"b": module(), "a": module()}, names=())
    with pytest.raises(ImportError, match="differ from the parameter's choices"):
        Alternatives("p", ("a", "b"), {"a": module()}, names=())


def test_a_module_without_a_name_of_the_interface_is_refused_on_import():
    with pytest.raises(ImportError, match=r"p 'a' \(planted\) lacks solve"):
        Alternatives("p", ("a",), {"a": module(DESCRIPTION="x")}, names=("solve", "DESCRIPTION"))


def test_only_the_paper_grain_count_is_fixed_and_only_the_volume_averaged_flows_are_grain_aware():
    assert [name for name, m in GRAIN_COUNTS.items() if m.FIXED_COUNT] == ["fixed_mpm"]
    aware = [name for name, m in FLUID_CLOSURES.items() if m.GRAIN_AWARE]
    assert aware == [name for name, m in FLUID_CLOSURES.items() if hasattr(m, "mixing_length_law")]
    assert "prandtl_wall" not in aware
