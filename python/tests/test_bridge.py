"""`caking.bridge`: the closed-form laws against their formulas written out here from
docs/physics.md section 4, every law against `caking bridge --format json`, broadcasting,
and bad input raising ValueError by name."""

import math

import numpy as np
import pytest

import caking

R = 2.285e-6
GAMMA = 0.072


def particle_volume(r):
    return 4.0 / 3.0 * math.pi * r**3


def willett_rupture(r, v, theta):
    # physics.md section 4, Willett 2000: s_c/R = (1 + theta/2) [(V/R^3)^(1/3) + 0.1 (V/R^3)^(2/3)]
    q = v / r**3
    return r * (1 + theta / 2) * (q ** (1 / 3) + 0.1 * q ** (2 / 3))


def test_willett_analytic_is_its_formula_below_rupture_and_beyond_rupture_is_named():
    v_star = np.array([1e-4, 1e-3, 1e-2, 5e-2])[:, None]
    theta_deg = 20.0
    theta = math.radians(theta_deg)
    v = v_star * particle_volume(R)
    s_c = willett_rupture(R, v, theta)
    gaps = s_c * np.array([0.0, 0.1, 0.4, 0.8])
    out = caking.bridge("willett-analytic", R, gaps, volume_star=v_star, contact_angle=theta_deg, surface_tension=GAMMA)
    assert out.force.shape == (4, 4)
    assert out.exists.all()
    # physics.md section 4: F = 2 pi R gamma cos(theta) / (1 + 2.1 S + 10 S^2), S = (s/2)/sqrt(V/R).
    S = (gaps / 2) / np.sqrt(v / R)
    expected = 2 * math.pi * R * GAMMA * math.cos(theta) / (1 + 2.1 * S + 10 * S**2)
    # Tolerance: the same formula evaluated in another order (a few roundings), 1e-13 relative.
    np.testing.assert_allclose(out.force, expected, rtol=1e-13, atol=0)
    np.testing.assert_allclose(out.rupture_gap, np.broadcast_to(s_c, (4, 4)), rtol=1e-13, atol=0)
    beyond = caking.bridge("willett-analytic", R, s_c * 1.5, volume_star=v_star, contact_angle=theta_deg, surface_tension=GAMMA)
    assert not beyond.exists.any()
    assert list(beyond.reason.ravel()) == ["beyond-rupture"] * 4
    assert (beyond.force == 0).all()


def test_rabinovich_is_its_formula():
    theta = math.radians(10.0)
    v = 1e-3 * particle_volume(R)
    gaps = np.array([1e-3, 0.02, 0.1]) * R
    out = caking.bridge("rabinovich", R, gaps, volume=v, contact_angle=10.0, surface_tension=GAMMA)
    # physics.md section 4, Rabinovich 2005:
    # d_sp = (s/2)(-1 + sqrt(1 + 2V/(pi R s^2))), alpha = sqrt((s/R)(-1 + sqrt(1 + 2V/(pi R s^2)))),
    # F = 2 pi R gamma cos(theta) / (1 + s/(2 d_sp)) + 2 pi R gamma sin(alpha) sin(theta + alpha).
    root = np.sqrt(1 + 2 * v / (math.pi * R * gaps**2))
    d_sp = (gaps / 2) * (-1 + root)
    alpha = np.sqrt((gaps / R) * (-1 + root))
    expected = 2 * math.pi * R * GAMMA * math.cos(theta) / (1 + gaps / (2 * d_sp)) + 2 * math.pi * R * GAMMA * np.sin(
        alpha
    ) * np.sin(theta + alpha)
    assert out.exists.all()
    # Tolerance: the formula in another order; 1 - sqrt(...) loses a few digits at small s, 1e-11.
    np.testing.assert_allclose(out.force, expected, rtol=1e-11, atol=0)


def test_no_liquid_is_a_reason_not_a_zero_force_by_accident():
    out = caking.bridge("toroidal", R, 0.0, volume=0.0)
    assert not out.exists
    assert out.reason[()] == "no-liquid"
    assert out.force[()] == 0.0


