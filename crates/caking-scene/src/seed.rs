//! The seed's REV (seed section 3.2, physics.md sections 6-7), defined once: the shipped
//! scene `scenes/rev-tensile.toml`, built into the library. `caking tensile`, validation's
//! figure 7, studies and energy-balance runs, and `cargo xtask bench` start from
//! [`rev_tensile`] and change the values they vary (particles, seed, liquid, speed, time
//! step, law, phases), so the materials are written in one place.

use std::path::Path;

use crate::file::SceneFile;
use crate::{Scene, SceneError};

/// The shipped scene's text.
pub const REV_TENSILE: &str = include_str!("../../../scenes/rev-tensile.toml");

/// The name the built-in scene's errors carry.
pub const REV_TENSILE_NAME: &str = "scenes/rev-tensile.toml";

/// The seed's REV tensile test as a scene value (a test checks that it parses and
/// validates).
pub fn rev_tensile() -> SceneFile {
    crate::parse(Path::new(REV_TENSILE_NAME), REV_TENSILE).expect("the shipped scene parses (tested)")
}

/// Validates and lowers a scene value named `name` (for its errors), relative file names
/// resolved in `dir`: the value is serialised to TOML and read back, so a made scene and a
/// scene file go through the same checks.
pub fn lower_value(name: &Path, dir: &Path, file: &SceneFile) -> Result<Scene, SceneError> {
    let text = file.to_toml().map_err(|e| SceneError::Invalid {
        path: name.display().to_string(),
        line: None,
        key: "scene".into(),
        message: format!("cannot be written as TOML: {e}"),
    })?;
    let parsed = crate::parse(name, &text)?;
    Scene::lower(name, &text, dir, parsed)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in scene parses and validates, and its value written as TOML reads back as
    /// the same value (what `caking tensile` and validation rely on).
    #[test]
    fn the_shipped_rev_scene_round_trips_through_toml() {
        let f = rev_tensile();
        let text = f.to_toml().expect("serialisable");
        let back = crate::parse(Path::new("round-trip.toml"), &text).expect("parses");
        assert_eq!(back, f);
        let mut small = f.clone();
        small.particles.packing.as_mut().expect("a packing").count = 60;
        let scene = lower_value(Path::new("small.toml"), Path::new("."), &small).expect("valid");
        assert_eq!(scene.spheres.len(), 60);
        assert_eq!(scene.phases.len(), 4);
    }
}
