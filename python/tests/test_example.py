"""examples/fig7_point.py: its figure-7 point equals `caking tensile`'s tensile.json for the
same settings, bit for bit."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fig7_point.py"


@pytest.mark.parametrize("saturation", [0.0064, 0.0513])
def test_fig7_point_equals_caking_tensile(saturation, cli, tmp_path):
    args = ["--saturation", repr(saturation), "--particles", "200"]
    ours = tmp_path / "ours.json"
    p = subprocess.run([sys.executable, str(EXAMPLE), *args, "--json", str(ours)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    # The seed's law: figure 7's (caking tensile's own default is the exact bridge).
    q = cli("tensile", *args, "--law", "toroidal", "--out", tmp_path / "cli", "--quiet")
    assert q.returncode == 0, q.stderr
    got = json.loads(ours.read_text())
    want = json.loads((tmp_path / "cli" / "tensile.json").read_text())
    assert got["strength_pa"] == want["strength_pa"] > 0
    assert got["particles"] == 200
    for key in want:
        if key != "wall_time_s":  # wall-clock time differs between any two runs
            assert got[key] == want[key], key
    assert f"strength {want['strength_pa']:.6e} Pa" in p.stdout