def same(a, b):
    """Bit-equal floats; None (JSON null) against NaN (no value)."""
    if b is None:
        return math.isnan(a)
    return float(a) == float(b)


@pytest.mark.parametrize("model", caking.laws())
def test_every_law_equals_caking_bridge_json_bit_for_bit(model, cli_json):
    v_star = np.array([[1e-3], [2e-2]])
    gap_star = np.array([0.0, 0.05, 0.3])
    theta, gamma = 25.0, 0.0728
    out = caking.bridge(model, R, gap_star * R, volume_star=v_star, contact_angle=theta, surface_tension=gamma)
    assert out.force.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            want = cli_json(
                "bridge",
                "--model", model,
                "--radius", repr(R),
                "--gap", repr(float(gap_star[j] * R)),
                "--volume-star", repr(float(v_star[i, 0])),
                "--theta", repr(theta),
                "--gamma", repr(gamma),
                "--format", "json",
            )  # fmt: skip
            assert out.model == want["model"]
            assert bool(out.exists[i, j]) == want["exists"]
            assert out.reason[i, j] == want["no_bridge_reason"]
            for name in ["force", "force_star", "force_willett", "volume", "volume_star", "filling_angle_deg", "suction", "rupture_gap"]:
                got = getattr(out, name)[i, j]
                assert same(got, want[name]), (model, i, j, name, got, want[name])


@pytest.mark.parametrize(
    "kwargs, named",
    [
        (dict(model="nope", radius=R, gap=0.0, volume_star=1e-3), "model"),
        (dict(model="toroidal", radius=-1.0, gap=0.0, volume_star=1e-3), "radius"),
        (dict(model="toroidal", radius=[R, 2e4], gap=0.0, volume_star=1e-3), "radius[1]"),
        (dict(model="toroidal", radius=R, gap=[0.0, float("nan")], volume_star=1e-3), "gap[1]"),
        (dict(model="toroidal", radius=R, gap=-1e-9, volume_star=1e-3), "gap"),
        (dict(model="toroidal", radius=R, gap=0.0, volume=-1e-20), "volume"),
        (dict(model="toroidal", radius=R, gap=0.0, volume_star=float("inf")), "volume_star"),
        (dict(model="toroidal", radius=R, gap=0.0, volume_star=1e-3, contact_angle=90.0), "contact_angle"),
        (dict(model="toroidal", radius=R, gap=0.0, volume_star=1e-3, surface_tension=0.0), "surface_tension"),
        (dict(model="toroidal", radius="big", gap=0.0, volume_star=1e-3), "radius"),
        (dict(model="toroidal", radius=R, gap=0.0), "volume"),
        (dict(model="toroidal", radius=R, gap=0.0, volume=1e-20, volume_star=1e-3), "volume"),
        (dict(model="toroidal", radius=[R, R], gap=[0.0, 0.0, 0.0], volume_star=1e-3), "shapes"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(kwargs, named):
    with pytest.raises(ValueError) as e:
        caking.bridge(**kwargs)
    assert named in str(e.value)


def test_the_value_as_given_is_in_the_message():
    with pytest.raises(ValueError, match=r"radius must be from 1e-12 to 1e3 m, got -2e-06"):
        caking.bridge("toroidal", -2e-6, 0.0, volume_star=1e-3)
    with pytest.raises(ValueError, match=r"gap\[1\] must be a finite non-negative number, got -1e-09"):
        caking.bridge("toroidal", R, [0.0, -1e-9], volume_star=1e-3)


def test_to_pandas_one_row_per_bridge_or_a_clear_import_error(monkeypatch):
    out = caking.bridge("washino", R, np.linspace(0, 0.2, 5) * R, volume_star=1e-3)
    try:
        import pandas  # noqa: F401
    except ImportError:
        pass
    else:
        frame = out.to_pandas()
        assert len(frame) == 5
        assert list(frame["force"]) == list(out.force)
    monkeypatch.setitem(__import__("sys").modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas"):
        out.to_pandas()
