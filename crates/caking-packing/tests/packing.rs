//! Integration tests of caking-packing: lattices with known answers, generated packings'
//! bounds, periodic images, determinism, files and bad input.

// Loops over the three axes index several arrays; `for k in 0..3` reads best.
#![allow(clippy::needless_range_loop)]

use caking_packing::{
    pack, pack_with, statistics, Boundary, Domain, PackOptions, PackRequest, Packing, PackingError,
    SizeDistribution, StatsOptions,
};
use rstest::rstest;

const R: f64 = 2.285e-6;

// ---------------------------------------------------------------------------------------
// Helpers independent of the crate's neighbour search.

/// Minimum-image separation, written here independently of the crate.
fn min_image(d: &Domain, a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    let mut s = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    for k in 0..3 {
        if d.periodic()[k] {
            let l = d.max[k] - d.min[k];
            s[k] -= l * (s[k] / l).round();
        }
    }
    s
}

/// All-pairs O(N^2) scan: (largest overlap / smaller radius, pairs with gap <= c R_eff).
fn brute_force(p: &Packing, c: f64) -> (f64, usize) {
    let (x, r) = (p.centres(), p.radii());
    let mut worst = 0.0f64;
    let mut within = 0;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let s = min_image(p.domain(), x[i], x[j]);
            let dist = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
            let gap = dist - r[i] - r[j];
            worst = worst.max(-gap / r[i].min(r[j]));
            let reff = 2.0 * r[i] * r[j] / (r[i] + r[j]);
            if gap <= c * reff {
                within += 1;
            }
        }
    }
    (worst, within)
}

fn request(n: usize, porosity: f64, periodic: [bool; 3], seed: u64) -> PackRequest {
    PackRequest {
        count: n,
        porosity,
        sizes: SizeDistribution::Mono { radius: R },
        periodic,
        seed,
    }
}

fn generate(req: &PackRequest) -> Packing {
    pack(req, &mut |_| {}).expect("packing generates").0
}

fn options(cutoffs: &[f64]) -> StatsOptions {
    StatsOptions {
        gap_cutoffs: cutoffs.to_vec(),
        ..StatsOptions::default()
    }
}

/// Simple cubic lattice of `n^3` touching spheres, spacing 2R, in a cube of side 2nR.
fn simple_cubic(n: usize, periodic: [bool; 3]) -> Packing {
    let mut centres = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                centres.push([
                    (2 * i + 1) as f64 * R,
                    (2 * j + 1) as f64 * R,
                    (2 * k + 1) as f64 * R,
                ]);
            }
        }
    }
    let domain = Domain::cube(
        2.0 * n as f64 * R,
        Boundary::periodic_or(periodic, Boundary::Walled),
    )
    .unwrap();
    let radii = vec![R; centres.len()];
    Packing::new(domain, centres, radii, None).unwrap()
}

/// FCC lattice of `n^3` cubic cells (4 spheres each), cell side a = 2 sqrt(2) R.
fn fcc(n: usize) -> Packing {
    let a = 2.0 * 2f64.sqrt() * R;
    let basis = [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]];
    let mut centres = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for b in &basis {
                    // Shift by a/4 so no centre sits exactly on the box face.
                    centres.push([
                        (i as f64 + b[0] + 0.25) * a,
                        (j as f64 + b[1] + 0.25) * a,
                        (k as f64 + b[2] + 0.25) * a,
                    ]);
                }
            }
        }
    }
    let domain = Domain::cube(n as f64 * a, [Boundary::Periodic; 3]).unwrap();
    let radii = vec![R; centres.len()];
    Packing::new(domain, centres, radii, None).unwrap()
}

// ---------------------------------------------------------------------------------------
// Lattices with known answers.

