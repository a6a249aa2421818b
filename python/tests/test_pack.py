"""`caking.pack`: the same spheres and statistics as `caking pack` for the same request,
bit for bit, and bad input refused by name."""

import json

import numpy as np
import pytest

import caking

R = 2.285e-6


def read_csv(path):
    rows = [line for line in open(path) if not line.startswith("#")]
    assert rows[0].strip() == "x,y,z,radius"
    return np.array([[float(x) for x in r.split(",")] for r in rows[1:]])


def floats_equal(a, b, where=""):
    """Bit-equal nested values (JSON numbers against Python floats, lists, dicts)."""
    if isinstance(b, dict):
        for k, v in b.items():
            floats_equal(a[k], v, f"{where}.{k}")
    elif isinstance(b, list):
        a = list(a)
        assert len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b)):
            floats_equal(x, y, f"{where}[{k}]")
    elif b is None:
        assert a is None, where
    else:
        assert a == b, (where, a, b)


@pytest.mark.parametrize("args", [dict(radius=R), dict(psd="uniform:2e-6,3e-6")])
def test_pack_equals_caking_pack(args, cli_json, tmp_path):
    out = caking.pack(300, 0.5, seed=7, **args)
    csv = tmp_path / "p.csv"
    size = ["--radius", repr(R)] if "radius" in args else ["--psd", args["psd"]]
    want = cli_json("pack", "--n", 300, "--porosity", 0.5, *size, "--seed", 7, "--out", csv, "--format", "json")
    table = read_csv(csv)
    assert out.positions.shape == (300, 3)
    assert np.array_equal(out.positions, table[:, :3])
    assert np.array_equal(out.radii, table[:, 3])
    assert out.box_min == want["box_min"] and out.box_max == want["box_max"]
    assert out.periodic == want["periodic"]
    stats = dict(out.statistics)
    stats["gap_histogram"] = dict(stats["gap_histogram"], counts=list(stats["gap_histogram"]["counts"]))
    for key in ["count", "porosity", "mean_radius", "radius_range", "max_overlap", "contacts", "shells", "gap_histogram"]:
        floats_equal(stats[key], want[key], key)
    floats_equal(out.generation, want["generation"], "generation")


def test_pack_statistics_are_those_of_the_packing():
    out = caking.pack(200, 0.45, radius=R, seed=2)
    lengths = np.array(out.box_max) - np.array(out.box_min)
    solid = np.sum(4 / 3 * np.pi * out.radii**3)
    # Porosity from the box and the radii, written out here; tolerance: summation order, 1e-12.
    assert abs(out.statistics["porosity"] - (1 - solid / np.prod(lengths))) < 1e-12
    assert abs(out.statistics["porosity"] - 0.45) < 1e-4  # the generator's stated check (io.rs POROSITY_CHECK)
    assert (out.radii == R).all()


def test_same_seed_same_bits_other_seed_other_packing():
    a = caking.pack(100, 0.5, radius=R, seed=5)
    b = caking.pack(100, 0.5, radius=R, seed=5)
    c = caking.pack(100, 0.5, radius=R, seed=6)
    assert np.array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)


@pytest.mark.parametrize(
    "kwargs, named",
    [
        (dict(n=0, porosity=0.5, radius=R), "n"),
        (dict(n=-5, porosity=0.5, radius=R), "n must be a whole number"),
        (dict(n=2.5, porosity=0.5, radius=R), "n must be a whole number"),
        (dict(n=100, porosity=0.9, radius=R), "porosity"),
        (dict(n=100, porosity=float("nan"), radius=R), "porosity"),
        (dict(n=100, porosity="half", radius=R), "porosity"),
        (dict(n=100, porosity=0.5, radius=-1.0), "radius"),
        (dict(n=100, porosity=0.5), "radius"),
        (dict(n=100, porosity=0.5, psd="gauss:1,2"), "psd"),
        (dict(n=100, porosity=0.5, radius=R, seed=-1), "seed"),
        (dict(n=100, porosity=0.5, radius=R, periodic=(True, False)), "periodic"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(kwargs, named):
    with pytest.raises(ValueError) as e:
        caking.pack(**kwargs)
    assert named in str(e.value)


def test_packing_to_pandas():
    p = caking.pack(60, 0.5, radius=R, seed=1)
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pip install pandas"):
            p.to_pandas()
        return
    frame = p.to_pandas()
    assert list(frame.columns) == ["x", "y", "z", "radius"]
    assert len(frame) == 60
