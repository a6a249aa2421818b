//! Files written by LIGGGHTS 3.8.0 and YADE 2023.02a themselves (`cargo xtask reference`,
//! cases `liggghts/peer_files` and `yade/peer_files`) load as scenes and give the same
//! spheres, pairs and bridges as the same packing from caking's CSV.
//!
//! Reference: the packing's CSV, which the peers read through caking's exports and wrote
//! back. Tolerances come from the digits the peers print:
//! - LIGGGHTS `write_data`, and `write_dump` with the committed `%.17g` format, print every
//!   atom's doubles exactly; the cgs files go through two unit conversions (caking's export
//!   times 100, the reader's times 0.01), a few ulps: centres to 1e-14 of the box side;
//! - a dump's box bounds keep the dump's own 6 significant digits (a side within 5e-6 of
//!   its value, so a bridge volume, which follows the pore volume, within 1.5e-5);
//! - YADE `export.text` prints 6 significant digits (`%g`): centres within 5e-6 of the
//!   largest coordinate (the box side).
//!
//! A pair or bridge may then differ between the two sources only where its gap in the CSV
//! lies within the printed error (twice the centres' bound, times sqrt 3) of a threshold
//! (the condensation cut-off, or the bridge's rupture gap); every other one must match.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use caking_engine::Vec3;
use caking_scene::experiment::{Experiment, Quiet};
use caking_scene::Scene;

/// Condensation cut-off over R, as in the seed's REV.
const CUTOFF: f64 = 0.3;
/// Saturation of the distribute_liquid phase (the seed's smallest).
const SATURATION: f64 = 0.0064;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../reference-data")
}

/// The box of the committed packing CSV: (min, max).
fn csv_box() -> ([f64; 3], [f64; 3]) {
    let t = caking_packing::io::read_csv_table(&data_dir().join("liggghts/peer_files/packing.csv")).unwrap();
    (t.box_min.unwrap().0, t.box_max.unwrap().0)
}

