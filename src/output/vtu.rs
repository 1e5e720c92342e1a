//! VTK XML UnstructuredGrid (`.vtu`, ASCII, version 1.0) of particles as vertex
//! cells, and the ParaView `.pvd` collection that makes a time series of them.

use super::float_text::push_exp;
use crate::particles::Particles;
use std::fmt::Write;

/// `{:e}`-style text of v and a newline.
fn value_line(s: &mut String, v: f64) {
    push_exp(s, v);
    s.push('\n');
}

/// A 3-vector (a, b, 0) as one line.
fn pair_line(s: &mut String, a: f64, b: f64) {
    push_exp(s, a);
    s.push(' ');
    push_exp(s, b);
    s.push_str(" 0\n");
}

/// One `.vtu` document for all particles (fluid and wall). Point data: velocity
/// [m/s], density [kg/m³], pressure [Pa], phase (0 water, 1 air, 2 wall),
/// concentration C [kg/m³].
pub fn vtu_document(p: &Particles, extra: &[super::columns::ExtraColumn]) -> String {
    let n = p.len();
    let mut s = String::with_capacity(200 + n * 160);
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n");
    let _ = writeln!(s, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">");
    s.push_str("<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    s.push_str("<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for i in 0..n {
        pair_line(&mut s, p.vx[i], p.vz[i]);
    }
    s.push_str("</DataArray>\n<DataArray type=\"Float64\" Name=\"density\" format=\"ascii\">\n");
    for i in 0..n {
        value_line(&mut s, p.rho[i]);
    }
    s.push_str("</DataArray>\n<DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">\n");
    for i in 0..n {
        value_line(&mut s, p.p[i]);
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int32\" Name=\"phase\" format=\"ascii\">\n");
    for i in 0..n {
        let _ = writeln!(s, "{}", p.phase[i] as i32);
    }
    s.push_str("</DataArray>\n<DataArray type=\"Float64\" Name=\"concentration\" format=\"ascii\">\n");
    for i in 0..n {
        value_line(&mut s, p.conc[i]);
    }
    for c in extra {
        let _ = writeln!(s, "</DataArray>\n<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">", c.name);
        for i in 0..n {
            value_line(&mut s, c.at(i));
        }
    }
    s.push_str("</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for i in 0..n {
        pair_line(&mut s, p.x[i], p.z[i]);
    }
    s.push_str("</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for i in 0..n {
        let _ = writeln!(s, "{i}");
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for i in 0..n {
        let _ = writeln!(s, "{}", i + 1);
    }
    s.push_str("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for _ in 0..n {
        s.push_str("1\n");
    }
    s.push_str("</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}

/// The `.pvd` collection: (time [s], relative file name) pairs.
pub fn pvd_document(entries: &[(f64, String)]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n<Collection>\n");
    for (t, f) in entries {
        let _ = writeln!(s, "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{f}\"/>");
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;
    #[test]
    fn document_has_matching_counts() {
        let mut p = Particles::default();
        p.push_fluid(0.1, 0.2, 1000.0, 0.1, Phase::Water);
        p.push_wall(0.0, 0.0, 0.0, 1.0);
        let d = vtu_document(&p, &[]);
        assert!(d.contains("NumberOfPoints=\"2\" NumberOfCells=\"2\""));
        assert_eq!(d.matches("<DataArray").count(), 9);
        assert_eq!(d.matches("</DataArray>").count(), 9);
        let c = pvd_document(&[(0.0, "frames/frame_00000.vtu".into())]);
        assert!(c.contains("file=\"frames/frame_00000.vtu\""));
    }
}
