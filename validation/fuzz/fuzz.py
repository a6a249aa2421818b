#!/usr/bin/env python3
"""Hostile-input fuzz run of the `caking` binary: one change at a time to valid command lines,
scene files and packing CSVs, each run in a folder of its own, classified by outcome.

    python3 validation/fuzz/fuzz.py target/release/caking [--out target/fuzz] [--seed 1]

Every run's folder first holds a sentinel file and, for commands that write, an earlier output;
the run is classified as
  panic      a Rust panic, a signal, or exit code 101
  hang       ran past the time limit on a value that must be refused
  data-loss  a refused run changed or removed a file that was there, or left a new one
  silent     exit 0 on a value that must be refused (NaN, infinity, text, a count that is
             not a whole number, or a value outside the rule the key's doc states), or a
             periodic packing shifted by one period gives other pairs than the original
  handled    refused (exit 2) with a message that names the flag or key changed
  unclear    refused, but the message does not name the flag or key
  accepted   exit 0 on a value that may be valid (listed in the report for review)
  slow       ran past the time limit on a value that may be valid
Results go to OUT/results.csv (one row per input) and OUT/summary.txt (counts per class).
"""
import argparse
import csv
import hashlib
import os
import random
import re
import resource
import shutil
import subprocess
import sys
import tomllib

LIMIT_S = 20
MUST_REFUSE = ["nan", "inf", "-inf", "NaN", "x", "", "1e999", "--", "0x10"]
MAYBE = ["0", "-1", "-0", "1e-300", "1e300", "1e-9", "2", "1.5", " 5", "18446744073709551616"]
COUNT_BAD = ["-1", "1.5", " 5", "5 ", "1e3", "18446744073709551616", "0x10"]

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def limit_memory():
    gib = 4 * 1024**3
    resource.setrlimit(resource.RLIMIT_AS, (gib, gib))
    os.nice(5)


def snapshot(folder):
    out = {}
    for dirpath, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(dirpath, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, folder)] = hashlib.sha256(fh.read()).hexdigest()
    return out


def run(binary, args, folder):
    try:
        p = subprocess.run([binary] + args, cwd=folder, capture_output=True, text=True,
                           timeout=LIMIT_S, preexec_fn=limit_memory)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return None, "", ""


def classify(rc, err, named, must_refuse, before, after):
    if rc is None:
        return "hang" if must_refuse else "slow"
    if rc == 101 or rc < 0 or "panicked at" in err:
        return "panic"
    if rc != 0:
        changed = {k for k in before if after.get(k) != before[k]}
        new = set(after) - set(before)
        if changed or new:
            return "data-loss"
        return "handled" if any(n in err for n in named) else "unclear"
    return "silent" if must_refuse else "accepted"


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        if isinstance(v, float):
            if v != v:
                return "nan"
            if v in (float("inf"), float("-inf")):
                return "inf" if v > 0 else "-inf"
            return repr(v)
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise TypeError(v)