#[test]
fn simple_cubic_lattice_has_coordination_six_and_porosity_one_minus_pi_over_six() {
    let p = simple_cubic(4, [true; 3]);
    let s = statistics(&p, &options(&[0.3, 0.9])).unwrap();
    // Closed form 1 - pi/6 = 0.476401; only rounding of the box volume separates them.
    assert!((s.porosity - (1.0 - std::f64::consts::PI / 6.0)).abs() < 1e-12);
    assert!(
        (s.porosity - 0.4764).abs() < 1e-4,
        "physics.md / issue value 0.4764"
    );
    // Every sphere touches 6 neighbours, the boundary ones through periodic images.
    assert_eq!(s.contacts.coordination, 6.0);
    assert_eq!(s.shells[0].coordination, 6.0);
    // Second shell at distance 2 sqrt(2) R, gap 0.828 R: within 0.9 R, 12 more.
    assert_eq!(s.shells[1].coordination, 18.0);
    // Axis-aligned bonds: fabric exactly I/3, anisotropy 0 (to rounding).
    let f = s.shells[0].fabric.as_ref().unwrap();
    assert!(f.anisotropy < 1e-12);
    // Steinhardt et al. 1983 / Mickel et al. 2013: simple cubic Q6 = 0.35355.
    let q = s.shells[0].order.as_ref().unwrap();
    assert!((q.q6_global - 0.35355).abs() < 5e-5, "Q6 = {}", q.q6_global);
    assert!((q.q6_local_mean - 0.35355).abs() < 5e-5);
    // All pairs touch: overlap is only rounding of the lattice positions.
    assert!(s.max_overlap < 1e-12);
    assert_eq!(
        s.gap_histogram.counts[0] + s.gap_histogram.overlapping,
        3 * p.len()
    );
}

#[test]
fn fcc_lattice_has_coordination_twelve_porosity_0_2595_and_q6_0_5745() {
    let p = fcc(3);
    let s = statistics(&p, &options(&[0.3])).unwrap();
    // Closed form 1 - pi/(3 sqrt 2) = 0.259519.
    assert!((s.porosity - (1.0 - std::f64::consts::PI / (3.0 * 2f64.sqrt()))).abs() < 1e-12);
    assert!((s.porosity - 0.2595).abs() < 1e-4, "issue value 0.2595");
    assert_eq!(s.contacts.coordination, 12.0);
    assert_eq!(s.shells[0].coordination, 12.0);
    let f = s.shells[0].fabric.as_ref().unwrap();
    // FCC nearest-neighbour directions <110> have a cubic-symmetric fabric: exactly I/3.
    assert!(f.anisotropy < 1e-12);
    let q = s.shells[0].order.as_ref().unwrap();
    // Steinhardt et al. 1983 / Mickel et al. 2013: FCC Q6 = 0.57452.
    assert!((q.q6_global - 0.57452).abs() < 5e-5, "Q6 = {}", q.q6_global);
    // Every sphere of a perfect crystal is crystal-like.
    assert_eq!(q.crystalline_fraction, 1.0);
}

#[test]
fn walls_remove_the_periodic_bonds_across_the_box() {
    // Walls along z: the n^2 bonds that wrapped around z are gone, z = (3N - n^2) 2 / N.
    let n = 4;
    let p = simple_cubic(n, [true, true, false]);
    let s = statistics(&p, &options(&[0.3])).unwrap();
    let count = (n * n * n) as f64;
    assert_eq!(
        s.contacts.coordination,
        (3.0 * count - (n * n) as f64) * 2.0 / count
    );
}

