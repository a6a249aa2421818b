//! Converting peer output to the committed CSV files (SI units), with sanity checks that
//! catch the peers' silent failures (an unknown YADE `CapillarType` or a LIGGGHTS bridge
//! volume under its 1e-14 cut-off both give zero force without any message).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use anyhow::{bail, ensure, Context, Result};

use super::cases::{self, collision, pull, rev};

/// Centimetre in metres.
const CM: f64 = 0.01;
/// Dyne in newtons.
const DYNE: f64 = 1e-5;

/// Checks YADE pull-off output (raw.csv, already SI) and returns it as the committed CSV:
/// every live-bridge row must carry a non-zero force, and every curve must end with the
/// bridge broken.
pub fn yade_pairs(raw: &str) -> Result<String> {
    let mut lines = raw.lines();
    let header: Vec<&str> = lines.next().context("empty raw.csv")?.split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .with_context(|| format!("no column {name}"))
    };
    let (c_law, c_v, c_th, c_force, c_bridge) = (
        col("law")?,
        col("v_star")?,
        col("theta_deg")?,
        col("force")?,
        col("bridge")?,
    );
    let high_precision = header.contains(&"force_f64");
    let mut last: BTreeMap<String, (usize, u8, usize)> = BTreeMap::new();
    for (n, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        ensure!(
            f.len() == header.len(),
            "raw.csv line {}: {} fields",
            n + 2,
            f.len()
        );
        let key = format!("{} {} {}", f[c_law], f[c_v], f[c_th]);
        let force: f64 = parse(f[c_force])?;
        let bridge: u8 = f[c_bridge].parse()?;
        if bridge == 1 {
            ensure!(!force.is_infinite(), "{key}: infinite force on a live bridge");
            // A zero force on a live bridge is an unknown CapillarType in double runs; the
            // MPFR hard cases may truly underflow (Willett_numeric at V* = 1e-9), so there
            // each curve needs only some non-zero force.
            ensure!(
                high_precision || force != 0.0,
                "{key}: zero force on a live bridge (unknown CapillarType?)"
            );
        }
        let e = last.entry(key).or_insert((0, 0, 0));
        e.0 += 1;
        e.1 = bridge;
        e.2 += usize::from(bridge == 1 && force != 0.0);
    }
    for (key, (count, bridge, nonzero)) in &last {
        ensure!(*count >= 2, "{key}: only {count} rows");
        ensure!(*nonzero >= 1, "{key}: no non-zero force (unknown CapillarType?)");
        ensure!(*bridge == 0, "{key}: the curve never reached rupture");
    }
    Ok(raw.to_string())
}

/// Checks YADE collision output and returns it.
pub fn yade_collision(raw: &str) -> Result<String> {
    ensure!(raw.starts_with("# mass="), "raw.csv lacks its parameter line");
    ensure!(!raw.contains("kn_pair=None"), "the spheres never touched");
    Ok(raw.to_string())
}

/// One dump frame: timestep and the atoms' rows by id.
struct Frame {
    atoms: BTreeMap<u32, Vec<f64>>,
}

/// Parses a LAMMPS/LIGGGHTS `dump custom` file whose first column is the atom id.
fn parse_dump(text: &str) -> Result<(Vec<String>, Vec<Frame>)> {
    let mut frames = Vec::new();
    let mut columns = Vec::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if let Some(rest) = line.strip_prefix("ITEM: ATOMS") {
            columns = rest.split_whitespace().map(str::to_string).collect();
            let mut atoms = BTreeMap::new();
            while let Some(l) = lines.peek() {
                if l.starts_with("ITEM:") {
                    break;
                }
                let l = lines.next().expect("peeked");
                let v: Vec<f64> = l.split_whitespace().map(parse).collect::<Result<_>>()?;
                ensure!(v.len() == columns.len(), "dump row with {} fields: {l}", v.len());
                atoms.insert(v[0] as u32, v);
            }
            frames.push(Frame { atoms });
        }
    }
    ensure!(!frames.is_empty(), "no frame in dump");
    Ok((columns, frames))
}

fn parse(s: &str) -> Result<f64> {
    match s {
        "nan" | "NaN" => Ok(f64::NAN),
        _ => s.parse::<f64>().with_context(|| format!("not a number: {s}")),
    }
}

