# YADE 2023.02a pair references for caking-capillary's closed forms (tests/laws.rs reads
# the CSV this writes). One bridge per row: two fixed spheres touch (the bridge forms on
# contact), the second is moved to the gap, one more step computes the capillary force.
# Run: yade -n -x tests/data/yade_pairs.py   (from crates/caking-capillary; writes
# tests/data/yade_pairs.csv). Columns: CapillarType, R1, R2, Vb [m^3], theta [deg as given
# to YADE], recorded gap -penetrationDepth [m], 2 R1 R2/(R1+R2) [m] (YADE's phys.R), force on sphere 1 along +x [N]
# (attraction positive), whether the interaction still exists.
import math
from yade import utils

gamma = 0.07197
R = 2.285e-6
cases = []
for ctype in ['Willett_numeric', 'Willett_analytic', 'Weigert', 'Rabinovich', 'Lambert', 'Soulie']:
    for vstar in [1e-6, 1e-4, 1e-3, 1e-2, 5e-2]:
        for theta_deg in [0.0, 20.0, 40.0]:
            for sstar in [1e-9, 1e-4, 0.01, 0.05, 0.1, 0.2]:
                cases.append((ctype, R, R, vstar * 4.0 / 3.0 * math.pi * R**3, theta_deg, sstar * R))
    # Unequal spheres: YADE's R = 2 R1 R2 / (R1 + R2).
    cases.append((ctype, 2e-6, 3e-6, 1e-19, 10.0, 5e-8))
    # Weigert's NaN region (asin argument > 1) and everyone's value there.
    cases.append((ctype, R, R, 0.3 * 4.0 / 3.0 * math.pi * R**3, 0.0, 1e-3 * R))

with open('tests/data/yade_pairs.csv', 'w') as out:
    out.write('type,r1,r2,vb,theta_deg,gap,phys_r,force,active\n')
    for (ctype, r1, r2, vb, theta_deg, gap) in cases:
        O.reset()
        mat = O.materials.append(ViscElCapMat(en=0.5, et=0.5, tc=1e-7, density=1500, Capillar=True, Vb=vb,
                                              gamma=gamma, theta=theta_deg, CapillarType=ctype))
        b1 = O.bodies.append(utils.sphere((0, 0, 0), r1, material=mat, fixed=True))
        b2 = O.bodies.append(utils.sphere((r1 + r2 - 1e-3 * r1, 0, 0), r2, material=mat, fixed=True))
        O.engines = [
            ForceResetter(),
            InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.5)]),
            InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.5)],
                            [Ip2_ViscElCapMat_ViscElCapMat_ViscElCapPhys()],
                            [Law2_ScGeom_ViscElCapPhys_Basic()]),
            NewtonIntegrator(damping=0),
        ]
        O.dt = 1e-12
        O.step()
        O.bodies[b2].state.pos = (r1 + r2 + gap, 0, 0)
        O.step()
        active = O.interactions.has(b1, b2) and O.interactions[b1, b2].isReal
        rec_gap = -O.interactions[b1, b2].geom.penetrationDepth if active else gap
        phys_r = 2.0 * r1 * r2 / (r1 + r2)  # phys.R is not exposed to Python; YADE's formula
        f = O.forces.f(b1)[0]
        out.write('%s,%r,%r,%r,%r,%r,%r,%r,%d\n' % (ctype, r1, r2, vb, theta_deg, rec_gap, phys_r, f, active))
print('done', len(cases))