#[test]
fn overlap_across_a_periodic_face_is_found_and_not_across_a_wall() {
    let side = 10.0 * R;
    // Centres 0.5 R and L - 1.0 R apart along x: 1.5 R through the face, overlap 0.5 R.
    let centres = vec![[0.5 * R, 5.0 * R, 5.0 * R], [side - 1.0 * R, 5.0 * R, 5.0 * R]];
    let p = Packing::new(
        Domain::cube(side, [Boundary::Periodic; 3]).unwrap(),
        centres,
        vec![R, R],
        None,
    )
    .unwrap();
    let s = statistics(&p, &options(&[0.3])).unwrap();
    assert!((s.max_overlap - 0.5).abs() < 1e-9, "overlap {}", s.max_overlap);
    assert_eq!(s.contacts.pairs, 1);
    assert_eq!(s.gap_histogram.overlapping, 1);
    // The same pair with walls along x (spheres moved inside): no pair at all.
    let centres = vec![[1.0 * R, 5.0 * R, 5.0 * R], [side - 1.0 * R, 5.0 * R, 5.0 * R]];
    let p = Packing::new(
        Domain::cube(side, [Boundary::Walled, Boundary::Periodic, Boundary::Periodic]).unwrap(),
        centres,
        vec![R, R],
        None,
    )
    .unwrap();
    let s = statistics(&p, &options(&[0.3])).unwrap();
    assert_eq!(s.max_overlap, 0.0);
    assert_eq!(s.shells[0].pairs, 0);
    assert!(s.shells[0].fabric.is_none() && s.shells[0].order.is_none());
}