/// Converts the LIGGGHTS pull-off dumps (one per liquid content, cgs) to SI rows. Rows with
/// the spheres overlapping (contact force included) are left out; the curve ends at the
/// first separated position without force (the bridge broke).
pub fn liggghts_pairs(cohesion: &str, dumps: &[(f64, String)]) -> Result<String> {
    let mut out =
        String::from("law,liquid_content,radius,bridge_volume,surface_tension,theta_rad,gap,force,bridge\n");
    let law = if cohesion.starts_with("easo") {
        "easo"
    } else {
        "washino"
    };
    for (x, text) in dumps {
        let (cols, frames) = parse_dump(text)?;
        let idx = |n: &str| {
            cols.iter()
                .position(|c| c == n)
                .with_context(|| format!("dump lacks {n}"))
        };
        let (cx, crad, cfx) = (idx("x")?, idx("c_rad")?, idx("fx")?);
        // Keep the last frame of each prescribed position (each `run 1` dumps it).
        let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new(); // x2, r1, r2, fx2
        for fr in &frames {
            let a1 = fr.atoms.get(&1).context("atom 1 missing")?;
            let a2 = fr.atoms.get(&2).context("atom 2 missing")?;
            ensure!(a1[cx] == 0.0, "atom 1 moved");
            let row = (a2[cx], a1[crad], a2[crad], a2[cfx]);
            match rows.last_mut() {
                Some(last) if last.0 == row.0 => *last = row,
                _ => rows.push(row),
            }
        }
        let mut broke = false;
        let mut live = 0;
        for (x2, r1, r2, fx2) in rows {
            // LIGGGHTS: dist = sqrt(rsq) - (radi + radj), delta along x only.
            let dist = (x2 * x2).sqrt() - (r1 + r2);
            if dist <= 0.0 {
                continue;
            }
            ensure!(r1 == r2, "unequal radii");
            let vb1000 = cases::liggghts_bond_volume_1000(cohesion, r1, *x);
            // Attraction pulls atom 2 (at larger x) towards -x.
            // (A broken bridge gives fx2 = 0: written as 0, not -0.)
            let force = if fx2 == 0.0 { 0.0 } else { -fx2 * DYNE };
            let bridge = u8::from(fx2 != 0.0);
            writeln!(
                out,
                "{law},{x:e},{:e},{:e},{:e},0,{:e},{:e},{bridge}",
                r1 * CM,
                vb1000 * 1e-3 * CM * CM * CM,
                cases::SURFACE_TENSION,
                dist * CM,
                force
            )?;
            if bridge == 0 {
                broke = true;
                break;
            }
            ensure!(
                force > 0.0,
                "{law} x={x}: repulsive force {force} at gap {dist} cm"
            );
            live += 1;
        }
        ensure!(live >= 10, "{law} x={x}: only {live} rows with a bridge");
        ensure!(broke, "{law} x={x}: never reached rupture");
    }
    Ok(out)
}

/// Converts the LIGGGHTS collision dump (cgs) to SI rows: time, overlap, velocities.
pub fn liggghts_collision(text: &str) -> Result<String> {
    let (cols, frames) = parse_dump(text)?;
    let idx = |n: &str| {
        cols.iter()
            .position(|c| c == n)
            .with_context(|| format!("dump lacks {n}"))
    };
    let (cx, cvx, crad, cmass) = (idx("x")?, idx("vx")?, idx("c_rad")?, idx("c_mass")?);
    let first = &frames[0].atoms[&1];
    let mass = first[cmass] * 1e-3;
    let mut out = format!(
        "# mass={:e} kn_pair={:e} cn_pair={:e}\ntime,overlap,v1,v2\n",
        mass,
        collision::KN,
        collision::damping()
    );
    let mut touched = false;
    for (step, fr) in frames.iter().enumerate() {
        let (a1, a2) = (&fr.atoms[&1], &fr.atoms[&2]);
        let overlap = a1[crad] + a2[crad] - (a2[cx] - a1[cx]);
        touched |= overlap > 0.0;
        writeln!(
            out,
            "{:e},{:e},{:e},{:e}",
            step as f64 * collision::DT,
            overlap * CM,
            a1[cvx] * CM,
            a2[cvx] * CM
        )?;
    }
    if !touched {
        bail!("the spheres never touched");
    }
    Ok(out)
}

/// Checks the YADE pull output (already SI): the bridge must form on contact, carry a
/// non-zero attraction at every positive gap while it lives, and rupture.
pub fn yade_pull(raw: &str) -> Result<String> {
    ensure!(raw.starts_with("# radius="), "raw.csv lacks its parameter line");
    let mut live = 0;
    let mut broke = false;
    for line in raw.lines().skip(2) {
        let f: Vec<&str> = line.split(',').collect();
        ensure!(f.len() == 6, "raw.csv row with {} fields: {line}", f.len());
        let (gap, force) = (parse(f[2])?, parse(f[3])?);
        if f[5] == "1" && gap > 0.0 {
            ensure!(
                force > 0.0,
                "non-attractive force {force} N on a live bridge at gap {gap} m"
            );
            ensure!(!broke, "a bridge again after rupture at gap {gap} m");
            live += 1;
        } else if f[5] == "0" {
            ensure!(force == 0.0, "force {force} N without a bridge at gap {gap} m");
            broke = true;
        }
    }
    ensure!(live >= 100, "only {live} rows with a bridge at a positive gap");
    ensure!(broke, "the bridge never ruptured");
    Ok(raw.to_string())
}

