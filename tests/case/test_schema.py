"""The schema data and the generated reference."""

import math
from pathlib import Path

import pytest

from fvsph_cli.case import schema
from fvsph_cli.case.reference import reference_markdown
from fvsph_cli.case.schema import Array, Bounds, Derived, Key, Map, Table
from fvsph_cli.methods import METHODS

REFERENCE = Path(__file__).resolve().parents[2] / "docs" / "case-reference.md"


def _keys(table: Table):
    for node in list(table.keys) + [k for v in table.variants for k in v.keys]:
        if isinstance(node, Key):
            yield node
        else:
            yield from _keys(node if isinstance(node, Table) else node.item)


ALL_KEYS = list(_keys(schema.ROOT))


def test_reference_is_up_to_date():
    assert REFERENCE.read_text(encoding="utf-8") == reference_markdown(), (
        "regenerate with: python -m fvsph_cli.case.schema > docs/case-reference.md"
    )


def test_reference_mentions_every_key():
    text = reference_markdown()
    for key in ALL_KEYS:
        assert f"`{key.name}`" in text
    for heading in (
        "[domain]",
        "[materials.NAME]",
        "[[bodies]]",
        "[bodies.shape]",
        "[[detonators]]",
        "[solver.fvsph]",
        "[output]",
    ):
        assert f"## `{heading}`" in text


def test_every_key_is_documented():
    assert all(key.doc for key in ALL_KEYS)


@pytest.mark.parametrize("key", [k for k in ALL_KEYS if not k.required], ids=lambda k: k.name)
def test_concrete_defaults_satisfy_their_own_rules(key):
    if isinstance(key.default, Derived) or key.default is schema.OMIT:
        return
    values = key.default if isinstance(key.default, list) else [key.default]
    for value in values:
        if key.choices:
            assert value in key.choices
        if key.interval is not None:
            assert key.interval.contains(value)


def test_tags_list_their_variants():
    for table in (schema.SHAPE, schema.MATERIAL, schema.DETONATOR):
        tag = table.member(table.tag)
        assert tag.choices == tuple(v.name for v in table.variants)


def test_shapes_have_a_measure():
    for variant in schema.SHAPE_KINDS:
        assert variant.measure is not None
    assert schema.SHAPE.variant("segment").measure({"x0": 0.25, "x1": 1.0}) == 0.75


def test_presets_are_valid_materials():
    for values in schema.PRESETS.values():
        variant = schema.MATERIAL.variant(values["eos"])
        assert {k.name for k in variant.keys if k.required} <= set(values)


@pytest.mark.parametrize(
    ("text", "inside", "outside", "words"),
    [
        ("(0, 2]", [1e-300, 2.0], [0.0, 2.1], "in (0, 2]"),
        ("[0, inf)", [0.0, 1e300], [-1e-300], ">= 0"),
        ("(0, inf)", [1e-300], [0.0], "> 0"),
        ("[0.5, 5]", [0.5, 5.0], [0.49, 5.01], "in [0.5, 5]"),
        ("(0, 1e-2]", [1e-2], [0.011], "in (0, 0.01]"),
    ],
)
def test_bounds(text, inside, outside, words):
    bounds = Bounds.parse(text)
    assert all(bounds.contains(x) for x in inside)
    assert not any(bounds.contains(x) for x in outside)
    assert bounds.describe() == words


def test_bad_schema_definitions_are_caught():
    with pytest.raises(ValueError):
        Key("x", "complex")
    with pytest.raises(ValueError):
        Key("x", schema.FLOAT, bounds="0 < x")


def test_node_at():
    assert schema.node_at(["bodies", "0"]) is schema.BODY
    assert schema.node_at(["bodies", "0", "spacing"]).unit == "m"
    assert schema.node_at(["materials", "TNT", "D"]).unit == "m/s"
    assert schema.node_at(["solver", "fvsph"]) is METHODS["fvsph"].parameters
    assert schema.node_at(["materials", "water", "p_inf"]).unit == "Pa"
    assert schema.node_at(["detonators", "0", "normal"]).name == "normal"
    assert schema.node_at(["nope"]) is None
    assert schema.node_at(["solver", "cfl", "x"]) is None


def test_node_kinds():
    assert isinstance(schema.MATERIALS, Map)
    assert isinstance(schema.BODIES, Array) and schema.BODIES.required
    assert not schema.DETONATORS.required


def test_allowed_words():
    cfl = schema.SOLVER.member("cfl")
    assert cfl.allowed() == "float in (0, 2]"
    position = schema.DETONATOR.member("position")
    assert position.allowed(2) == "list of 2 floats"
    assert math.isinf(Bounds.parse("[1, inf)").hi)