#[test]
fn cell_list_finds_the_same_pairs_as_all_pairs_in_boxes_one_to_three_cells_wide() {
    // Random centres (no packing algorithm) in boxes where the pair range is close to half
    // the side, so the cell grid has only one, two or three cells per axis.
    // The statistics reach (2 + 0.3) R, so a box of 5 R (range < L/2) has 2 cells per axis.
    for (side_in_r, count) in [(4.7, 12), (5.0, 12), (7.0, 30), (9.0, 60)] {
        let side = side_in_r * R;
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let centres: Vec<[f64; 3]> = (0..count)
            .map(|_| [next() * side, next() * side, next() * side])
            .collect();
        let p = Packing::new(
            Domain::cube(side, [Boundary::Periodic; 3]).unwrap(),
            centres,
            vec![R; count],
            None,
        )
        .unwrap();
        let opts = StatsOptions {
            histogram_max: 0.3,
            ..options(&[0.3])
        };
        let s = statistics(&p, &opts).unwrap();
        let (worst, within) = brute_force(&p, 0.3);
        assert_eq!(s.shells[0].pairs, within, "side {side_in_r} R");
        assert!((s.max_overlap - worst).abs() < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------
// Generated packings.

#[rstest]
#[case::loose_periodic(1500, 0.70, [true; 3])]
#[case::seed_porosity_periodic(1500, 0.50, [true; 3])]
#[case::dense_periodic(1500, 0.42, [true; 3])]
#[case::near_random_close_packing(1500, 0.38, [true; 3])]
#[case::walls_z(1500, 0.50, [true, true, false])]
#[case::walls_everywhere(1500, 0.55, [false; 3])]
fn generated_packing_meets_porosity_overlap_and_box_bounds(
    #[case] n: usize,
    #[case] porosity: f64,
    #[case] periodic: [bool; 3],
) {
    let p = generate(&request(n, porosity, periodic, 7));
    assert_eq!(p.len(), n);
    // The promised accuracy: within +-0.002 of the target (by construction it is exact to rounding).
    assert!((p.porosity() - porosity).abs() <= 0.002);
    // The promise: largest overlap under 1e-3 R, checked by an all-pairs scan with minimum images.
    let (worst, _) = brute_force(&p, 0.0);
    assert!(worst < 1e-3, "largest overlap {worst}");
    // No sphere outside a wall; periodic centres inside the box.
    let d = p.domain();
    for (c, &r) in p.centres().iter().zip(p.radii()) {
        for k in 0..3 {
            if d.periodic()[k] {
                assert!(c[k] >= d.min[k] && c[k] < d.max[k]);
            } else {
                assert!(
                    c[k] - r >= d.min[k] && c[k] + r <= d.max[k],
                    "sphere outside wall {k}"
                );
            }
        }
    }
}

#[rstest]
#[case::lognormal("lognormal:2.285e-6,0.25")]
#[case::uniform("uniform:1.5e-6,3e-6")]
fn polydisperse_packing_meets_the_bounds(#[case] psd: &str) {
    let sizes: SizeDistribution = psd.parse().unwrap();
    let req = PackRequest {
        count: 1500,
        porosity: 0.45,
        sizes,
        periodic: [true; 3],
        seed: 3,
    };
    let p = generate(&req);
    assert!((p.porosity() - 0.45).abs() <= 0.002);
    let (worst, _) = brute_force(&p, 0.0);
    assert!(worst < 1e-3, "largest overlap {worst}");
    let r = p.radii();
    let (lo, hi) = r
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi / lo > 1.5, "radii are spread: {lo:e} .. {hi:e}");
}

#[test]
fn seed_porosity_packing_is_isotropic_and_amorphous() {
    let p = generate(&request(4000, 0.5, [true; 3], 11));
    let s = statistics(&p, &options(&[0.3])).unwrap();
    let shell = &s.shells[0];
    // Cell-list statistics agree with the all-pairs count.
    assert_eq!(shell.pairs, brute_force(&p, 0.3).1);
    // The promise: fabric within 5 % of isotropic. With ~13 000 bonds the sampling error of an
    // eigenvalue is ~1 % of 1/3, so 5 % has a wide margin.
    let f = shell.fabric.as_ref().unwrap();
    assert!(f.anisotropy < 0.05, "anisotropy {}", f.anisotropy);
    // No crystalline order: FCC gives Q6 = 0.5745 and crystalline fraction 1; random bonds
    // give Q6 ~ 1/sqrt(N_bonds) ~ 0.01. 0.05 separates the two by a factor 5 each way.
    let q = shell.order.as_ref().unwrap();
    assert!(q.q6_global < 0.05, "Q6 {}", q.q6_global);
    assert!(
        q.crystalline_fraction < 0.01,
        "crystalline fraction {}",
        q.crystalline_fraction
    );
    // A random packing at porosity 0.5 has a few partners per sphere within 0.3 R (Rumpf's
    // k eps ~ pi gives k ~ 6 at eps = 0.5): a loose sanity bound, not a reference value.
    assert!(
        shell.coordination > 3.0 && shell.coordination < 10.0,
        "z {}",
        shell.coordination
    );
}

#[test]
fn same_seed_gives_the_same_bytes_and_another_seed_does_not() {
    let req = request(800, 0.5, [true, true, false], 42);
    let a = generate(&req).to_csv_string();
    let b = generate(&req).to_csv_string();
    assert_eq!(a, b);
    let c = generate(&PackRequest { seed: 43, ..req }).to_csv_string();
    assert_ne!(a, c);
}

#[test]
fn a_relaxation_that_runs_out_of_iterations_reports_jammed() {
    let options = PackOptions {
        max_iterations: 20,
        ..PackOptions::default()
    };
    match pack_with(&request(500, 0.40, [true; 3], 1), &options, &mut |_| {}) {
        Err(PackingError::Jammed {
            porosity,
            max_overlap,
            ..
        }) => {
            assert_eq!(porosity, 0.40);
            assert!(max_overlap > 0.0);
        }
        Err(other) => panic!("expected Jammed, got {other}"),
        Ok(_) => panic!("expected Jammed, got a packing"),
    }
}

#[test]
fn progress_is_reported_from_zero_to_one() {
    let mut seen = Vec::new();
    pack(&request(300, 0.5, [true; 3], 1), &mut |p| seen.push(p)).unwrap();
    assert_eq!(seen.first().unwrap().stage, "place");
    assert_eq!(seen.last().unwrap().stage, "verify");
    assert!(
        seen.windows(2).all(|w| w[1].fraction >= w[0].fraction),
        "monotone"
    );
    assert_eq!(seen.last().unwrap().fraction, 1.0);
}

#[test]
fn too_few_spheres_for_a_periodic_box_is_an_error() {
    let err = pack(&request(2, 0.5, [true; 3], 1), &mut |_| {}).unwrap_err();
    assert!(matches!(err, PackingError::BoxTooSmall { .. }), "{err}");
}

#[rstest]
#[case::porosity_low(request(100, 0.30, [true; 3], 1), "porosity")]
#[case::porosity_high(request(100, 0.75, [true; 3], 1), "porosity")]
#[case::porosity_nan(request(100, f64::NAN, [true; 3], 1), "porosity")]
#[case::no_spheres(request(0, 0.5, [true; 3], 1), "n")]
#[case::negative_radius(PackRequest { sizes: SizeDistribution::Mono { radius: -1e-6 }, ..request(100, 0.5, [true; 3], 1) }, "radius")]
#[case::infinite_radius(PackRequest { sizes: SizeDistribution::Mono { radius: f64::INFINITY }, ..request(100, 0.5, [true; 3], 1) }, "radius")]
fn impossible_requests_are_refused_naming_the_parameter(#[case] req: PackRequest, #[case] name: &str) {
    match pack(&req, &mut |_| {}) {
        Err(PackingError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
        other => panic!("expected InvalidParameter({name}), got {other:?}"),
    }
}

#[rstest]
#[case("mono:2e-6", SizeDistribution::Mono { radius: 2e-6 })]
#[case("uniform:1e-6,2e-6", SizeDistribution::Uniform { min: 1e-6, max: 2e-6 })]
#[case("lognormal:2e-6,0.3", SizeDistribution::LogNormal { median: 2e-6, sigma: 0.3 })]
fn size_distributions_parse(#[case] text: &str, #[case] expected: SizeDistribution) {
    assert_eq!(text.parse::<SizeDistribution>().unwrap(), expected);
}

#[rstest]
#[case("gamma:1,2")]
#[case("uniform:2e-6")]
#[case("uniform:3e-6,1e-6")]
#[case("uniform:1e-6,1e-4")]
#[case("lognormal:2e-6,0.9")]
#[case("lognormal:-2e-6,0.1")]
#[case("mono:abc")]
#[case("2e-6")]
fn bad_size_distributions_are_refused(#[case] text: &str) {
    assert!(text.parse::<SizeDistribution>().is_err(), "{text}");
}

// ---------------------------------------------------------------------------------------
// Files.

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-packing-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn csv_round_trip_is_bit_exact_and_leaves_no_temporary_file() {
    let p = generate(&request(300, 0.6, [true, false, true], 5));
    let dir = temp_dir("roundtrip");
    let path = dir.join("rev.csv");
    p.write_csv(&path).unwrap();
    let q = Packing::read_csv(&path).unwrap();
    assert_eq!(p, q);
    assert_eq!(q.seed(), Some(5));
    assert_eq!(q.porosity(), p.porosity());
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("rev.csv")]);
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("# box_min = "));
    assert!(lines[1].starts_with("# box_max = "));
    assert_eq!(lines[2], "# periodic = true false true");
    assert_eq!(lines[3], "# seed = 5");
    let stated: f64 = lines[4].strip_prefix("# porosity = ").unwrap().parse().unwrap();
    // The box is computed from the target, so the porosity is the target to rounding.
    assert!((stated - 0.6).abs() < 1e-12);
    assert_eq!(lines[5], "x,y,z,radius");
    assert_eq!(lines.len(), 6 + 300);
    std::fs::remove_dir_all(&dir).unwrap();
}

