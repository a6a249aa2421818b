"""One point of the seed's figure 7: the tensile strength of the seed's REV at one
saturation, on a small REV so that it runs in seconds.

The scene is the one `caking tensile` runs (the built-in scenes/rev-tensile.toml,
``caking.REV_TENSILE``) with the same options applied, so

    python examples/fig7_point.py --saturation 0.0064 --particles 200

prints the strength that

    caking tensile --law toroidal --saturation 0.0064 --particles 200

writes to tensile.json, bit for bit (tests/test_example.py checks it). The seed's REV has
10 000 particles pulled at 1e-4 m/s; figure 7 spans saturations 0.0064 to 0.1283.
"""

import argparse
import json
import sys
import tomllib

import caking


def scene(saturation, particles, velocity=None, seed=None):
    """The built-in REV scene with `caking tensile`'s options applied, as a dict."""
    d = tomllib.loads(caking.REV_TENSILE)
    d["particles"]["packing"]["count"] = particles
    if seed is not None:
        d["particles"]["packing"]["seed"] = seed
    liquid = next(p for p in d["phase"] if p["kind"] == "distribute_liquid")
    liquid.pop("humidity", None)
    liquid["saturation"] = saturation
    if velocity is not None:
        next(p for p in d["phase"] if p["kind"] == "tensile")["velocity"] = velocity
    return d


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--saturation", type=float, default=0.0064, help="liquid / pore volume (default 0.0064)")
    parser.add_argument("--particles", type=int, default=200, help="REV size (default 200; the seed: 10000)")
    parser.add_argument("--velocity", type=float, help="top-layer speed [m/s] (default: the scene's, 0.1)")
    parser.add_argument("--seed", type=int, help="packing seed (default: the scene's, 1)")
    parser.add_argument("--json", help="write the strength summary (tensile.json's keys) here")
    args = parser.parse_args(argv)
    s = caking.Scene.from_dict(scene(args.saturation, args.particles, args.velocity, args.seed), name="fig7_point")
    peak = [0.0]

    def show(sample):
        if sample["cross_section"] > peak[0]:
            peak[0] = sample["cross_section"]
        print(f"\r  u/R = {sample['displacement_ratio']:.3f}  peak so far {peak[0] / 1e3:.3f} kPa", end="", file=sys.stderr)

    result = s.run(on_sample=show)
    print(file=sys.stderr)
    summary = result.tensile.summary
    print(
        f"saturation {args.saturation}: strength {summary['strength_pa']:.6e} Pa at {summary['peak_displacement_ratio']:.4f} R, "
        f"k = {summary['coordination_at_peak']:.3f}, {summary['particles']} particles"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=2)
    return result


if __name__ == "__main__":
    main()
