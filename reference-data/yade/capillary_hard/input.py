# YADE ViscElCap pair pull-off: force against gap for the closed-form bridge laws.
#
# Template of `cargo xtask reference` (cases yade/capillary_pairs and yade/capillary_hard).
# The xtask replaces the PARAMS placeholder with a JSON object and runs the filled copy with
#   yade -n -j1 -x input.py          (double precision)
#   yade-mpfr150 -n -j1 -x input.py  (150-bit MPFR build, for the hard cases)
# in a work directory; the script writes raw.csv there, in SI units.
#
# Protocol per curve: two equal fixed spheres, the second first placed overlapping (the
# bridge forms only on contact, penetrationDepth >= 0), then placed at each prescribed gap
# s (centre distance 2R + s) with one O.step() each: no dynamics, both bodies fixed with zero
# velocity. After each step the gap is read back as YADE computed it
# (-i.geom.penetrationDepth) and the capillary force from the interaction's phys
# (F = -normalForce . normal, attraction positive). At the first gap past YADE's rupture
# distance the interaction is erased: that row is written with bridge = 0 and the curve ends.
import json
import math

PARAMS = json.loads(r'''{"curves":[{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":0.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":20.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":0.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":20.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":0.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":20.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":0.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_numeric","theta_deg":20.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":0.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":20.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":0.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":20.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":0.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":20.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":0.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Willett_analytic","theta_deg":20.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":0.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":20.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":0.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":20.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":0.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":20.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":0.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Weigert","theta_deg":20.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":0.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":20.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":0.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":20.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":0.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":20.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":0.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Rabinovich","theta_deg":20.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":0.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":20.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":0.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":20.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":0.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":20.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":0.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Lambert","theta_deg":20.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":0.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":20.0,"v_star":1e-9},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":0.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":20.0,"v_star":1e-7},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":0.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":20.0,"v_star":0.00001},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":0.0,"v_star":0.01},{"gaps":[["R",1e-12],["R",1e-9],["R",1e-6],["R",0.001],["C",0.5],["C",0.999999],["C",0.999999999],["C",1.001]],"law":"Soulie","theta_deg":20.0,"v_star":0.01},{"gaps":[["R",1e-6],["R",0.01],["R",0.05],["R",0.1],["R",0.2],["C",0.5],["C",1.001]],"law":"Weigert","theta_deg":0.0,"v_star":0.3}],"precision":"mpfr150","radius":2.285e-6,"surface_tension":0.07197}''')

HP = PARAMS["precision"] == "mpfr150"
if HP:
    import mpmath


def real(x):
    """A Python float as YADE's Real, exactly (no trip through a decimal string)."""
    return mpmath.mpf(x) if HP else x


def fmt(x):
    """Full precision text: shortest round trip for double, 45 digits for MPFR."""
    if HP:
        return mpmath.nstr(mpmath.mpf(x), 45, min_fixed=1, max_fixed=0)
    return repr(float(x))


def hi_lo(x):
    """Nearest double of an MPFR value and the remainder in ulps of that double."""
    hi = float(x)
    if hi == 0.0 or not math.isfinite(hi):
        return repr(hi), "0"
    lo = (mpmath.mpf(x) - mpmath.mpf(hi)) / mpmath.mpf(math.ulp(hi))
    return repr(hi), mpmath.nstr(lo, 6)


R = PARAMS["radius"]
GAMMA = PARAMS["surface_tension"]
V_PARTICLE = 4.0 / 3.0 * math.pi * R ** 3

columns = ["law", "v_star", "theta_deg", "radius", "bridge_volume", "surface_tension",
           "theta_rad", "s_crit", "gap_spec", "gap", "force", "bridge"]
if HP:
    columns += ["gap_f64", "force_f64", "force_lo_ulps"]
rows = []

for curve in PARAMS["curves"]:
    law = curve["law"]
    v_star = curve["v_star"]
    theta_deg = curve["theta_deg"]
    vb = v_star * V_PARTICLE
    O.reset()
    mat = O.materials.append(ViscElCapMat(
        density=1500.0, tc=1e-7, en=0.5, et=0.5, frictionAngle=0.0,
        Vb=real(vb), gamma=real(GAMMA), theta=real(theta_deg),
        Capillar=True, CapillarType=law))
    O.bodies.append(sphere(Vector3(0, 0, 0), real(R), material=mat, fixed=True))
    O.bodies.append(sphere(Vector3(0, 0, real(2.0 * R * (1.0 - 1e-3))), real(R), material=mat, fixed=True))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=real(5.0 * R)),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                        [Ip2_ViscElCapMat_ViscElCapMat_ViscElCapPhys()],
                        [Law2_ScGeom_ViscElCapPhys_Basic()]),
        NewtonIntegrator(damping=0.0, gravity=Vector3(0, 0, 0)),
    ]
    O.dt = real(1e-12)
    O.step()
    i = O.interactions[0, 1]
    if not i.isReal or not i.phys.liqBridgeCreated:
        raise RuntimeError("no bridge formed on contact for %s" % law)
    s_crit = i.phys.sCrit
    theta_rad = i.phys.theta
    # In the MPFR build the law's double literals (M_PI, 0.44507, ...) are promoted
    # exactly, and the inputs above went in exactly as doubles (real()), so the MPFR values
    # are the laws evaluated at those very doubles, the exact answer an f64 code aims at.
    nonzero = 0
    for kind, value in curve["gaps"]:
        if kind == "R":
            s = value * R
        elif kind == "C":
            s = value * float(s_crit)
        else:
            raise RuntimeError("unknown gap kind " + kind)
        z = 2.0 * R + s
        b = O.bodies[1]
        b.state.pos = Vector3(0, 0, real(z))
        b.state.vel = Vector3(0, 0, 0)
        O.step()
        live = O.interactions.has(0, 1) and O.interactions[0, 1].isReal
        if live:
            i = O.interactions[0, 1]
            gap = -i.geom.penetrationDepth
            force = -i.phys.normalForce.dot(i.geom.normal)
            # NaN stays NaN, recorded as such. A zero force on a live bridge means an
            # unknown CapillarType in double runs; in the MPFR hard cases it can also be a
            # true underflow (Willett_numeric far outside its fit at V* = 1e-9), so there
            # only a curve without any non-zero force is an error.
            if force == 0 and not HP:
                raise RuntimeError("zero capillary force for live bridge: %s (unknown CapillarType?)" % law)
            if force != 0:
                nonzero += 1
            bridge = 1
        else:
            gap = real(z) - real(2.0 * R)
            force = real(0.0)
            bridge = 0
        row = [law, repr(v_star), repr(float(theta_deg)), repr(R), repr(vb), repr(GAMMA),
               fmt(theta_rad), fmt(s_crit), "%s:%r" % (kind, value), fmt(gap), fmt(force), str(bridge)]
        if HP:
            g_hi, _ = hi_lo(gap)
            f_hi, f_lo = hi_lo(force)
            row += [g_hi, f_hi, f_lo]
        rows.append(row)
        if not live:
            break
    if nonzero == 0:
        raise RuntimeError("no non-zero capillary force on %s (unknown CapillarType?)" % law)

with open("raw.csv", "w") as f:
    f.write(",".join(columns) + "\n")
    for row in rows:
        f.write(",".join(row) + "\n")
print("wrote %d rows" % len(rows))