/// Converts the LIGGGHTS pull dump (atom 2 every `pull::EVERY` steps, cgs) to SI rows:
/// step, x of atom 2, gap (atom 1 is held at the origin), attraction on atom 2 (contact
/// included while overlapping), and whether a bridge acts (1 at every overlapping or
/// bridged row: washino is stateless; 0 once the force vanishes at a positive gap). The
/// first line holds the bond volume LIGGGHTS computed, in its own operation order.
pub fn liggghts_pull(text: &str) -> Result<String> {
    let (cols, frames) = parse_dump(text)?;
    let idx = |n: &str| {
        cols.iter()
            .position(|c| c == n)
            .with_context(|| format!("dump lacks {n}"))
    };
    let (cx, crad, cfx) = (idx("x")?, idx("c_rad")?, idx("fx")?);
    let r = frames[0].atoms.get(&2).context("atom 2 missing")?[crad];
    let vb1000 = cases::liggghts_bond_volume_1000("washino", r, pull::WASHINO_CONTENT);
    let mut out = format!(
        "# radius={:e} bridge_volume={:e} surface_tension={:e} kn_pair={:e} speed={:e} dt={:e}\nstep,x,gap,force,bridge\n",
        r * CM,
        vb1000 * 1e-3 * CM * CM * CM,
        cases::SURFACE_TENSION,
        pull::KN,
        pull::SPEED,
        pull::DT
    );
    let (mut live, mut broke) = (0, false);
    for (k, fr) in frames.iter().enumerate() {
        let a = fr.atoms.get(&2).context("atom 2 missing")?;
        ensure!(a[crad] == r, "radius changed");
        // LIGGGHTS: dist = sqrt(rsq) - (radi + radj); atom 1 sits at the origin.
        let gap = (a[cx] * a[cx]).sqrt() - (r + r);
        let force = if a[cfx] == 0.0 { 0.0 } else { -a[cfx] * DYNE };
        let bridge = u8::from(gap <= 0.0 || force != 0.0);
        if gap > 0.0 && bridge == 1 {
            ensure!(force > 0.0, "repulsive force {force} N at gap {gap} cm");
            ensure!(!broke, "a bridge again after rupture at gap {gap} cm");
            live += 1;
        }
        if bridge == 0 {
            broke = true;
        }
        writeln!(
            out,
            "{},{:e},{:e},{:e},{bridge}",
            k * pull::EVERY,
            a[cx] * CM,
            gap * CM,
            force
        )?;
    }
    ensure!(live >= 100, "only {live} rows with a bridge at a positive gap");
    ensure!(broke, "the bridge never ruptured");
    Ok(out)
}

/// Converts the REV tensile outputs (one per seed: LIGGGHTS stress.txt in dyn, or YADE
/// raw.csv in N) to SI rows: seed, step, top-layer displacement [m] (0 while relaxing),
/// tensile stress on the top layer -F_z,top / A and on the bottom layer F_z,bottom / A
/// [Pa] (tension positive; A = L_x L_y), and YADE's live bridges (-1 where the peer does not
/// report them).
pub fn rev(yade: bool, runs: &[(u64, f64, String)]) -> Result<String> {
    let mut out = String::from("seed,step,displacement,stress_top,stress_bottom,bridges\n");
    for (seed, area, text) in runs {
        let mut n = 0;
        let mut peak = 0.0f64;
        for line in text.lines() {
            if line.starts_with('#') || line.starts_with("step") || line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = if yade {
                line.split(',').collect()
            } else {
                line.split_whitespace().collect()
            };
            ensure!(f.len() >= 3, "seed {seed}: short row {line}");
            let step: usize = f[0].parse::<f64>().with_context(|| format!("step {}", f[0]))? as usize;
            let unit = if yade { 1.0 } else { DYNE };
            let (ft, fb) = (parse(f[1])? * unit, parse(f[2])? * unit);
            ensure!(
                ft.is_finite() && fb.is_finite(),
                "seed {seed} step {step}: non-finite force"
            );
            let bridges: i64 = if yade { f[3].parse()? } else { -1 };
            let disp = step.saturating_sub(rev::RELAX) as f64 * rev::DT * rev::SPEED;
            let top = if ft == 0.0 { 0.0 } else { -ft / area };
            let bottom = if fb == 0.0 { 0.0 } else { fb / area };
            peak = peak.max(top);
            writeln!(out, "{seed},{step},{disp:e},{top:e},{bottom:e},{bridges}")?;
            n += 1;
        }
        ensure!(
            n >= (rev::RELAX + rev::PULL) / rev::EVERY,
            "seed {seed}: only {n} rows"
        );
        ensure!(peak > 0.0, "seed {seed}: no tensile stress at all (no bridges?)");
    }
    Ok(out)
}
