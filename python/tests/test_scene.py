"""`caking.Scene`: scenes from text, files and dicts with `caking check`'s messages, runs
equal to `caking run` bit for bit, callbacks, Ctrl-C, and the bridge network against the
bridge law itself."""

import csv
import json
import math
import os
import signal
import threading
import time
import tomllib

import numpy as np
import pytest

import caking

SMALL_REV = 100  # particles: a tensile test in about a second


def rev_text(count=SMALL_REV):
    text = caking.REV_TENSILE
    assert "count = 1000\n" in text
    return text.replace("count = 1000\n", f"count = {count}\n")


def read_series(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_series_equal(result, path):
    """Every cell of series.csv equals the run's series: numbers bit for bit (Rust writes
    the shortest text that reads back to the same float), empty cells where NaN."""
    header, rows = read_series(path)
    assert list(result.series.keys()) == header
    assert len(rows) == len(result.series["step"]) > 1
    for k, row in enumerate(rows):
        for name, cell in zip(header, row):
            got = result.series[name][k]
            if name == "phase":
                assert got == cell
            elif cell == "":
                assert math.isnan(got), (k, name)
            else:
                assert float(got) == float(cell), (k, name, got, cell)


def test_a_tensile_scene_equals_caking_run_bit_for_bit(cli, tmp_path):
    scene_file = tmp_path / "rev.toml"
    scene_file.write_text(rev_text())
    result = caking.Scene.from_file(scene_file).run()
    p = cli("run", scene_file, "--out", tmp_path / "out", "--quiet")
    assert p.returncode == 0, p.stderr
    assert_series_equal(result, tmp_path / "out" / "series.csv")
    want = json.loads((tmp_path / "out" / "tensile.json").read_text())
    got = result.tensile.summary
    assert set(got) == set(want)
    for key in want:
        if key != "wall_time_s":  # wall-clock time differs between any two runs
            assert got[key] == want[key], key
    assert result.tensile.strength == want["strength_pa"] > 0
    with open(tmp_path / "out" / "tensile.csv") as f:
        curve = list(csv.DictReader(f))
    assert len(curve) == len(result.tensile.curve["cross_section"])
    for k, row in enumerate(curve):
        assert float(row["cross_section_pa"]) == result.tensile.curve["cross_section"][k]
        assert int(row["bridges"]) == result.tensile.curve["bridges"][k]


def test_a_plain_scene_with_groups_equals_caking_run(cli, repo, tmp_path):
    scene_file = repo / "scenes" / "bridged-pair-pull.toml"
    result = caking.Scene.from_file(scene_file).run(threads=1)
    p = cli("run", scene_file, "--out", tmp_path / "out", "--quiet", "--threads", 1)
    assert p.returncode == 0, p.stderr
    assert_series_equal(result, tmp_path / "out" / "series.csv")
    assert result.tensile is None
    assert result.steps == 12000


def test_a_dict_scene_is_the_file_scene(repo):
    path = repo / "scenes" / "bridged-pair-pull.toml"
    from_file = caking.Scene.from_file(path).run()
    d = tomllib.loads(path.read_text())
    scene = caking.Scene.from_dict(d)
    assert "[capillary]" in scene.text
    from_dict = scene.run()
    for name, col in from_file.series.items():
        if name == "phase":
            assert list(col) == list(from_dict.series[name])
        else:
            assert np.array_equal(col, from_dict.series[name], equal_nan=True), name
    # The three ways in through Scene(x).
    assert caking.Scene(d).text == scene.text
    assert caking.Scene(str(path)).particles == 2
    assert caking.Scene(path.read_text()).particles == 2


def check_message(cli, path):
    p = cli("check", path)
    assert p.returncode == 2
    assert p.stderr.startswith("error: ")
    return p.stderr[len("error: ") :].strip()


@pytest.mark.parametrize(
    "change, key",
    [
        (("dt = 2.5e-9", "dt = -2.5e-9"), "simulation.dt"),
        (("porosity = 0.5", "porosity = 0.95"), "porosity"),
        (("law = \"toroidal\"", "law = \"toroidl\""), "toroidl"),
        (("stiffness = 100.0", "stifness = 100.0"), "stifness"),
        (("velocity = 0.1 ", "velocity = -0.1 "), "velocity"),
    ],
)
def test_scene_errors_are_caking_checks_messages(change, key, cli, tmp_path):
    text = rev_text()
    assert change[0] in text
    bad = text.replace(change[0], change[1], 1)
    path = tmp_path / "bad.toml"
    path.write_text(bad)
    want = check_message(cli, path)
    assert key in want
    with pytest.raises(caking.SceneError) as e:
        caking.Scene.from_file(path)
    assert str(e.value) == want
    with pytest.raises(caking.SceneError) as e:
        caking.Scene.from_toml(bad, name=str(path), directory=str(tmp_path))
    assert str(e.value) == want
    assert isinstance(e.value, ValueError)


def test_dict_errors_name_the_key():
    d = tomllib.loads(rev_text())
    d["simulation"]["dt"] = -1.0
    with pytest.raises(caking.SceneError, match="simulation.dt"):
        caking.Scene.from_dict(d)
    d = tomllib.loads(rev_text())
    d["contact"]["stiffness"] = None
    with pytest.raises(ValueError, match=r"contact\.stiffness: None"):
        caking.Scene.from_dict(d)
    d = tomllib.loads(rev_text())
    d["contact"]["stiffness"] = {1, 2}
    with pytest.raises(ValueError, match=r"contact\.stiffness: \{1, 2\} of type set has no TOML form"):
        caking.Scene.from_dict(d)
    with pytest.raises(caking.SceneError, match="<dict>"):
        caking.Scene.from_dict({"simulation": {"dt": 1e-9}})
    with pytest.raises(caking.SceneError, match="cannot read"):
        caking.Scene.from_file("no-such-scene.toml")


def test_numpy_numbers_in_a_dict_are_numbers():
    d = tomllib.loads(rev_text())
    d["particles"]["packing"]["count"] = np.int64(SMALL_REV)
    d["particles"]["packing"]["radius"] = np.float32(2.0e-6)
    scene = caking.Scene.from_dict(d)
    assert scene.particles == SMALL_REV
    packing = tomllib.loads(scene.text)["particles"]["packing"]
    assert packing["count"] == SMALL_REV
    assert packing["radius"] == float(np.float32(2.0e-6))


def test_callbacks_see_every_sample_and_row():
    samples, rows = [], []
    result = caking.Scene.from_toml(rev_text()).run(on_sample=samples.append, on_series=rows.append)
    curve = result.tensile.curve
    assert len(samples) == len(curve["cross_section"])
    assert [s["cross_section"] for s in samples] == list(curve["cross_section"])
    assert len(rows) == len(result.series["step"])
    assert [r["phase"] for r in rows] == list(result.series["phase"])
    assert [r["stress_zz_pa"] for r in rows] == list(result.series["stress_zz_pa"])


class Enough(Exception):
    pass


def test_an_exception_in_a_callback_stops_the_run_and_is_raised():
    calls = []

    def stop_at_third(sample):
        calls.append(sample)
        if len(calls) == 3:
            raise Enough("three samples")

    with pytest.raises(Enough, match="three samples"):
        caking.Scene.from_toml(rev_text()).run(on_sample=stop_at_third)
    assert len(calls) == 3

    first = []

    def stop_at_first(sample):
        first.append(sample)
        raise Enough("first sample")

    with pytest.raises(Enough, match="first sample"):
        caking.Scene.from_toml(rev_text()).run(on_sample=stop_at_first)
    assert len(first) == 1  # no call after the one that raised

    def bad_row(row):
        raise Enough("row")

    with pytest.raises(Enough, match="row"):
        caking.Scene.from_toml(rev_text()).run(on_series=bad_row)


def test_ctrl_c_stops_a_run(repo):
    text = (repo / "scenes" / "bridged-pair-pull.toml").read_text().replace("steps = 12000", "steps = 100000000")
    scene = caking.Scene.from_toml(text)
    # Python's own Ctrl-C handler, as in an interactive session: a process started in the
    # background by a non-interactive shell (as a CI script may be) inherits SIGINT ignored,
    # and Python then installs no handler, so no KeyboardInterrupt could come.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    try:
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            scene.run()
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    # 1e8 steps take minutes; the stop came at the next check after the signal.
    assert time.monotonic() - start < 30


def test_the_gil_is_released_while_the_engine_steps():
    scene = caking.Scene.from_toml(rev_text())
    done = threading.Event()
    count = [0]

    def spin():
        while not done.is_set():
            count[0] += 1

    worker = threading.Thread(target=spin)
    worker.start()
    try:
        start = time.monotonic()
        scene.run()
        seconds = time.monotonic() - start
    finally:
        done.set()
        worker.join()
    # Holding the GIL through the run would leave the thread no turn (no bytecode runs on
    # this thread meanwhile); released, it counts freely: at least 1e5 a second.
    assert seconds > 0.1
    assert count[0] > 1e5 * seconds


def test_bad_run_arguments():
    scene = caking.Scene.from_toml(rev_text())
    with pytest.raises(ValueError, match="threads"):
        scene.run(threads=0)
    with pytest.raises(ValueError, match="on_sample must be callable"):
        scene.run(on_sample=3)


def test_the_bridge_network_is_the_law_at_each_bridge():
    result = caking.Scene.from_toml(rev_text()).run()
    b = result.bridges
    m = len(b["forces"])
    assert m > 0 and b["pairs"].shape == (m, 2)
    last = {k: v[-1] for k, v in result.series.items()}
    assert m == last["bridges"]
    # The same sum, in the same order, as the series' liquid column.
    total = 0.0
    for v in b["volumes"]:
        total += v
    assert total == last["liquid_in_bridges_m3"]
    radii = result.particles["radii"]
    assert (radii[b["pairs"][:, 0]] == radii[b["pairs"][:, 1]]).all()
    # Each bridge's force against the toroidal law evaluated here for its gap and volume
    # (the scene's law, gamma 0.072, theta 0). Tolerance 1e-6 relative: the engine evaluates
    # the law's prepared interpolant, built to that bound (caking-capillary's BUILD_TOLERANCE).
    # An overlapping pair's bridge is evaluated at gap 0 (the engine's rule, bridges.rs).
    gaps = np.maximum(b["gaps"], 0.0)
    want = caking.bridge("toroidal", radii[b["pairs"][:, 0]], gaps, volume=b["volumes"], surface_tension=0.072)
    live = want.exists
    assert live.sum() >= 0.9 * m
    np.testing.assert_allclose(b["forces"][live], want.force[live], rtol=1e-6, atol=0)


def test_results_to_pandas_or_a_clear_import_error(monkeypatch):
    result = caking.Scene.from_toml(rev_text(60)).run()
    try:
        import pandas  # noqa: F401
    except ImportError:
        pass
    else:
        assert len(result.to_pandas()) == len(result.series["step"])
        assert len(result.tensile.to_pandas()) == len(result.tensile.curve["cross_section"])
        assert len(result.bridges_pandas()) == len(result.bridges["forces"])
    monkeypatch.setitem(__import__("sys").modules, "pandas", None)
    for f in [result.to_pandas, result.tensile.to_pandas, result.bridges_pandas]:
        with pytest.raises(ImportError, match="pip install pandas"):
            f()