const GOOD: &str = "# box_min = 0 0 0\n# box_max = 1e-5 1e-5 1e-5\n# periodic = true true true\n\
                    # seed = 1\nx,y,z,radius\n5e-6,5e-6,5e-6,1e-6\n";

#[rstest]
#[case::unknown_key(GOOD.replace("# seed = 1", "# sed = 1"), 4)]
#[case::bad_number(GOOD.replace("5e-6,5e-6,5e-6", "5e-6,five,5e-6"), 6)]
#[case::missing_column(GOOD.replace("5e-6,5e-6,5e-6,1e-6", "5e-6,5e-6,1e-6"), 6)]
#[case::negative_radius(GOOD.replace(",1e-6\n", ",-1e-6\n"), 6)]
#[case::bad_header(GOOD.replace("x,y,z,radius", "x,y,z,r"), 5)]
#[case::bad_bool(GOOD.replace("true true true", "true yes true"), 3)]
#[case::porosity_mismatch(GOOD.replace("# seed = 1", "# porosity = 0.9"), 4)]
#[case::outside_wall(GOOD.replace("true true true", "true true false").replace("5e-6,5e-6,5e-6", "5e-6,5e-6,9.5e-6"), 6)]
#[case::missing_box(GOOD.replace("# box_max = 1e-5 1e-5 1e-5\n", ""), 1)]
fn malformed_csv_names_file_and_line(#[case] text: String, #[case] line: usize) {
    match Packing::from_csv_str(&text, "bad.csv") {
        Err(PackingError::Parse {
            path,
            line: got,
            message,
        }) => {
            assert_eq!(path, std::path::PathBuf::from("bad.csv"));
            assert_eq!(got, line, "{message}");
            let shown = PackingError::Parse {
                path,
                line: got,
                message,
            }
            .to_string();
            assert!(shown.starts_with(&format!("bad.csv:{line}: ")), "{shown}");
        }
        other => panic!("expected a parse error at line {line}, got {other:?}"),
    }
}

