# YADE 2023.02a: REV tensile test on a caking-packing packing (ViscElCap Willett_numeric).
#
# Template of `cargo xtask reference` (case yade/rev_tensile). The xtask writes the packing
# of each seed with caking-packing's YADE exporter (packing_<seed>.txt, SI), replaces the
# PARAMS placeholder with a JSON object (SI) and runs `yade -n -j1 -x input_<seed>.py`.
#
# Scene: the packing in a periodic cell, periodic in x and y; z is made effectively open by
# a cell four times the sample height (no interaction across it). Radii inflated by
# `inflate` (mass and inertia reset from the density), the same in every engine. ViscElCapMat
# with the frictionless linear spring-dashpot given directly (kn, cn per material: YADE
# combines two in series, so each gets twice the pair value) and Willett_numeric bridges of
# volume Vb, theta 0, dcap 0. YADE forms a bridge only on touching contact and applies no
# capillary force while the spheres overlap; it breaks at s > sCrit. Particles whose centre
# lies within `layer` of the sample bottom (top) get every degree of freedom blocked and
# zero (driven) velocity; no numerical damping. `relax` steps with both layers still, then
# the top layer moves up at `speed` for `pull` steps. Every `every` steps raw.csv gets the
# step, the z force sums on the top and bottom layers [N] and the live bridges.
import json
import math

from yade import ymport

PARAMS = json.loads(r'''@PARAMS@''')

lo = PARAMS["box_min"]
hi = PARAMS["box_max"]
H = hi[2] - lo[2]
O.periodic = True
O.cell.hSize = Matrix3(hi[0] - lo[0], 0, 0, 0, hi[1] - lo[1], 0, 0, 0, 4.0 * H)

mat = O.materials.append(ViscElCapMat(
    density=PARAMS["density"], kn=2.0 * PARAMS["kn"], cn=2.0 * PARAMS["cn"], ks=0.0, cs=0.0,
    frictionAngle=0.0, Capillar=True, CapillarType="Willett_numeric",
    Vb=PARAMS["bridge_volume"], gamma=PARAMS["surface_tension"], theta=0.0, dcap=0.0))
# Sample between z = H and 2 H of the cell (away from its z boundary).
ids = O.bodies.append(ymport.text(PARAMS["file"], shift=Vector3(-lo[0], -lo[1], H - lo[2]), material=mat))
rho = PARAMS["density"]
for b in O.bodies:
    r = b.shape.radius * PARAMS["inflate"]
    b.shape.radius = r
    b.state.mass = 4.0 / 3.0 * math.pi * r ** 3 * rho
    b.state.inertia = Vector3(1, 1, 1) * 0.4 * b.state.mass * r * r

top, bottom = [], []
for b in O.bodies:
    z = b.state.pos[2] - H
    if z <= PARAMS["layer"]:
        bottom.append(b.id)
    elif H - z <= PARAMS["layer"]:
        top.append(b.id)
for i in bottom + top:
    O.bodies[i].state.blockedDOFs = "xyzXYZ"
    O.bodies[i].state.vel = Vector3(0, 0, 0)
    O.bodies[i].state.angVel = Vector3(0, 0, 0)

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=PARAMS["skin"]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                    [Ip2_ViscElCapMat_ViscElCapMat_ViscElCapPhys()],
                    [Law2_ScGeom_ViscElCapPhys_Basic()]),
    NewtonIntegrator(damping=0.0, gravity=Vector3(0, 0, 0)),
]
O.dt = PARAMS["dt"]

rows = []


def record(step):
    ft = sum(O.forces.f(i)[2] for i in top)
    fb = sum(O.forces.f(i)[2] for i in bottom)
    bridges = sum(1 for i in O.interactions if i.isReal and i.phys.liqBridgeCreated)
    rows.append("%d,%r,%r,%d" % (step, ft, fb, bridges))


total = PARAMS["relax"] + PARAMS["pull"]
for n in range(1, total + 1):
    if n == PARAMS["relax"] + 1:
        for i in top:
            O.bodies[i].state.vel = Vector3(0, 0, PARAMS["speed"])
    O.step()
    if n % PARAMS["every"] == 0:
        record(n)

with open("raw.csv", "w") as f:
    f.write("# bodies=%d top=%d bottom=%d\n" % (len(O.bodies), len(top), len(bottom)))
    f.write("step,f_top,f_bottom,bridges\n")
    f.write("\n".join(rows) + "\n")
print("wrote %d rows" % len(rows))