/// The scene: the file in `format`, the toroidal law, liquid distributed by saturation. With
/// `with_box`, the box is the CSV's (a YADE text file states none).
fn scene(file: &str, format: &str, with_box: bool) -> Scene {
    let (min, max) = csv_box();
    let domain = if with_box {
        format!("min = {min:?}\nmax = {max:?}\n")
    } else {
        String::new()
    };
    let text = format!(
        "[simulation]\ndt = 2.5e-9\n\n[domain]\n{domain}periodic = [true, true, true]\n\n[particles]\n\
         density = 1500.0\nfile = \"{file}\"\nformat = \"{format}\"\n\n[contact]\nmodel = \"linear\"\n\
         stiffness = 100.0\n\n[capillary]\nlaw = \"toroidal\"\nformation = \"condensation\"\n\
         cutoff_ratio = {CUTOFF}\nsurface_tension = 0.072\n\n[[phase]]\nkind = \"distribute_liquid\"\n\
         saturation = {SATURATION}\n"
    );
    let path = data_dir().join("peer.toml");
    let parsed = caking_scene::parse(&path, &text).unwrap();
    Scene::lower(&path, &text, &data_dir(), parsed).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// Every pair with gap <= CUTOFF R, with its gap [m].
fn pairs(s: &Scene) -> BTreeMap<(usize, usize), f64> {
    let mut out = BTreeMap::new();
    let sp = &s.spheres;
    for i in 0..sp.len() {
        for j in i + 1..sp.len() {
            let d = s.domain.min_image(sp[j].position - sp[i].position).norm();
            let gap = d - sp[i].radius - sp[j].radius;
            if gap <= CUTOFF * sp[i].radius.min(sp[j].radius) {
                out.insert((i, j), gap);
            }
        }
    }
    out
}

/// The bridges after distribute_liquid: pair -> (volume [m^3], rupture gap [m]).
fn bridges(s: &Scene) -> BTreeMap<(usize, usize), (f64, f64)> {
    let mut e = Experiment::new(s, None).unwrap();
    e.run(&mut Quiet).unwrap();
    e.sim()
        .bridges()
        .iter()
        .map(|b| ((b.i as usize, b.j as usize), (b.volume, b.rupture_gap)))
        .collect()
}

/// Compares the file's scene with the CSV's: centres within `centre_tol` (m), volumes within
/// `volume_tol` (relative); returns how many pairs and bridges lay in the ambiguous band (at
/// most 4 in the tests below: a band of a few 1e-4 R holds about one of the ~1 300 pairs
/// spread over 0.3 R, so more would say the band hides a real difference).
fn compare(file: &str, format: &str, with_box: bool, centre_tol: f64, volume_tol: f64) -> (usize, usize) {
    let reference = scene("liggghts/peer_files/packing.csv", "caking-csv", false);
    let peer = scene(file, format, with_box);
    assert_eq!(peer.spheres.len(), reference.spheres.len(), "{file}");
    let wrap = |s: &Scene, x: Vec3| s.domain.min_image(x);
    for (k, (a, b)) in reference.spheres.iter().zip(&peer.spheres).enumerate() {
        // The same sphere up to a period (LIGGGHTS wraps into its box) and the printed digits.
        let d = wrap(&reference, b.position - a.position);
        assert!(
            d.norm() <= 3f64.sqrt() * centre_tol,
            "{file}: sphere {k} moved by {d:?}"
        );
        assert!(
            (a.radius - b.radius).abs() <= 1e-12 * a.radius,
            "{file}: sphere {k} radius"
        );
    }
    let band = 2.0 * 3f64.sqrt() * centre_tol;
    let (pa, pb) = (pairs(&reference), pairs(&peer));
    let r = reference.spheres[0].radius;
    let mut ambiguous_pairs = 0;
    for key in pa.keys().chain(pb.keys()) {
        if pa.contains_key(key) != pb.contains_key(key) {
            let gap = pa.get(key).or(pb.get(key)).copied().unwrap();
            assert!(
                (gap - CUTOFF * r).abs() <= band,
                "{file}: pair {key:?} (gap {gap:e} m) in one source only"
            );
            ambiguous_pairs += 1;
        }
    }
    let (ba, bb) = (bridges(&reference), bridges(&peer));
    assert!(ba.len() > 100, "the packing has bridges: {}", ba.len());
    // Distribute_liquid spreads the liquid equally over the pairs within the cut-off: each
    // pair more or less in one source changes every volume by about 1/N.
    let volume_tol = volume_tol + ambiguous_pairs as f64 / pa.len() as f64;
    let mut ambiguous_bridges = 0;
    for key in ba.keys().chain(bb.keys()) {
        match (ba.get(key), bb.get(key)) {
            (Some(&(va, _)), Some(&(vb, _))) => {
                assert!(
                    (va - vb).abs() <= volume_tol * va,
                    "{file}: bridge {key:?} volume {va:e} vs {vb:e}"
                )
            }
            (one, other) => {
                let (_, rupture) = *one.or(other).unwrap();
                let gap = pa.get(key).or(pb.get(key)).copied().unwrap_or(f64::NAN);
                let near = (gap - CUTOFF * r).abs() <= band || (gap - rupture).abs() <= band + 1e-5 * rupture;
                assert!(
                    near,
                    "{file}: bridge {key:?} (gap {gap:e} m, rupture {rupture:e} m) in one source only"
                );
                ambiguous_bridges += 1;
            }
        }
    }
    eprintln!(
        "{file}: {} pairs, {} bridges; {ambiguous_pairs} pairs and {ambiguous_bridges} bridges in one source only",
        pa.len(),
        ba.len()
    );
    (ambiguous_pairs, ambiguous_bridges)
}

fn side() -> f64 {
    let (min, max) = csv_box();
    max[0] - min[0]
}

#[test]
fn liggghts_data_files_give_the_csv_pairs_and_bridges() {
    for file in [
        "liggghts/peer_files/peer_cgs.data",
        "liggghts/peer_files/peer_si.data",
    ] {
        // Exact doubles (a few ulps through the cgs conversions); the box as the CSV's.
        let (p, b) = compare(file, "liggghts-data", true, 1e-14 * side(), 1e-12);
        assert_eq!((p, b), (0, 0), "{file}: with exact centres nothing is ambiguous");
    }
}

#[test]
fn liggghts_dumps_give_the_csv_pairs_and_bridges() {
    for file in [
        "liggghts/peer_files/peer_cgs.dump",
        "liggghts/peer_files/peer_si.dump",
    ] {
        // Atoms exact; the box from the dump's 6 digits, which moves images across it.
        let (p, b) = compare(file, "liggghts-dump", false, 5e-6 * side(), 1.5e-5);
        assert!(p + b <= 4, "{file}: {p} pairs and {b} bridges ambiguous");
    }
}

#[test]
fn yade_text_gives_the_csv_pairs_and_bridges() {
    let (p, b) = compare(
        "yade/peer_files/peer.txt",
        "yade-text",
        true,
        5e-6 * side(),
        1e-12,
    );
    assert!(p + b <= 4, "{p} pairs and {b} bridges ambiguous");
}

/// YADE ran the export's periodic-cell line: its cell (printed at 17 digits) is the box.
#[test]
fn yade_made_the_cell_the_export_states() {
    let text = std::fs::read_to_string(data_dir().join("yade/peer_files/cell.txt")).unwrap();
    let cell: Vec<f64> = text.split_whitespace().map(|v| v.parse().unwrap()).collect();
    let (min, max) = csv_box();
    assert_eq!(cell, (0..3).map(|k| max[k] - min[k]).collect::<Vec<_>>());
}
