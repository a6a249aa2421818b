//! Seed figures 2, 3 and 4: the toroidal bridge's principal radii, its force against gap,
//! and its force against filling angle, with the checks of what the seed states.
//!
//! All series are dimensionless (rho/R, s/R, F* = F/(gamma d), d = 2R), computed for the
//! seed's particle (R = 2.285 um) and water; the dimensionless results do not depend on
//! either.

use caking_capillary::exact::ExactSolver;
use caking_capillary::law::AnyLaw;
use caking_capillary::toroidal;
use caking_capillary::{BridgeInput, BridgeLaw, LawKind};

use crate::report::Check;
use crate::table::Table;

/// Particle radius of the seed's REV [m].
pub const SEED_RADIUS: f64 = 2.285e-6;
/// Surface tension of water at 25 C [N/m] (physics.md section 5).
pub const WATER_GAMMA: f64 = 0.07197;

/// Gaps of figure 2, s/R (the seed's 2h*): the seed's 0 plus three showing the window close.
pub const FIG2_GAPS: [f64; 4] = [0.0, 0.1, 0.2, 0.3];
/// Bridge volumes of figure 3, V* = V / V_particle (physics.md section 2).
pub const FIG3_VOLUMES: [f64; 5] = [0.001, 0.005, 0.01, 0.02, 0.05];
/// Gaps of figure 4, s/R (physics.md section 2, the seed's figure 5a gaps plus contact).
pub const FIG4_GAPS: [f64; 5] = [0.0, 0.02, 0.08, 0.2, 0.3];

