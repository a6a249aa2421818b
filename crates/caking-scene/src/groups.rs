//! Checks of the particles a scene lists and lowering of its kinematic groups (`[[group]]`):
//! every value finite, one group per particle, ids or a slab but not both, no empty group.

use std::path::Path;

use caking_engine::{Sphere, Vec3};

use crate::file::{GroupTable, SphereTable};
use crate::lower::{invalid_in, Group};
use crate::SceneError;

/// Checks inline spheres: finite position and velocity, a radius within the packing's
/// `RADIUS_RANGE`.
pub(crate) fn check_inline_spheres(path: &Path, text: &str, list: &[SphereTable]) -> Result<(), SceneError> {
    for (k, sp) in list.iter().enumerate() {
        let velocity = sp.velocity.unwrap_or([0.0; 3]);
        if !(sp.position.iter().chain(&velocity).all(|v| v.is_finite())
            && (caking_packing::RADIUS_RANGE.0..=caking_packing::RADIUS_RANGE.1).contains(&sp.radius))
        {
            return Err(invalid_in(
                path,
                text,
                "particles",
                "spheres",
                format!(
                    "sphere {k}: position {:?}, radius {} and velocity {velocity:?} must be finite, the \
                 radius from {:e} to {:e} m",
                    sp.position,
                    sp.radius,
                    caking_packing::RADIUS_RANGE.0,
                    caking_packing::RADIUS_RANGE.1
                ),
            ));
        }
    }
    Ok(())
}

/// Checks that there are particles and that no two share a centre (no contact normal).
pub(crate) fn check_centres(
    path: &Path,
    text: &str,
    spheres: &[Sphere],
    from_file: bool,
) -> Result<(), SceneError> {
    if spheres.is_empty() {
        return Err(invalid_in(path, text, "particles", "spheres", "no particles"));
    }
    // Two spheres with the same centre have no contact normal (0/0): refused by name.
    let mut centres = std::collections::HashMap::with_capacity(spheres.len());
    for (k, s) in spheres.iter().enumerate() {
        let key = [s.position.x, s.position.y, s.position.z].map(f64::to_bits);
        if let Some(first) = centres.insert(key, k) {
            let source = if from_file { "file" } else { "spheres" };
            return Err(invalid_in(
                path,
                text,
                "particles",
                source,
                format!("spheres {first} and {k} have the same centre {:?}", s.position),
            ));
        }
    }
    Ok(())
}

/// Lowers the `[[group]]` tables: errors name `group[N].key`.
pub(crate) fn lower_groups(
    path: &Path,
    text: &str,
    groups_in: &[GroupTable],
    spheres: &[Sphere],
) -> Result<Vec<Group>, SceneError> {
    let mut groups = Vec::new();
    // The group of each particle so far: a particle moves with one group at most.
    let mut group_of: Vec<Option<usize>> = vec![None; spheres.len()];
    for (k, g) in groups_in.iter().enumerate() {
        let at = |key: &str, message: String| SceneError::Invalid {
            path: path.display().to_string(),
            line: crate::locate_nth_key(text, "group", k, key),
            key: format!("group[{}].{key}", k + 1),
            message,
        };
        if !g.velocity.iter().all(|v| v.is_finite()) {
            return Err(at(
                "velocity",
                format!("group '{}': velocity {:?} must be finite", g.name, g.velocity),
            ));
        }
        if let Some(key) = ["min", "max"]
            .into_iter()
            .zip([g.min, g.max])
            .find_map(|(key, v)| v.filter(|v| v.is_nan()).map(|_| key))
        {
            return Err(at(key, format!("group '{}': {key} is NaN", g.name)));
        }
        if let (Some(lo), Some(hi)) = (g.min, g.max) {
            if lo > hi {
                return Err(at(
                    "max",
                    format!("group '{}': max {hi} is below min {lo}", g.name),
                ));
            }
        }
        let members: Vec<usize> = if let Some(ids) = &g.ids {
            if let Some(key) = [
                ("axis", g.axis.is_some()),
                ("min", g.min.is_some()),
                ("max", g.max.is_some()),
            ]
            .into_iter()
            .find_map(|(key, given)| given.then_some(key))
            {
                return Err(at(
                    key,
                    format!(
                        "group '{}': give either `ids` or a slab (`axis`, `min`, `max`), not both",
                        g.name
                    ),
                ));
            }
            if let Some(&bad_id) = ids.iter().find(|&&i| i >= spheres.len()) {
                return Err(at("ids", format!("group '{}': no particle {bad_id}", g.name)));
            }
            ids.clone()
        } else {
            let axis = match g.axis.as_deref() {
                Some("x") => 0,
                Some("y") => 1,
                Some("z") => 2,
                None => {
                    return Err(at(
                        "ids",
                        format!(
                            "group '{}': give its particles, as `ids` or a slab (`axis`, `min`, `max`)",
                            g.name
                        ),
                    ))
                }
                other => {
                    return Err(at(
                        "axis",
                        format!("group '{}': axis must be x, y or z, got {other:?}", g.name),
                    ))
                }
            };
            let (lo, hi) = (g.min.unwrap_or(f64::NEG_INFINITY), g.max.unwrap_or(f64::INFINITY));
            (0..spheres.len())
                .filter(|&i| (lo..=hi).contains(&spheres[i].position[axis]))
                .collect()
        };
        if members.is_empty() {
            // A group that moves nothing is a mistyped id list or a slab outside the box.
            return Err(at(
                if g.ids.is_some() { "ids" } else { "axis" },
                format!("group '{}' holds no particle", g.name),
            ));
        }
        for &id in &members {
            if let Some(first) = group_of[id].filter(|&first| first != k) {
                return Err(at(
                    if g.ids.is_some() { "ids" } else { "axis" },
                    format!(
                        "group '{}': particle {id} is already in group '{}' (a particle moves with one group)",
                        g.name, groups_in[first].name
                    ),
                ));
            }
            group_of[id] = Some(k);
        }
        groups.push(Group {
            name: g.name.clone(),
            velocity: Vec3::from_array(g.velocity),
            members,
        });
    }
    Ok(groups)
}
