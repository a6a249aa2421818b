#!/usr/bin/env python3
# LIGGGHTS-PUBLIC 3.8.0 pair references for caking-capillary's easo and washino laws
# (tests/laws.rs reads the CSV this writes). Per case: two spheres overlap for one step
# (easo forms its bridge only on contact), the second is then set at each gap and one
# step computes the force. Units cgs, as LIGGGHTS needs for micrometre bridges; the CSV
# is in SI. Viscosity 0 isolates the capillary force.
# Run from crates/caking-capillary: python3 tests/data/liggghts_pairs.py
# Columns: model, R1 [m], R2 [m], liquid content (fraction), contactAngle [deg, as given
# to LIGGGHTS], gap [m], force on atom 1 along +x [N] (attraction positive).
import math, os, subprocess, tempfile

GAMMA_CGS = 71.97  # dyn/cm = 0.07197 N/m
R_SI = 2.285e-6


def deck(model, r1, r2, content, theta_deg, gaps_cgs):
    lines = f"""atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units cgs
region reg block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box 1 reg
neighbor 1e-4 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 1e8
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global characteristicVelocity scalar 1.0
fix l1 all property/global surfaceLiquidContentInitial scalar {content!r}
fix l2 all property/global surfaceTension scalar {GAMMA_CGS!r}
fix l3 all property/global fluidViscosity scalar 0.0
fix l4 all property/global contactAngle peratomtype {theta_deg!r}
fix l5 all property/global minSeparationDistanceRatio scalar 1.001
fix l6 all property/global maxSeparationDistanceRatio scalar 1.5
pair_style gran model hooke tangential history cohesion {model}/capillary/viscous
pair_coeff * *
timestep 1e-12
create_atoms 1 single 0.0 0 0 units box
create_atoms 1 single {(r1 + r2) * 0.999!r} 0 0 units box
set atom 1 diameter {2 * r1!r} density 1.5
set atom 2 diameter {2 * r2!r} density 1.5
variable f1 equal fx[1]
variable x2 equal x[2]
thermo_style custom step v_f1
run 1
"""
    for g in gaps_cgs:
        lines += f"""set atom 1 x 0.0 vx 0 vy 0 vz 0
set atom 2 x {r1 + r2 + g!r} vx 0 vy 0 vz 0
run 1
print "RESULT {g!r} ${{x2}} ${{f1}}"
"""
    return lines


def run(model, r1_si, r2_si, content, theta_deg, gaps_si):
    r1, r2 = r1_si * 100.0, r2_si * 100.0
    gaps = [g * 100.0 for g in gaps_si]
    with tempfile.TemporaryDirectory() as wd:
        open(os.path.join(wd, "in.pair"), "w").write(deck(model, r1, r2, content, theta_deg, gaps))
        out = subprocess.run(["liggghts", "-in", "in.pair", "-echo", "none", "-log", "none"], cwd=wd,
                             capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        if line.startswith("RESULT"):
            _, g, x2, f = line.split()
            gap_cgs = float(x2) - r1 - r2  # the gap LIGGGHTS saw, from its own positions
            rows.append((gap_cgs / 100.0, float(f) * 1e-5))
    if len(rows) != len(gaps):
        raise SystemExit(f"LIGGGHTS failed for {model} {r1_si} {r2_si} {content} {theta_deg}:\n{out[-2000:]}")
    return rows


with open("tests/data/liggghts_pairs.csv", "w") as csv:
    csv.write("model,r1,r2,content,theta_deg,gap,force\n")
    for model in ["easo", "washino"]:
        for content in [1e-3, 1e-2, 1e-1]:
            for theta_deg in [0.0, 30.0]:
                gaps = [s * R_SI for s in [1e-4, 0.01, 0.03, 0.06, 0.1, 0.2, 0.4]]
                for r1, r2 in [(R_SI, R_SI), (2e-6, 3e-6)]:
                    for gap, f in run(model, r1, r2, content, theta_deg, gaps):
                        csv.write(f"{model},{r1!r},{r2!r},{content!r},{theta_deg!r},{gap!r},{f!r}\n")
print("done")