#[test]
fn good_csv_parses() {
    let p = Packing::from_csv_str(GOOD, "good.csv").unwrap();
    assert_eq!(p.len(), 1);
    assert_eq!(p.radii()[0], 1e-6);
    assert_eq!(p.domain().max.to_array(), [1e-5; 3]);
}

#[test]
fn liggghts_export_is_cgs_granular() {
    let p = Packing::from_csv_str(GOOD, "good.csv").unwrap();
    let text = p
        .to_liggghts_string(1500.0, caking_packing::io::Units::Cgs)
        .unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines.contains(&"1 atoms"));
    assert!(lines.contains(&"1 atom types"));
    assert!(lines.contains(&"0e0 1e-3 xlo xhi"), "box in cm: {text}");
    let atoms = lines.iter().position(|l| *l == "Atoms").unwrap();
    // atom-ID atom-type diameter[cm] density[g/cm^3] x y z [cm]
    let row: Vec<f64> = lines[atoms + 2]
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    // Exact up to the rounding of the unit conversion (a few ulps).
    for (got, want) in row.iter().zip([1.0, 1.0, 2e-4, 1.5, 5e-4, 5e-4, 5e-4]) {
        assert!((got - want).abs() <= 1e-15 * want, "{got} vs {want}");
    }
    assert!(p
        .to_liggghts_string(-1.0, caking_packing::io::Units::Cgs)
        .is_err());
}

#[test]
fn yade_export_is_x_y_z_r_in_si_without_blank_lines() {
    let p = Packing::from_csv_str(GOOD, "good.csv").unwrap();
    let text = p.to_yade_string();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "#format x_y_z_r");
    assert!(lines[1].starts_with('#'));
    // A box periodic on every axis: its cell as the Python YADE runs after the prefix.
    assert_eq!(
        lines[2],
        "# yade: O.periodic = True; O.cell.setBox(1e-5, 1e-5, 1e-5)"
    );
    assert_eq!(lines[3], "5e-6 5e-6 5e-6 1e-6");
    assert!(lines.iter().all(|l| !l.trim().is_empty()));
}

/// A packing's box is periodic or walled on every axis: an open axis (the engine's meaning
/// of a non-periodic axis) would leave its spheres unconfined.
#[test]
fn a_box_open_on_an_axis_is_refused() {
    let open = Domain::cube(10.0 * R, [Boundary::Periodic, Boundary::Periodic, Boundary::Open]).unwrap();
    let err = Packing::new(open, vec![[5.0 * R; 3]], vec![R], None).unwrap_err();
    assert!(err.to_string().contains("open along z"), "{err}");
}
