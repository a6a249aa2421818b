//! Figure 7's error budget on synthetic study strengths (no REV runs): each part is the
//! relative change between the two study runs its source names, recomputed here by hand;
//! a study that did not run, or did not run figure 7's setting, gives an absent part (an
//! empty cell, no NaN); and the budget's line and CSV cells.

use caking_validation::fig7::{Fig7Config, MULTIPLES, NU_REF};
use caking_validation::fig7_budget::{
    budget, csv_cells, line, Measured, Part, SaturationBudget, SpeedCheck, Study, StudyStrengths, CSV_COLUMNS,
};
use caking_validation::studies::{Law, RevSpec};

/// Figure 7's quick run on `particles` at `saturation` (packing 1, 0.1 m/s), as the studies
/// run it.
fn at(particles: usize, saturation: f64) -> RevSpec {
    RevSpec {
        particles,
        ..Fig7Config::quick().spec(saturation, 1, 0.1)
    }
}

fn measured(spec: RevSpec, strength: f64) -> Measured {
    Measured { spec, strength }
}

const DT: f64 = 2.5e-9;
const NU: f64 = 4.0 * NU_REF;

/// Studies shaped as validate's quick ones (1 000 particles for the time step and the law,
/// 100 for the speed, three sizes of three packings), with made-up strengths.
fn studies() -> StudyStrengths {
    let dt = [
        (0.25, 14_050.0),
        (0.5, 14_100.0),
        (1.0, 14_300.0),
        (2.0, 15_000.0),
    ]
    .iter()
    .map(|&(f, s)| {
        measured(
            RevSpec {
                dt: f * DT,
                ..at(1000, NU)
            },
            s,
        )
    })
    .collect();
    let speed = [
        (1e-4, 9_000.0),
        (1e-3, 9_100.0),
        (3e-2, 9_150.0),
        (0.1, 9_300.0),
        (0.3, 9_900.0),
    ]
    .iter()
    .map(|&(v, s)| {
        measured(
            RevSpec {
                velocity: v,
                ..at(100, NU)
            },
            s,
        )
    })
    .collect();
    let mut law = Vec::new();
    for (l, strengths) in [
        (Law::Toroidal, [11_000.0, 13_000.0, 16_000.0]),
        (Law::YoungLaplace, [11_550.0, 14_050.0, 19_100.0]),
        (Law::Tabulated, [11_500.0, 14_000.0, 19_000.0]),
        (Law::WillettNumeric, [11_600.0, 14_100.0, 19_200.0]),
    ] {
        for (m, s) in [1.0, 4.0, 20.0].iter().zip(strengths) {
            law.push(measured(
                RevSpec {
                    law: l,
                    ..at(1000, m * NU_REF)
                },
                s,
            ));
        }
    }
    let mut size = Vec::new();
    for (n, strengths) in [
        (1000, [15_000.0, 15_500.0, 14_800.0]),
        (2500, [14_000.0, 14_300.0, 13_900.0]),
        (5000, [13_800.0, 14_100.0, 14_200.0]),
    ] {
        for (seed, s) in (1..).zip(strengths) {
            size.push(measured(RevSpec { seed, ..at(n, NU) }, s));
        }
    }
    StudyStrengths { speed, dt, law, size }
}

fn part(b: &SaturationBudget, study: Study) -> &Part {
    &b.parts[Study::ALL.iter().position(|s| *s == study).unwrap()]
}

/// The multiple of the law study's saturations (1, 4, 20) nearest in ratio to figure 7's
/// multiple `m`, the lower on a tie: 2 is as far from 1 as from 4.
fn nearest_measured(m: f64) -> u8 {
    if m <= 2.0 {
        1
    } else if m <= 8.0 {
        4
    } else {
        20
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-3)
}

