# YADE ViscElMat two-sphere collision: overlap against time and restitution.
#
# Template of `cargo xtask reference` (case yade/collision_viscel). The xtask replaces the
# PARAMS placeholder with a JSON object and runs `yade -n -j1 -x input.py` in a work
# directory; the script writes raw.csv there, in SI units.
#
# Two equal free spheres, touching at t = 0 (gap exactly 0), approach head-on along z with
# velocities +v0 and -v0, no gravity, no numerical damping. The linear spring-dashpot is set
# explicitly: each material gets kn = 2 K and cn = 2 C, which YADE combines in series
# (contactParameterCalculation: 1/(1/k1 + 1/k2)) into the pair's K and C. ks = cs = 0 and a
# zero friction angle leave the normal direction alone. YADE clips the normal force at zero
# (no viscous attraction at the end of the contact), and integrates with leapfrog: the
# initial velocity is v(-dt/2). Every step the overlap 2R - (z2 - z1) and the velocities
# are written, until `steps` steps.
import json

PARAMS = json.loads(r'''{"cn":8.342348341035502e-7,"density":1500.0,"dt":1e-10,"kn":100.0,"radius":2.285e-6,"steps":1000,"v0":0.05}''')

R = PARAMS["radius"]
RHO = PARAMS["density"]
K = PARAMS["kn"]
C = PARAMS["cn"]
V0 = PARAMS["v0"]
DT = PARAMS["dt"]

mat = O.materials.append(ViscElMat(density=RHO, kn=2.0 * K, cn=2.0 * C, ks=0.0, cs=0.0, frictionAngle=0.0))
O.bodies.append(sphere(Vector3(0, 0, 0), R, material=mat))
O.bodies.append(sphere(Vector3(0, 0, 2.0 * R), R, material=mat))
O.bodies[0].state.vel = Vector3(0, 0, V0)
O.bodies[1].state.vel = Vector3(0, 0, -V0)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.5 * R),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_ViscElMat_ViscElMat_ViscElPhys()],
                    [Law2_ScGeom_ViscElPhys_Basic()]),
    NewtonIntegrator(damping=0.0, gravity=Vector3(0, 0, 0)),
]
O.dt = DT

rows = []
kn_pair = cn_pair = None
mass = O.bodies[0].state.mass


def record():
    b0, b1 = O.bodies[0].state, O.bodies[1].state
    overlap = 2.0 * R - (b1.pos[2] - b0.pos[2])
    rows.append([repr(O.time), repr(overlap), repr(b0.vel[2]), repr(b1.vel[2])])


record()
for n in range(PARAMS["steps"]):
    O.step()
    if kn_pair is None and O.interactions.has(0, 1) and O.interactions[0, 1].isReal:
        kn_pair = O.interactions[0, 1].phys.kn
        cn_pair = O.interactions[0, 1].phys.cn
    record()

with open("raw.csv", "w") as f:
    f.write("# mass=%r kn_pair=%r cn_pair=%r\n" % (mass, kn_pair, cn_pair))
    f.write("time,overlap,v1,v2\n")
    for row in rows:
        f.write(",".join(row) + "\n")
print("wrote %d rows" % len(rows))
