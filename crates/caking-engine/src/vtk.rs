//! ParaView output: binary VTK XML snapshots (`.vtu`, appended raw data) of the particles and
//! of the bridge network, and the `.pvd` collection that lists snapshots with their times.
//!
//! A snapshot is two UnstructuredGrid files. The particles: one point and one vertex cell per
//! sphere, with point data `radius` [m], `id`, `velocity` [m/s], `angular_velocity` [rad/s],
//! `force` and `torque` of the last step [N, N m], `coordination` (touching contacts),
//! `bridges` (live bridges) and `group` (the kinematic group, -1 for a free particle). The
//! bridges: one line cell per bridge, from the centre of i to the nearest image of j (a
//! bridge across a periodic boundary may end outside the box), with cell data `force` (the
//! magnitude of the last evaluation [N], attraction positive), `volume` [m^3], `gap` (the
//! surface-to-surface distance of the drawn positions [m]) and the particle ids `i`, `j`.
//!
//! The arrays follow the XML header in one appended block (`encoding="raw"`, each array
//! preceded by its length in bytes as a little-endian `UInt64`), as VTK's XML writers do.

use std::fmt::Write as _;

use crate::capillary::Wetting;
use crate::contact::ContactLaw;
use crate::particles::Motion;
use crate::sim::Simulation;
use crate::vec3::Vec3;

/// The two files of one snapshot.
#[derive(Debug, Clone, PartialEq)]
pub struct VtkSnapshot {
    /// Simulated time of the state [s].
    pub time: f64,
    /// The particles' `.vtu` bytes.
    pub particles: Vec<u8>,
    /// The bridge network's `.vtu` bytes.
    pub bridges: Vec<u8>,
}

/// One data array of a grid: its name, VTK type, component count and little-endian bytes.
struct Array {
    name: &'static str,
    vtk_type: &'static str,
    components: usize,
    bytes: Vec<u8>,
}

impl Array {
    fn f64s(name: &'static str, values: impl Iterator<Item = f64>) -> Self {
        Array {
            name,
            vtk_type: "Float64",
            components: 1,
            bytes: values.flat_map(f64::to_le_bytes).collect(),
        }
    }

    fn vectors<'a>(name: &'static str, values: impl Iterator<Item = &'a Vec3>) -> Self {
        Array {
            name,
            vtk_type: "Float64",
            components: 3,
            bytes: values
                .flat_map(|v| [v.x, v.y, v.z])
                .flat_map(f64::to_le_bytes)
                .collect(),
        }
    }

    fn i64s(name: &'static str, values: impl Iterator<Item = i64>) -> Self {
        Array {
            name,
            vtk_type: "Int64",
            components: 1,
            bytes: values.flat_map(i64::to_le_bytes).collect(),
        }
    }

    fn i32s(name: &'static str, values: impl Iterator<Item = i32>) -> Self {
        Array {
            name,
            vtk_type: "Int32",
            components: 1,
            bytes: values.flat_map(i32::to_le_bytes).collect(),
        }
    }
}

/// An UnstructuredGrid with its points, cells and data, written as binary VTK XML.
struct Grid {
    points: Vec<Vec3>,
    /// Point ids of each cell, all of one VTK cell type.
    cells: Vec<Vec<i64>>,
    cell_type: u8,
    point_data: Vec<Array>,
    cell_data: Vec<Array>,
}

impl Grid {
    fn into_bytes(self) -> Vec<u8> {
        let mut connectivity = Vec::new();
        let mut offsets = Vec::with_capacity(self.cells.len());
        for c in &self.cells {
            connectivity.extend_from_slice(c);
            offsets.push(connectivity.len() as i64);
        }
        let geometry = [
            Array::vectors("Points", self.points.iter()),
            Array::i64s("connectivity", connectivity.into_iter()),
            Array::i64s("offsets", offsets.into_iter()),
            Array {
                name: "types",
                vtk_type: "UInt8",
                components: 1,
                bytes: vec![self.cell_type; self.cells.len()],
            },
        ];
        let mut xml = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
             byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n",
        );
        let _ = writeln!(
            xml,
            "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
            self.points.len(),
            self.cells.len()
        );
        let mut blocks: Vec<&[u8]> = Vec::new();
        let sections: [(&str, &[Array]); 2] =
            [("PointData", &self.point_data), ("CellData", &self.cell_data)];
        let mut offset = 0usize;
        for (tag, arrays) in sections {
            let _ = writeln!(xml, "<{tag}>");
            for a in arrays {
                declare_array(&mut xml, a, &mut offset);
                blocks.push(&a.bytes);
            }
            let _ = writeln!(xml, "</{tag}>");
        }
        xml.push_str("<Points>\n");
        declare_array(&mut xml, &geometry[0], &mut offset);
        blocks.push(&geometry[0].bytes);
        xml.push_str("</Points>\n<Cells>\n");
        for a in &geometry[1..] {
            declare_array(&mut xml, a, &mut offset);
            blocks.push(&a.bytes);
        }
        xml.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");
        let mut out = xml.into_bytes();
        out.reserve(offset + 32);
        for b in blocks {
            out.extend_from_slice(&(b.len() as u64).to_le_bytes());
            out.extend_from_slice(b);
        }
        out.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
        out
    }
}