#[test]
fn each_part_is_the_relative_change_between_the_runs_its_source_names() {
    let cfg = Fig7Config::quick();
    assert_eq!((cfg.dt, cfg.velocity, cfg.particles), (DT, 0.1, 2500));
    let b = budget(&cfg, Some(&studies()), None);
    assert_eq!(b.len(), MULTIPLES.len());
    // Time step: half figure 7's step against figure 7's, on the study's REV.
    let dt = 14_100.0 / 14_300.0 - 1.0;
    // Speed: of the speeds below 0.1 m/s, 0.03 m/s is nearest to half (in ratio).
    let speed = 9_150.0 / 9_300.0 - 1.0;
    // Size: the mean of the three largest REVs against the three at 2 500 particles.
    let size = (13_800.0 + 14_100.0 + 14_200.0) / (14_000.0 + 14_300.0 + 13_900.0) - 1.0;
    // Law, by figure 7's multiple: the exact law (not its table) against the toroidal one at
    // the nearest saturation the study ran (1 for 2 on the tie of ratio 2 with 4, 4 for 8,
    // 20 for 12).
    let law = |m: f64| match nearest_measured(m) {
        1 => 11_550.0 / 11_000.0 - 1.0,
        4 => 14_050.0 / 13_000.0 - 1.0,
        _ => 19_100.0 / 16_000.0 - 1.0,
    };
    for (row, m) in b.iter().zip(MULTIPLES) {
        assert_eq!(row.saturation, m * NU_REF);
        for (study, want) in [
            (Study::TimeStep, dt),
            (Study::Speed, speed),
            (Study::Size, size),
            (Study::Law, law(m)),
        ] {
            let got = part(row, study).relative.expect("measured");
            assert!(
                got.is_finite() && close(got, want),
                "{study:?} at {m}: {got} vs {want}"
            );
        }
        let source = |s: Study| part(row, s).source.as_str();
        assert!(
            source(Study::TimeStep).starts_with(&format!(
                "the time-step study (campaigns/study-dt.toml): dt 1.25e-9 s against figure 7's 2.5e-9 s \
                 (the study's most refined dt, 6.25e-10 s, gives {:+.2} %); 1000 particles, packing 1, nu 2.56 %, 0.1 m/s",
                100.0 * (14_050.0 / 14_300.0 - 1.0)
            )),
            "{}",
            source(Study::TimeStep)
        );
        assert!(
            source(Study::Speed).starts_with(&format!(
                "the speed study (campaigns/study-speed.toml): speed 3e-2 m/s against figure 7's 1e-1 m/s \
                 (the study's most refined speed, 1e-4 m/s, gives {:+.2} %); 100 particles",
                100.0 * (9_000.0 / 9_300.0 - 1.0)
            )),
            "{}",
            source(Study::Speed)
        );
        assert!(
            source(Study::Size).starts_with("the size study (campaigns/study-size.toml): mean of 3 packings at 5000 particles against 3 at figure 7's 2500; nu 2.56 %"),
            "{}",
            source(Study::Size)
        );
        let measured_at = f64::from(nearest_measured(m));
        let at = if measured_at == m {
            format!("at nu {:.2} %, this row's", measured_at * 0.64)
        } else {
            format!(
                "at nu {:.2} %, the study's nearest to this row's {:.2} %",
                measured_at * 0.64,
                m * 0.64
            )
        };
        assert!(
            source(Study::Law).contains(&format!(
                "exact Young-Laplace bridge against the toroidal law {at}; 1000 particles"
            )),
            "{}",
            source(Study::Law)
        );
    }
}

#[test]
fn a_study_that_did_not_run_gives_an_absent_part() {
    let cfg = Fig7Config::quick();
    for row in budget(&cfg, None, None) {
        for p in &row.parts {
            assert_eq!(p.relative, None);
            assert!(
                p.source.starts_with("not measured in this run: the "),
                "{}",
                p.source
            );
        }
        assert!(csv_cells(&row).iter().step_by(2).all(String::is_empty));
    }
    let mut some = studies();
    some.dt.clear();
    for row in budget(&cfg, Some(&some), None) {
        let dt = part(&row, Study::TimeStep);
        assert_eq!(dt.relative, None);
        assert_eq!(
            dt.source,
            "not measured in this run: the time-step study (campaigns/study-dt.toml) did not run"
        );
        assert!(part(&row, Study::Speed).relative.is_some());
    }
}

#[test]
fn a_study_without_figure_7s_setting_or_a_refined_one_gives_an_absent_part() {
    let mut cfg = Fig7Config::quick();
    let mut s = studies();
    // Figure 7's step not in the time-step study; figure 7's size is the largest measured.
    s.dt.retain(|m| m.spec.dt != DT);
    cfg.particles = 5000;
    // A zero toroidal strength leaves no finite law part at 0.64 %.
    s.law[0].strength = 0.0;
    let b = budget(&cfg, Some(&s), None);
    let dt = part(&b[0], Study::TimeStep);
    assert_eq!(dt.relative, None);
    assert!(
        dt.source.contains("did not run figure 7's dt 2.5e-9 s"),
        "{}",
        dt.source
    );
    let size = part(&b[0], Study::Size);
    assert_eq!(size.relative, None);
    assert!(
        size.source
            .contains("ran no size above figure 7's 5000 particles"),
        "{}",
        size.source
    );
    assert_eq!(part(&b[0], Study::Law).relative, None);
    assert!(part(&b[2], Study::Law).relative.is_some());
    for row in &b {
        assert!(csv_cells(row)
            .iter()
            .all(|c| !c.contains("NaN") && !c.contains("inf")));
        assert!(!line(13_000.0, 200.0, 2, row).contains("NaN"));
    }
    // Nothing slower than figure 7's speed in the speed study.
    s.speed.retain(|m| m.spec.velocity >= 0.1);
    let speed = part(&budget(&Fig7Config::quick(), Some(&s), None)[0], Study::Speed).clone();
    assert_eq!(speed.relative, None);
    assert!(
        speed.source.contains("ran no speed below figure 7's 1e-1 m/s"),
        "{}",
        speed.source
    );
}

fn synthetic(parts: [Option<f64>; 4]) -> SaturationBudget {
    SaturationBudget {
        saturation: NU_REF,
        parts: parts.map(|relative| Part {
            relative,
            source: "a source, with a comma".into(),
        }),
    }
}

