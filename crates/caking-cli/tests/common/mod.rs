//! Helpers shared by the CLI's test binaries.

/// The shipped tensile scene with a tiny REV (60 particles) and a pull to
/// `displacement_radii` R.
pub fn tiny_scene_text(displacement_radii: &str) -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/rev-tensile.toml"
    ))
    .unwrap();
    let swap = |t: String, from: &str, to: &str| {
        assert!(t.contains(from), "the shipped scene has `{from}`");
        t.replacen(from, to, 1)
    };
    let text = swap(text, "\ncount = 1000\n", "\ncount = 60\n");
    let text = swap(text, "seed = 1\n", "seed = 3\n");
    let text = swap(text, "saturation = 0.0064", "saturation = 0.0128");
    let text = swap(text, "velocity = 0.1 ", "velocity = 0.3 ");
    swap(
        text,
        "displacement_radii = 1.0",
        &format!("displacement_radii = {displacement_radii}"),
    )
}

/// The XML header of a binary VTK file (the text before its appended data).
#[allow(dead_code)]
pub fn header(path: &std::path::Path) -> String {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let end = bytes
        .windows(13)
        .position(|w| w == b"<AppendedData")
        .unwrap_or(bytes.len());
    String::from_utf8_lossy(&bytes[..end]).into_owned()
}

/// Four runs of the seed's REV on 60 particles: two saturations x two packings, a checkpoint
/// every 100 steps.
#[allow(dead_code)] // used by the campaign and Slurm tests only
pub const TINY_CAMPAIGN: &str = "[campaign]\nbase = \"seed\"\nmean_over = [\"particles.packing.seed\"]\n\n[set]\n\
    \"particles.packing.count\" = 60\n\"phase[tensile].velocity\" = 0.3\n\"phase[tensile].displacement_radii\" = 0.1\n\
    \"output.checkpoint_every\" = 100\n\n\
    [[sweep]]\nkey = \"phase[distribute_liquid].saturation\"\nvalues = [1, 2]\ntimes = 0.0064\n\n\
    [[sweep]]\nkey = \"particles.packing.seed\"\nvalues = [3, 4]\n";
