# YADE 2023.02a throughput benchmark: the seed's REV, side by side with caking.
#
# Template of `cargo xtask bench --peers` (xtask/src/bench). The xtask replaces the PARAMS
# placeholder with a JSON object (SI units) and runs, in target/bench/yade/,
#   yade -n -j1 -x input.py      and      yade -n -j2 -x input.py
# The script prints one line "BENCH_RESULT {json}" with the wall time of O.run(steps, True)
# after one warm-up step (setup, import and bridge formation excluded).
#
# Scene: the caking-packing REV (ymport.text, periodic cell), ViscElCapMat with the linear
# spring-dashpot given directly (kn, cn, ks, cs per material: YADE combines two materials in
# series, 1/(1/k1 + 1/k2), so each gets twice the pair value), Coulomb friction angle
# atan(mu), and capillary bridges by Willett_numeric (Law2_ScGeom_ViscElCapPhys_Basic) of
# volume Vb. YADE forms a bridge only on touching contact (penetrationDepth >= 0) and keeps
# it while 0 < s < sCrit. To give every pair with s <= 0.3 R a bridge, as caking's
# condensation rule does, the radii are inflated by 1 + 0.3/2 for one step of 1e-15 s (those
# pairs touch and their bridges are created), then restored, and every velocity is zeroed.
# YADE stores the bridge's effective radius when the bridge is created (ViscElCapPhys::R,
# not exposed to Python), so the bridges keep the inflated radius: the work per bridge is
# the same, the force values are not. No gravity, no numerical damping.
import json
import math
import time

from yade import ymport

PARAMS = json.loads(r'''@PARAMS@''')

lo = PARAMS["box_min"]
hi = PARAMS["box_max"]
O.periodic = True
O.cell.hSize = Matrix3(hi[0] - lo[0], 0, 0, 0, hi[1] - lo[1], 0, 0, 0, hi[2] - lo[2])

mat = O.materials.append(ViscElCapMat(
    density=PARAMS["density"],
    kn=2.0 * PARAMS["kn"], cn=2.0 * PARAMS["cn"],
    ks=2.0 * PARAMS["ks"], cs=2.0 * PARAMS["cs"],
    frictionAngle=math.atan(PARAMS["friction"]),
    Capillar=True, CapillarType="Willett_numeric",
    Vb=PARAMS["bridge_volume"], gamma=PARAMS["surface_tension"], theta=0.0))
O.bodies.append(ymport.text(PARAMS["file"], shift=Vector3(-lo[0], -lo[1], -lo[2]), material=mat))

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=PARAMS["skin"]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                    [Ip2_ViscElCapMat_ViscElCapMat_ViscElCapPhys()],
                    [Law2_ScGeom_ViscElCapPhys_Basic()]),
    NewtonIntegrator(damping=0.0, gravity=Vector3(0, 0, 0)),
]


def counts():
    real = [i for i in O.interactions if i.isReal]
    return len(real), sum(1 for i in real if i.phys.liqBridgeCreated)


# Bridge formation: every pair within 0.3 R touches for one negligible step.
radii = [b.shape.radius for b in O.bodies]
for b in O.bodies:
    b.shape.radius *= PARAMS["inflate"]
O.dt = 1e-15
O.run(1, True)
for b, r in zip(O.bodies, radii):
    b.shape.radius = r
    b.state.vel = Vector3(0, 0, 0)
    b.state.angVel = Vector3(0, 0, 0)
O.dt = PARAMS["dt"]
O.run(1, True)  # warm-up: geometry at the true radii, collider bounds refreshed
inter_start, bridges_start = counts()

t0 = time.time()
O.run(PARAMS["steps"], True)
seconds = time.time() - t0
inter_end, bridges_end = counts()

print("BENCH_RESULT " + json.dumps({
    "seconds": seconds, "steps": PARAMS["steps"], "bodies": len(O.bodies),
    "interactions_start": inter_start, "interactions_end": inter_end,
    "bridges_start": bridges_start, "bridges_end": bridges_end,
}))
