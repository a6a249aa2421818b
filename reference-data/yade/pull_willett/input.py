# YADE 2023.02a: a bridged pair pulled apart through rupture (ViscElCap, Willett_numeric).
#
# Template of `cargo xtask reference` (case yade/pull_willett). The xtask replaces the
# PARAMS placeholder with a JSON object (SI units) and runs `yade -n -j1 -x input.py` in a
# work directory; the script writes raw.csv there.
#
# Two equal spheres start overlapping (YADE forms a bridge only on touching contact).
# Both have every degree of freedom blocked; body 0 is still and body 1 moves along +x at
# a prescribed constant speed (NewtonIntegrator moves blocked bodies with their set
# velocity): the pull is exactly kinematic, as caking's kinematic groups are. The contact
# is a linear spring without damping (kn = 2 K per material: YADE combines two materials
# in series), no tangential force; the bridge is Willett_numeric of volume Vb, theta 0,
# dcap 0 (no viscous force). Every `every` steps the geometry and force of the step just
# computed are written: gap = -penetrationDepth, force = -normalForce . normal (attraction
# positive; while overlapping YADE applies only the contact force), sCrit and whether
# the bridge exists; after rupture the interaction vanishes (bridge 0, force 0).
import json
import math

PARAMS = json.loads(r'''{"bridge_volume":4.9974357873012614e-20,"density":1500.0,"dt":1e-9,"every":10,"kn":100.0,"radius":2.285e-6,"speed":0.1,"steps":4200,"surface_tension":0.07197,"x0":4.56543e-6}''')

R = PARAMS["radius"]
mat = O.materials.append(ViscElCapMat(
    density=PARAMS["density"], kn=2.0 * PARAMS["kn"], cn=0.0, ks=0.0, cs=0.0, frictionAngle=0.0,
    Capillar=True, CapillarType="Willett_numeric",
    Vb=PARAMS["bridge_volume"], gamma=PARAMS["surface_tension"], theta=0.0, dcap=0.0))
O.bodies.append(sphere(Vector3(0, 0, 0), R, material=mat))
O.bodies.append(sphere(Vector3(PARAMS["x0"], 0, 0), R, material=mat))
for b in O.bodies:
    b.state.blockedDOFs = "xyzXYZ"
    b.state.vel = Vector3(0, 0, 0)
O.bodies[1].state.vel = Vector3(PARAMS["speed"], 0, 0)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=R),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                    [Ip2_ViscElCapMat_ViscElCapMat_ViscElCapPhys()],
                    [Law2_ScGeom_ViscElCapPhys_Basic()]),
    NewtonIntegrator(damping=0.0, gravity=Vector3(0, 0, 0)),
]
O.dt = PARAMS["dt"]

rows = []
formed = False
broke = False
for n in range(1, PARAMS["steps"] + 1):
    # Position of body 1 while this step's forces are computed (Newton moves it after).
    x1 = O.bodies[1].state.pos[0]
    O.step()
    if (n - 1) % PARAMS["every"] != 0:
        continue
    live = O.interactions.has(0, 1) and O.interactions[0, 1].isReal
    if live:
        i = O.interactions[0, 1]
        formed = formed or i.phys.liqBridgeCreated
        rows.append([n - 1, repr(x1), repr(-i.geom.penetrationDepth),
                     repr(-i.phys.normalForce.dot(i.geom.normal)), repr(i.phys.sCrit),
                     "1" if i.phys.liqBridgeCreated else "0"])
    else:
        rows.append([n - 1, repr(x1), repr(x1 - 2.0 * R), "0.0", "nan", "0"])
        if formed:
            broke = True
if not formed:
    raise RuntimeError("no bridge formed on contact")
if not broke:
    raise RuntimeError("the bridge never ruptured")

with open("raw.csv", "w") as f:
    f.write("# radius=%r bridge_volume=%r surface_tension=%r kn_pair=%r speed=%r dt=%r\n" % (
        R, PARAMS["bridge_volume"], PARAMS["surface_tension"], PARAMS["kn"], PARAMS["speed"], O.dt))
    f.write("step,x,gap,force,s_crit,bridge\n")
    for row in rows:
        f.write(",".join(str(c) for c in row) + "\n")
print("wrote %d rows" % len(rows))