/// Declares `a` in the XML header at the appended-data `offset` and moves the offset past
/// its length header and bytes.
fn declare_array(xml: &mut String, a: &Array, offset: &mut usize) {
    let name = if a.name == "Points" {
        String::new()
    } else {
        format!(" Name=\"{}\"", a.name)
    };
    let _ = writeln!(
        xml,
        "<DataArray type=\"{}\"{name} NumberOfComponents=\"{}\" format=\"appended\" offset=\"{offset}\"/>",
        a.vtk_type, a.components
    );
    *offset += 8 + a.bytes.len();
}

impl<C: ContactLaw, W: Wetting> Simulation<C, W> {
    /// The binary VTK snapshot of the current state (see the module documentation).
    pub fn vtk(&self) -> VtkSnapshot {
        VtkSnapshot {
            time: self.time,
            particles: self.particles_grid().into_bytes(),
            bridges: self.bridges_grid().into_bytes(),
        }
    }

    /// Touching contacts of each particle (the pairs whose spheres overlap and carry a
    /// force, as [`Simulation::observe`] counts them).
    fn coordination(&self) -> Vec<i32> {
        let p = &self.particles;
        let mut z = vec![0i32; p.len()];
        for (k, &(i, j)) in self.neighbours.pairs.iter().enumerate() {
            if !self.pair_force[k].touching() {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let dist = self.domain.min_image(p.position[j] - p.position[i]).norm();
            if dist < p.radius[i] + p.radius[j] {
                z[i] += 1;
                z[j] += 1;
            }
        }
        z
    }

    fn particles_grid(&self) -> Grid {
        let p = &self.particles;
        let n = p.len();
        let mut bridges = vec![0i32; n];
        for b in self.wetting.bridges() {
            bridges[b.i as usize] += 1;
            bridges[b.j as usize] += 1;
        }
        let group = p.motion.iter().map(|m| match m {
            Motion::Free => -1,
            Motion::Kinematic { group } => *group as i32,
        });
        Grid {
            points: p.position.clone(),
            cells: (0..n as i64).map(|k| vec![k]).collect(),
            cell_type: 1, // VTK_VERTEX
            point_data: vec![
                Array::f64s("radius", p.radius.iter().copied()),
                Array::i64s("id", 0..n as i64),
                Array::vectors("velocity", p.velocity.iter()),
                Array::vectors("angular_velocity", p.angular_velocity.iter()),
                Array::vectors("force", p.force.iter()),
                Array::vectors("torque", p.torque.iter()),
                Array::i32s("coordination", self.coordination().into_iter()),
                Array::i32s("bridges", bridges.into_iter()),
                Array::i32s("group", group),
            ],
            cell_data: Vec::new(),
        }
    }

    fn bridges_grid(&self) -> Grid {
        let p = &self.particles;
        let bridges = self.wetting.bridges();
        let (pairs, evals) = (self.wetting.last_pairs(), self.wetting.evaluations());
        let mut points = Vec::with_capacity(2 * bridges.len());
        let (mut force, mut gap) = (Vec::new(), Vec::new());
        for b in bridges {
            let (i, j) = (b.i as usize, b.j as usize);
            let d = self.domain.min_image(p.position[j] - p.position[i]);
            points.push(p.position[i]);
            points.push(p.position[i] + d);
            gap.push(d.norm() - p.radius[i] - p.radius[j]);
            // The last evaluation of this pair (the pairs are sorted by (i, j)); a bridge
            // not evaluated yet (restored, before the first step) has none: 0.
            let e = pairs.binary_search(&(b.i, b.j)).ok().and_then(|k| evals.get(k));
            force.push(e.map_or(0.0, |e| e.magnitude));
        }
        Grid {
            points,
            cells: (0..bridges.len() as i64)
                .map(|k| vec![2 * k, 2 * k + 1])
                .collect(),
            cell_type: 3, // VTK_LINE
            point_data: Vec::new(),
            cell_data: vec![
                Array::f64s("force", force.into_iter()),
                Array::f64s("volume", bridges.iter().map(|b| b.volume)),
                Array::f64s("gap", gap.into_iter()),
                Array::i64s("i", bridges.iter().map(|b| i64::from(b.i))),
                Array::i64s("j", bridges.iter().map(|b| i64::from(b.j))),
            ],
        }
    }
}

/// The `.pvd` collection of `snapshots`, each `(time [s], file name)`, in the order given:
/// ParaView shows the files as one series on the simulated time axis.
pub fn pvd(snapshots: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (time, file) in snapshots {
        let _ = writeln!(s, "<DataSet timestep=\"{time:e}\" part=\"0\" file=\"{file}\"/>");
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}
