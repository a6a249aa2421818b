//! `cargo xtask`: project automation (validate, reference, bench, tidy).

mod bench;
mod reference;
mod tidy;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("validate") => caking_validation::run_validate(&args[1..]),
        Some("reference") => reference::main(&args[1..]),
        Some("bench") => bench::main(&args[1..]),
        Some("tidy") => tidy::main(&args[1..]),
        _ => {
            eprintln!("usage: cargo xtask <validate [--full | --quick | --seed-rev] [--no-bench] [--only bridges,accuracy,peers,fig7,studies] [--fig7-particles N] [--fig7-velocity V] [--fig7-seeds K] [--fig7-displacement R] [--fig7-free-rest K] | reference [--case NAME] [--check] | bench [--peers] | tidy>");
            std::process::exit(2);
        }
    }
}