#[test]
fn the_line_and_the_csv_cells() {
    let b = synthetic([Some(-0.017), Some(0.005), Some(0.03), None]);
    // dt + speed + size = -1.7 + 0.5 + 3.0 = +1.8 %.
    assert_eq!(
        line(13_100.0, 210.0, 2, &b),
        "13.10 kPa +- 0.21 (packings) -1.70 % (dt) +0.50 % (speed) +3.00 % (size) (law not measured in this run); \
         dt + speed + size +1.80 %"
    );
    assert_eq!(
        line(13_100.0, 0.0, 1, &synthetic([None; 4])),
        "13.10 kPa (one packing: no scatter) (dt not measured in this run) (speed not measured in this run) \
         (size not measured in this run) (law not measured in this run)"
    );
    let cells = csv_cells(&b);
    assert_eq!(cells.len(), CSV_COLUMNS.len());
    // Percent, full precision, then the source; empty where absent.
    assert!(close(cells[0].parse::<f64>().unwrap(), -1.7), "{}", cells[0]);
    assert_eq!(cells[1], "a source, with a comma");
    assert!(close(cells[4].parse::<f64>().unwrap(), 3.0), "{}", cells[4]);
    assert_eq!(cells[6], "");
    assert!(close(cells[8].parse::<f64>().unwrap(), 1.8), "{}", cells[8]);
    assert_eq!(CSV_COLUMNS[8], "discretisation_percent");
    // The law part does not enter the sum; a missing discretisation part leaves it empty.
    let with_law = synthetic([Some(-0.017), Some(0.005), Some(0.03), Some(0.2)]);
    assert!(close(with_law.discretisation().unwrap(), 0.018));
    let no_size = synthetic([Some(-0.017), Some(0.005), None, Some(0.2)]);
    assert_eq!(no_size.discretisation(), None);
    assert_eq!(csv_cells(&no_size)[8], "");
    assert!(!line(13_100.0, 210.0, 2, &no_size).contains("dt + speed + size"));
    for (k, study) in Study::ALL.iter().enumerate() {
        assert_eq!(CSV_COLUMNS[2 * k], format!("{}_part_percent", study.name()));
        assert_eq!(CSV_COLUMNS[2 * k + 1], format!("{}_source", study.name()));
    }
}

/// Figure 7's own speed check (half its speed, on its own REV) gives the speed part, with or
/// without the studies; the speed study's part is then named in the source. A check that is
/// not slower than figure 7 leaves the study's part.
#[test]
fn figure_7s_own_speed_check_gives_the_speed_part() {
    let cfg = Fig7Config::quick();
    let check = SpeedCheck {
        default: measured(at(2500, NU), 13_224.0),
        slower: measured(
            RevSpec {
                velocity: 0.05,
                ..at(2500, NU)
            },
            13_361.0,
        ),
    };
    let own = 13_361.0 / 13_224.0 - 1.0;
    for studies in [None, Some(studies())] {
        for row in budget(&cfg, studies.as_ref(), Some(&check)) {
            let p = part(&row, Study::Speed);
            assert!(close(p.relative.unwrap(), own), "{p:?}");
            assert!(
                p.source
                    .starts_with("figure 7's own speed check: 0.05 m/s against figure 7's 0.1 m/s on its REV (2500 particles"),
                "{}",
                p.source
            );
            assert_eq!(
                p.source
                    .contains("the speed study (campaigns/study-speed.toml) gives -1.61 %"),
                studies.is_some(),
                "{}",
                p.source
            );
        }
    }
    let not_slower = SpeedCheck {
        slower: measured(at(2500, NU), 13_000.0),
        ..check
    };
    let b = budget(&cfg, Some(&studies()), Some(&not_slower));
    assert!(close(
        part(&b[0], Study::Speed).relative.unwrap(),
        9_150.0 / 9_300.0 - 1.0
    ));
}

/// The size study reaches figure 7's REV where it stops below it (the seed's 10 000
/// spheres: that size on 3 packings and 20 000 on 2, in the study's protocol), so that the
/// budget has a size part there; a figure 7 the study already covers leaves it as it is.
#[test]
fn the_size_study_reaches_figure_7s_rev() {
    use caking_validation::studies::Job;
    use caking_validation::studies_report::StudyConfig;
    let quick = StudyConfig::quick();
    assert_eq!(quick.clone().reaching(2500).sizes, quick.sizes);
    assert_eq!(quick.clone().reaching(5000).sizes, quick.sizes);
    let seed_rev = quick.clone().reaching(10_000);
    assert_eq!(seed_rev.sizes[..quick.sizes.len()], quick.sizes[..]);
    assert_eq!(seed_rev.sizes[quick.sizes.len()..], [(10_000, 3), (20_000, 2)]);
    let count = |n: usize| {
        seed_rev
            .size_jobs()
            .iter()
            .filter(|j| matches!(j, Job::Rev(s) if s.particles == n))
            .count()
    };
    assert_eq!((count(10_000), count(20_000)), (3, 2));
}
