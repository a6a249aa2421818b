"""Campaigns from Python against ``caking campaign run``: a tiny campaign (four runs of a
60-particle REV) run on a dask.distributed LocalCluster of two worker processes gives the
local executor's results.csv and points.csv byte for byte, and the same files in every run
folder; a rerun skips the complete runs; the folder's lock is the binary's.
"""

import hashlib
import json
import os
import subprocess

import pytest

import caking

# The CLI tests' tiny campaign (crates/caking-cli/tests/common/mod.rs: TINY_CAMPAIGN).
TINY = """[campaign]
base = "seed"
mean_over = ["particles.packing.seed"]

[set]
"particles.packing.count" = 60
"phase[tensile].velocity" = 0.3
"phase[tensile].displacement_radii" = 0.1
"output.checkpoint_every" = 100

[[sweep]]
key = "phase[distribute_liquid].saturation"
values = [1, 2]
times = 0.0064

[[sweep]]
key = "particles.packing.seed"
values = [3, 4]
"""

# Files of a run folder that must be the same bytes whichever executor wrote them (the
# manifest names the scene by its absolute path, and tensile.json holds the run's wall time:
# those two are compared without that field).
SAME = ["scene.toml", "series.csv", "tensile.csv", "tensile.svg", "checkpoint.txt", "log.txt"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    d = tmp_path_factory.mktemp("campaign")
    path = d / "tiny.toml"
    path.write_text(TINY)
    return path


@pytest.fixture(scope="module")
def by_cli(tiny, caking_bin):
    out = tiny.parent / "cli"
    p = subprocess.run(
        [str(caking_bin), "campaign", "run", str(tiny), "--out", str(out), "--jobs", "2", "--quiet"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    return out


def without(folder, name, key):
    m = json.loads((folder / name).read_text())
    m.pop(key)
    return m


def test_runs_are_the_binarys_run_folders(tiny, by_cli):
    runs = caking.Campaign(tiny).runs()
    assert [r.number for r in runs] == [1, 2, 3, 4]
    assert sorted(r.id for r in runs) == sorted(os.listdir(by_cli / "runs"))
    for r in runs:
        assert hashlib.sha256(r.scene.encode()).hexdigest() == r.hash
        assert r.id == r.hash[:16]
        assert (by_cli / "runs" / r.id / "scene.toml").read_text() == r.scene
        assert set(r.values) == {"phase[distribute_liquid].saturation", "particles.packing.seed"}
    assert runs[0].values["particles.packing.seed"] == 3
    assert runs[1].values["particles.packing.seed"] == 4


def test_dask_gives_the_local_executors_bytes_and_a_rerun_skips(tiny, by_cli):
    import distributed  # .ci/python installs it: a missing dask fails here, it does not skip
    out = tiny.parent / "dask"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster:
        with distributed.Client(cluster) as client:
            result = caking.Campaign(tiny).run(out, client=client)
            assert result.skipped == 0 and sorted(result.ran) == [1, 2, 3, 4]
            for name in ["results.csv", "points.csv"]:
                assert (out / name).read_bytes() == (by_cli / name).read_bytes(), name
            assert (out / "strength.svg").is_file()
            for run in os.listdir(by_cli / "runs"):
                a, b = by_cli / "runs" / run, out / "runs" / run
                assert sorted(os.listdir(a)) == sorted(os.listdir(b)), run
                for name in SAME:
                    assert (a / name).read_bytes() == (b / name).read_bytes(), f"{run}/{name}"
                assert without(a, "manifest.json", "scene") == without(b, "manifest.json", "scene")
                assert without(a, "tensile.json", "wall_time_s") == without(b, "tensile.json", "wall_time_s")
                assert json.loads((b / "manifest.json").read_text())["status"] == "complete"
            stamps = {r: (out / "runs" / r / "manifest.json").stat().st_mtime_ns for r in os.listdir(out / "runs")}
            again = caking.campaign_run(tiny, out, client=client)
            assert again.skipped == 4 and again.ran == []
            assert stamps == {r: (out / "runs" / r / "manifest.json").stat().st_mtime_ns for r in stamps}
            assert (out / "results.csv").read_bytes() == (by_cli / "results.csv").read_bytes()


def test_a_campaign_folder_is_one_runs_at_a_time(tiny, by_cli, caking_bin):
    # The Python lock against the binary, and the binary's folder against a Python run.
    out = tiny.parent / "locked"
    lock = caking._caking.CampaignLock(str(out))
    try:
        p = subprocess.run(
            [str(caking_bin), "campaign", "run", str(tiny), "--out", str(out), "--quiet"],
            capture_output=True,
            text=True,
        )
        assert p.returncode == 1, p.stdout + p.stderr
        assert f"pid {os.getpid()} on host" in p.stderr and str(out.resolve()) in p.stderr, p.stderr
        with pytest.raises(RuntimeError, match=f"pid {os.getpid()} on host"):
            caking.Campaign(tiny).run(out)
        assert not (out / "runs").exists()
    finally:
        lock.release()
    # Released: the folder runs (here, in this process), resuming nothing, skipping nothing.
    result = caking.Campaign(tiny).run(out)
    assert result.skipped == 0 and len(result.ran) == 4
    assert (out / "results.csv").read_bytes() == (by_cli / "results.csv").read_bytes()


def test_bad_campaigns_are_refused_by_key(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(TINY.replace('values = [3, 4]', 'values = "three"'))
    # The message names the file, the line and the value as typed (the library's own).
    with pytest.raises(ValueError, match=r'bad\.toml:18: .*"three"'):
        caking.Campaign(path)
    with pytest.raises(ValueError, match="cannot read"):
        caking.Campaign(tmp_path / "missing.toml")


def test_without_dask_a_client_run_says_what_to_install(tiny, monkeypatch):
    import builtins

    real = builtins.__import__

    def no_dask(name, *args, **kwargs):
        if name == "distributed" or name.startswith("distributed.") or name.startswith("dask"):
            raise ImportError(f"No module named {name!r}")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_dask)
    with pytest.raises(ImportError, match=r"pip install 'dask\[distributed\]'"):
        caking.Campaign(tiny).run(tiny.parent / "never", client=object())
    assert not (tiny.parent / "never").exists()
