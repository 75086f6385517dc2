"""Printed and physical variants of the papers' laws (issue 13, shearer.models.variants):
the table of laws, the overrides of a variant specification, and each law's two
readings in the models' stiffnesses."""

import math

import pytest

from shearer.config.loader import load_config
from shearer.contact.lift_cylinder import stiffness_at_angle
from shearer.contact.tie_rod import axial_stiffness, bending_stiffness
from shearer.errors import ConfigError
from shearer.models.registry import get_model
from shearer.models.traction_swing.config import TractionSwingConfig
from shearer.models.traction_swing.model import TractionSwing
from shearer.models.variants import LAWS, laws, variant_overrides
from shearer.models.vertical_pitch.config import VerticalPitchConfig
from shearer.models.vertical_pitch.model import VerticalPitch


def test_every_law_has_a_key_with_both_readings_and_the_preset_is_physical():
    for law in LAWS:
        assert law.printed != law.physical and law.citation[:3] in ("000", "001")
        for name in law.models:
            model = get_model(name)
            loaded = model.load()
            assert law.key in loaded.params, (law.name, name)
            assert loaded.params[law.key].value == law.physical  # physical by default
            assert loaded.params[law.key].provenance != "default"  # the preset says why
            printed = model.load(overrides={law.key: law.printed})
            assert printed.params[law.key].value == law.printed


def test_variant_specifications():
    assert variant_overrides("traction-swing", "") == {}
    assert variant_overrides("traction-swing", "physical") == {}
    assert variant_overrides("traction-swing", "printed") == {
        "cylinder.variant": "printed", "tie_rods.form": "bending"}
    assert variant_overrides("traction-swing", "tie_rods=printed+lift_cylinder=physical") == {
        "tie_rods.form": "bending", "cylinder.variant": "physical"}
    assert variant_overrides("vertical-pitch", "printed") == {"vertical.tie_bar_form": "bending"}
    assert [x.name for x in laws("cutting-arm")] == []
    for model, spec, message in (("traction-swing", "tie_bars=printed", "not a law of"),
                                 ("traction-swing", "lift_cylinder=literal", "expected LAW"),
                                 ("traction-swing", "lift_cylinder", "expected LAW"),
                                 ("cutting-arm", "printed", "no printed variant")):
        with pytest.raises(ConfigError, match=message):
            variant_overrides(model, spec)


def _ts(**over):
    return TractionSwing(load_config(TractionSwingConfig, preset="mg500-1130wd",
                                     overrides=over).settings)


def test_lift_cylinder_variants_in_the_model():
    """physical: the two-chamber stiffness at the lift angles; printed: 000 Eq. (13) as
    printed (N/m^4 read as N/m), about 1e10 N/m at the front arm's 27 deg."""
    phys, printed = _ts(), _ts(**{"cylinder.variant": "printed"})
    op = phys.config.operation
    for model, form in ((phys, "two_chamber"), (printed, "printed")):
        p = model.parameters()
        assert p.k_qtx == stiffness_at_angle(op.front_lift_angle, model.cylinder(), form)
        assert p.k_htx == stiffness_at_angle(op.rear_lift_angle, model.cylinder(), form)
    at_700 = _ts(**{"cylinder.variant": "printed", "cylinder.bulk_modulus": "700 MPa"})
    assert at_700.parameters().k_qtx == pytest.approx(1.188e10, rel=1e-3)  # the doc's value
    assert printed.parameters().k_qtx / phys.parameters().k_qtx > 50


def test_tie_rod_variants_in_both_models():
    """000 Eq. (16)-(19) and 001 Eq. (5)-(8) print 3 E I / l^3; the physical reading is
    E A / l (a rod in tension)."""
    d, E = 0.056, 2.1e11
    I, A = math.pi * d**4 / 64, math.pi * d**2 / 4
    for printed, law in ((False, axial_stiffness), (True, bending_stiffness)):
        ts = _ts(**({"tie_rods.form": "bending"} if printed else {}))
        over = {"vertical.tie_bar_form": "bending"} if printed else {}
        vp = VerticalPitch(load_config(VerticalPitchConfig, preset="mg500-1130wd",
                                       overrides=over).settings)
        arg = I if printed else A
        assert ts.parameters().k_ckx == pytest.approx(law(E, arg, 3.46), rel=1e-12)
        assert vp.parameters().k_cms == pytest.approx(law(E, arg, 6.08), rel=1e-12)


def test_printed_tie_rods_leave_a_mechanism():
    """With the printed 3.6e3-7.3e3 N/m rods the rear haulage unit yaws with its sliding
    supporting unit restrained by nothing else: the drum load pushes it away, and the
    model says so instead of returning a state kilometres off."""
    from shearer.models.equilibrium import EquilibriumError

    with pytest.raises(EquilibriumError, match="mechanism"):
        _ts(**{"tie_rods.form": "bending"}).equilibrium()


def test_printed_tie_bars_cannot_carry_the_body():
    """001 Eq. (5)-(8) as printed (3EI/l^3): the 19.3 t body hangs on the tie bars alone,
    79 kN/m together, and would sag metres: no static equilibrium within 1 m or rad."""
    from shearer.models.equilibrium import EquilibriumError

    vp = VerticalPitch(load_config(VerticalPitchConfig, preset="mg500-1130wd", overrides={
        "vertical.tie_bar_form": "bending"}).settings)
    with pytest.raises(EquilibriumError, match="runs away"):
        vp.equilibrium()