def to_toml(doc, prefix=""):
    lines, tables, arrays = [], [], []
    for k, v in doc.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            arrays.append((k, v))
        else:
            lines.append(f"{k} = {toml_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in tables:
        name = f"{prefix}{k}"
        out += f"\n[{name}]\n" + to_toml(v, name + ".")
    for k, v in arrays:
        for t in v:
            out += f"\n[[{prefix}{k}]]\n" + to_toml(t, f"{prefix}{k}.")
    return out


def leaves(doc, path=()):
    for k, v in doc.items():
        if isinstance(v, dict):
            yield from leaves(v, path + (k,))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, t in enumerate(v):
                yield from leaves(t, path + (k, i))
        else:
            yield path + (k,), v


def set_leaf(doc, path, value):
    here = doc
    for p in path[:-1]:
        here = here[p]
    if value is None:
        del here[path[-1]]
    else:
        here[path[-1]] = value


def key_names(path):
    """The names a message may use for a scene key: `phase[2].max_time`, `simulation.dt`."""
    parts, names = [], []
    for p in path:
        if isinstance(p, int):
            parts[-1] = f"{parts[-1]}[{p + 1}]"
        else:
            parts.append(p)
    names.append(".".join(parts))
    names.append(str(path[-1]))
    return names


def help_flags(binary, sub):
    p = subprocess.run([binary, sub, "--help"], capture_output=True, text=True)
    return re.findall(r"--([a-z][a-z0-9-]*) <", p.stdout)


def cli_cases(binary):
    bases = {
        "bridge": ["bridge", "--radius", "2.285e-6", "--volume-star", "0.01", "--gap-star", "0.1"],
        "bridge-sweep": ["bridge", "--radius", "2.285e-6", "--volume-star", "0.01",
                         "--gap-star-from", "0", "--gap-star-to", "0.3", "--points", "5"],
        "pack": ["pack", "--n", "50", "--radius", "2.285e-6", "--porosity", "0.5", "--out", "p.csv"],
    }
    models = ["toroidal", "washino", "willett", "willett-numeric", "young-laplace", "tabulated",
              "lian", "mikami", "rabinovich", "gorge"]
    cases = []
    for m in models:
        for v in ["0", "1e-12", "1e-6", "0.5"]:
            cases.append((["bridge", "--model", m, "--radius", "2.285e-6", "--gap", "0",
                           "--volume-star", v], ["--volume-star", "--model"], False, "bridge-model"))
        cases.append((["bridge", "--model", m, "--radius", "2.285e-6", "--gap-star", "0.999",
                       "--volume-star", "0.01"], ["--gap", "--model"], False, "bridge-model"))
    for name, base in bases.items():
        sub = base[0]
        for flag in help_flags(binary, sub):
            if flag in ("out", "liggghts", "yade", "format", "model", "help"):
                continue
            count = flag in ("points", "n", "seed", "bins", "threads", "particles")
            # Flags that take words (axes, a size distribution): only numbers' rules apply.
            words = flag in ("periodic", "walls", "psd")
            values = (COUNT_BAD if count else []) + MUST_REFUSE + MAYBE
            for v in values:
                args = list(base)
                if f"--{flag}" in args:
                    i = args.index(f"--{flag}")
                    args[i + 1] = v
                else:
                    args += [f"--{flag}", v]
                must = not words and (v in MUST_REFUSE or (count and v in COUNT_BAD))
                cases.append((args, [f"--{flag}"], must, name))
    # Output collisions and what an output would replace.
    for args in (["pack", "--n", "50", "--radius", "2.285e-6", "--porosity", "0.5", "--out", "same",
                  "--liggghts", "same"],
                 ["pack", "--n", "50", "--radius", "2.285e-6", "--porosity", "0.5", "--out", "same",
                  "--yade", "./same"],
                 ["pack", "--n", "50", "--radius", "2.285e-6", "--porosity", "0.5", "--out", "."],
                 ["pack", "--n", "50", "--radius", "2.285e-6", "--porosity", "0.5", "--out", "sentinel/"]):
        cases.append((args, ["--out", "--liggghts", "--yade"], True, "outputs"))
    return cases


def scene_cases():
    cases = []
    for name in sorted(os.listdir(os.path.join(ROOT, "scenes"))):
        if not name.endswith(".toml"):
            continue
        with open(os.path.join(ROOT, "scenes", name), "rb") as fh:
            doc = tomllib.load(fh)
        for path, v in list(leaves(doc)):
            if isinstance(v, bool) or isinstance(v, str):
                # Any word names a group; elsewhere a word is a law, model or kind.
                values = [("nonsense", path[-1] != "name"), (1.5, True)]
            elif isinstance(v, (int, float)):
                values = [(float("nan"), True), (float("inf"), True), (-1.0, False), (0.0, False),
                          (1e300, False), ("x", True), (True, True)]
                if isinstance(v, int):
                    values += [(-1, False), (2**62, False)]
            elif isinstance(v, list):
                values = [([], True), ([float("nan")] * len(v), True), ([1.0] * (len(v) + 1), True)]
            else:
                continue
            for value, must in values:
                d = tomllib.loads(to_toml(doc))
                set_leaf(d, path, value)
                cases.append((name, d, key_names(path), must, toml_value(value)))
            d = tomllib.loads(to_toml(doc))
            set_leaf(d, path, None)
            cases.append((name, d, key_names(path), False, "(removed)"))
        d = tomllib.loads(to_toml(doc))
        d.setdefault("simulation", {})["bogus_key"] = 1
        cases.append((name, d, ["bogus_key"], True, "1"))
    return cases


def packing_csv(binary, folder):
    rc, _, err = run(binary, ["pack", "--n", "60", "--radius", "2.285e-6", "--porosity", "0.5",
                              "--out", "base.csv"], folder)
    if rc != 0:
        sys.exit(f"pack failed: {err}")
    with open(os.path.join(folder, "base.csv")) as fh:
        return fh.read()


def csv_cases(base):
    head = [l for l in base.splitlines() if l.startswith("#") or not l[:1].isdigit() and not l[:1] == "-"]
    rows = [l for l in base.splitlines() if l not in head]
    box = re.search(r"box_max = (\S+)", base)
    side = float(box.group(1)) if box else None
    out = []

    def with_rows(r):
        return "\n".join(head + r) + "\n"

    for bad in ["NaN,1e-6,1e-6,2.285e-6", "inf,1e-6,1e-6,2.285e-6", "x,1e-6,1e-6,2.285e-6",
                "1e-6,1e-6,1e-6", "1e-6,1e-6,1e-6,2.285e-6,7", "1e-6,1e-6,1e-6,-2.285e-6",
                "1e-6,1e-6,1e-6,0", "1e-6,1e-6,1e-6,nan", ",,,", "1e-6;1e-6;1e-6;2.285e-6"]:
        for where in (0, len(rows) // 2, len(rows)):
            out.append((f"row {bad!r} at {where}", with_rows(rows[:where] + [bad] + rows[where:]), True))
    out.append(("empty file", "", True))
    out.append(("header only", with_rows([]), True))
    out.append(("duplicate sphere", with_rows(rows + rows[:1]), False))
    return out, head, rows, side


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--out", default=os.path.join(ROOT, "target", "fuzz"))
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    binary = os.path.abspath(a.binary)
    random.seed(a.seed)
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(a.out)
    results = []

    def one(kind, label, args, named, must, files):
        folder = os.path.join(a.out, f"case{len(results):04d}")
        os.makedirs(os.path.join(folder, "sentinel"))
        with open(os.path.join(folder, "sentinel", "keep.txt"), "w") as fh:
            fh.write("an earlier result\n")
        for rel, text in files.items():
            with open(os.path.join(folder, rel), "w") as fh:
                fh.write(text)
        for out_flag in ("--out", "--liggghts", "--yade"):
            if out_flag in args:
                target = os.path.join(folder, args[args.index(out_flag) + 1])
                if not os.path.exists(target) and not target.endswith("/"):
                    with open(target, "w") as fh:
                        fh.write("an earlier output\n")
        before = snapshot(folder)
        rc, out, err = run(binary, args, folder)
        after = snapshot(folder)
        cls = classify(rc, err, named, must, before, after)
        results.append({"class": cls, "kind": kind, "input": label, "rc": rc,
                         "message": (err.strip().splitlines() or [""])[-1][:200]})
        shutil.rmtree(folder, ignore_errors=True)
        return cls, out

    for args, named, must, kind in cli_cases(binary):
        one(kind, " ".join(repr(x) if x.strip() != x or x == "" else x for x in args), args, named,
            must, {})
    for name, doc, named, must, value in scene_cases():
        text = to_toml(doc)
        label = f"{name}: {named[0]} = {value}"
        files = {"scene.toml": text}
        if "particles" in doc and "file" in doc.get("particles", {}):
            src = os.path.join(ROOT, "scenes", doc["particles"]["file"])
            if os.path.exists(src):
                with open(src) as fh:
                    files[doc["particles"]["file"]] = fh.read()
        one("scene", label, ["check", "scene.toml"], named, must, files)
    scratch = os.path.join(a.out, "scratch")
    os.makedirs(scratch)
    base = packing_csv(binary, scratch)
    csvs, head, rows, side = csv_cases(base)
    scene = ("[simulation]\ndt = 1e-9\nsteps = 1\n\n[domain]\nperiodic = [true, true, true]\n\n"
             "[particles]\ndensity = 1500.0\nfile = \"p.csv\"\n\n[contact]\nmodel = \"linear\"\n"
             "stiffness = 100.0\n\n[capillary]\nlaw = \"toroidal\"\nvolume = 1e-19\n")
    for label, text, must in csvs:
        one("csv", label, ["check", "scene.toml"], ["p.csv:", "p.csv"], must,
            {"scene.toml": scene, "p.csv": text})
    # Periodic images: the same packing shifted by one period along x must give the same pairs.
    if side is not None:
        _, ref = one("periodic", "unshifted", ["check", "scene.toml"], [], False,
                     {"scene.toml": scene, "p.csv": base})
        for shift in (1, -1, 3):
            shifted = []
            for k, r in enumerate(rows):
                f = r.split(",")
                if k % 2 == 0:
                    f[0] = repr(float(f[0]) + shift * side)
                shifted.append(",".join(f))
            cls, out = one("periodic", f"every other sphere shifted by {shift} period(s) along x",
                           ["check", "scene.toml"], [], False,
                           {"scene.toml": scene, "p.csv": "\n".join(head + shifted) + "\n"})
            pairs = lambda t: re.findall(r"(?:candidate pairs|contacts|bridges): (\d+)", t)
            if cls == "accepted" and pairs(out) != pairs(ref):
                results[-1]["class"] = "silent"
                results[-1]["message"] = f"pairs {pairs(out)} vs {pairs(ref)}"
    with open(os.path.join(a.out, "results.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["class", "kind", "input", "rc", "message"])
        w.writeheader()
        w.writerows(results)
    counts = {}
    for r in results:
        counts[r["class"]] = counts.get(r["class"], 0) + 1
    lines = [f"{len(results)} inputs"] + [f"{k}: {v}" for k, v in sorted(counts.items())]
    with open(os.path.join(a.out, "summary.txt"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    bad = [r for r in results if r["class"] in ("panic", "hang", "data-loss", "silent")]
    for r in bad:
        print(f"  {r['class']}: {r['kind']}: {r['input']} -> rc {r['rc']}: {r['message']}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