fn particle_volume(radius: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

/// F* = F / (gamma d), d = 2R.
fn force_star(force: f64) -> f64 {
    force / (WATER_GAMMA * 2.0 * SEED_RADIUS)
}

/// Figure 2: rho1/R and rho2/R against the filling angle (theta = 0), one block per gap.
/// Columns: `gap_star, psi_deg, rho1_star, rho2_star`.
pub fn figure2() -> Table {
    let mut t = Table::new(&["gap_star", "psi_deg", "rho1_star", "rho2_star"]);
    for &gap_star in &FIG2_GAPS {
        for step in 1..=80 {
            let psi_deg = step as f64;
            let (rho1, rho2) =
                toroidal::principal_radii(SEED_RADIUS, gap_star * SEED_RADIUS, psi_deg.to_radians(), 0.0);
            t.push(vec![gap_star, psi_deg, rho1 / SEED_RADIUS, rho2 / SEED_RADIUS]);
        }
    }
    t
}

/// The condensation window against gap (theta = 0): columns `gap_star, psi_min_deg,
/// psi_max_deg`, for s/R from 0 to 0.30 in steps of 0.02 (closed past 0.3094).
pub fn condensation_window() -> Table {
    let mut t = Table::new(&["gap_star", "psi_min_deg", "psi_max_deg"]);
    for i in 0..=15 {
        let gap_star = 0.02 * i as f64;
        if let Some((lo, hi)) = toroidal::condensation_window(SEED_RADIUS, gap_star * SEED_RADIUS, 0.0) {
            t.push(vec![gap_star, lo.to_degrees(), hi.to_degrees()]);
        }
    }
    t
}

/// Figure 3: F* against s/R for the volumes of [`FIG3_VOLUMES`] (theta = 0) with the law
/// `kind`, from contact until the bridge ruptures. Columns `volume_star, gap_star,
/// force_star`.
pub fn figure3(kind: LawKind) -> anyhow::Result<Table> {
    let law = AnyLaw::new(kind);
    let mut t = Table::new(&["volume_star", "gap_star", "force_star"]);
    for &volume_star in &FIG3_VOLUMES {
        let volume = volume_star * particle_volume(SEED_RADIUS);
        for step in 0..=80 {
            let gap_star = 0.005 * step as f64;
            let input = BridgeInput::equal(SEED_RADIUS, gap_star * SEED_RADIUS, volume, 0.0, WATER_GAMMA);
            let outcome = law.evaluate(&input)?;
            if !outcome.exists() {
                break;
            }
            t.push(vec![volume_star, gap_star, force_star(outcome.force())]);
        }
    }
    Ok(t)
}

/// Figure 3's volumes with the exact Young-Laplace bridge, on the same gaps as
/// [`figure3`], each volume one continuation sweep on the physical branch. Columns
/// `volume_star, gap_star, force_star`.
pub fn figure3_exact() -> anyhow::Result<Table> {
    let solver = ExactSolver::default();
    let mut t = Table::new(&["volume_star", "gap_star", "force_star"]);
    let gap_stars: Vec<f64> = (0..=80).map(|step| 0.005 * step as f64).collect();
    for &volume_star in &FIG3_VOLUMES {
        let volume = volume_star * particle_volume(SEED_RADIUS);
        let gaps: Vec<f64> = gap_stars.iter().map(|g| g * SEED_RADIUS).collect();
        let curve = solver.force_curve(SEED_RADIUS, volume, 0.0, WATER_GAMMA, &gaps)?;
        for (&gap_star, bridge) in gap_stars.iter().zip(curve) {
            let Some(b) = bridge else { break };
            t.push(vec![volume_star, gap_star, force_star(b.force)]);
        }
    }
    Ok(t)
}

/// Figure 4: F* (boundary method, seed eq. 4) against the filling angle over the
/// condensation window, for the gaps of [`FIG4_GAPS`] (theta = 0). Columns `gap_star,
/// psi_deg, force_star, volume_star`.
pub fn figure4() -> Table {
    let mut t = Table::new(&["gap_star", "psi_deg", "force_star", "volume_star"]);
    for &gap_star in &FIG4_GAPS {
        let gap = gap_star * SEED_RADIUS;
        let Some((lo, hi)) = toroidal::condensation_window(SEED_RADIUS, gap, 0.0) else {
            continue;
        };
        // At zero gap the window starts at psi = 0 where the bridge has no size: start
        // just inside so that the F* -> pi limit shows.
        let lo = if lo == 0.0 { 1e-4 } else { lo };
        let n = 60;
        for i in 0..=n {
            let psi = lo + (hi - lo) * i as f64 / n as f64;
            let force = toroidal::boundary_force(SEED_RADIUS, gap, psi, 0.0, WATER_GAMMA);
            let volume = toroidal::volume(SEED_RADIUS, gap, psi, 0.0);
            t.push(vec![
                gap_star,
                psi.to_degrees(),
                force_star(force),
                volume / particle_volume(SEED_RADIUS),
            ]);
        }
    }
    t
}

/// Checks of what the seed and physics.md state about figures 2-4.
pub fn seed_checks(fig3: &Table, fig4: &Table) -> Vec<Check> {
    let mut checks = Vec::new();
    let window0 = toroidal::condensation_window(SEED_RADIUS, 0.0, 0.0);
    let (psi_min, psi_max) = window0.map_or((f64::NAN, f64::NAN), |(a, b)| (a.to_degrees(), b.to_degrees()));
    // Closed form (physics.md 2): at s = 0 the radii cross at psi = atan(4/3); the
    // window edge comes from a root finder, so 1e-6 deg is its tolerance.
    let exact_max = (4.0f64 / 3.0).atan().to_degrees();
    checks.push(Check::new(
        "fig2: psi_max at zero gap = atan(4/3) = 53.1301 deg",
        (psi_max - exact_max).abs() < 1e-6,
        format!("psi_max = {psi_max:.7} deg (closed form {exact_max:.7})"),
    ));
    // The seed reads 53 deg off its figure: half a degree is the reading precision.
    checks.push(Check::new(
        "fig2: seed's psi_max = 53 deg at zero gap (reading precision 0.5 deg)",
        (psi_max - 53.0).abs() < 0.5,
        format!("psi_max = {psi_max:.4} deg"),
    ));
    checks.push(Check::new(
        "fig2: seed's psi_min = 0 deg at zero gap",
        psi_min.abs() < 1e-6,
        format!("psi_min = {psi_min:.3e} deg"),
    ));
    let closing = toroidal::window_closing_gap(SEED_RADIUS, 0.0) / SEED_RADIUS;
    let closed_form = 2.0 * (2.0 / 3f64.sqrt() - 1.0);
    checks.push(Check::new(
        "fig2: window closes at s/R = 2(2/sqrt(3) - 1) = 0.309401 (seed: 2h* > 0.3 stops condensation)",
        (closing - closed_form).abs() < 1e-6 && (0.3..0.31).contains(&closing),
        format!("closing gap s/R = {closing:.7}"),
    ));
    // F* -> pi at s = 0, psi -> 0 (seed section 2.2): the first point of figure 4 at s = 0
    // has psi = 1e-4 rad. At zero gap rho1 ~ R psi^2 / 2, so F* = pi (1 + O(psi)): a
    // tolerance of 10 psi = 1e-3 admits the O(psi) term and nothing larger.
    let first = fig4.rows.iter().find(|r| r[0] == 0.0).map_or(f64::NAN, |r| r[2]);
    checks.push(Check::new(
        "fig4: F* -> pi at zero gap as psi -> 0",
        (first - std::f64::consts::PI).abs() < 1e-3,
        format!("F*(s=0, psi=1e-4 rad) = {first:.9}"),
    ));
    // Figure 3: the force falls with the gap for every volume.
    let mut monotone = true;
    let mut detail = String::new();
    for &v in &FIG3_VOLUMES {
        let f: Vec<f64> = fig3.rows.iter().filter(|r| r[0] == v).map(|r| r[2]).collect();
        let ok = f.windows(2).all(|w| w[1] <= w[0]);
        monotone &= ok && f.len() > 2;
        detail.push_str(&format!(
            "V*={v}: {} points, F*(0)={:.4}; ",
            f.len(),
            f.first().copied().unwrap_or(f64::NAN)
        ));
    }
    checks.push(Check::new(
        "fig3: F* decreases with gap for every volume",
        monotone,
        detail,
    ));
    checks
}
