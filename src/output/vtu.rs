//! VTK XML UnstructuredGrid (`.vtu`, version 1.0) of particles as vertex cells,
//! its arrays as raw little-endian binary in the file's `AppendedData` block
//! (VTK's "appended, raw" encoding: each array its byte count as UInt64, then its
//! values; ParaView and meshio read it), and the ParaView `.pvd` collection that
//! makes a time series of them. Binary keeps every bit of each value and costs a
//! copy where text costs a conversion per value.

use crate::particles::Particles;
use std::fmt::Write;

/// The XML head and the appended bytes of one `.vtu` document being built.
struct Appended {
    xml: String,
    data: Vec<u8>,
}

impl Appended {
    /// Declare an array of `components` per point, type `ty` (VTK name), whose
    /// bytes `fill` appends; the XML names its offset into the appended block.
    fn array(&mut self, ty: &str, name: Option<&str>, components: usize, fill: impl FnOnce(&mut Vec<u8>)) {
        let offset = self.data.len();
        let _ = write!(self.xml, "<DataArray type=\"{ty}\"");
        if let Some(name) = name {
            let _ = write!(self.xml, " Name=\"{name}\"");
        }
        if components > 1 {
            let _ = write!(self.xml, " NumberOfComponents=\"{components}\"");
        }
        let _ = writeln!(self.xml, " format=\"appended\" offset=\"{offset}\"/>");
        self.data.extend_from_slice(&0u64.to_le_bytes());
        let body = self.data.len();
        fill(&mut self.data);
        let bytes = (self.data.len() - body) as u64;
        self.data[offset..body].copy_from_slice(&bytes.to_le_bytes());
    }

    fn f64s(&mut self, name: Option<&str>, n: usize, v: impl Fn(usize) -> f64) {
        self.array("Float64", name, 1, |d| (0..n).for_each(|i| d.extend_from_slice(&v(i).to_le_bytes())));
    }

    /// 3-vectors (a_i, b_i, 0).
    fn vectors(&mut self, name: Option<&str>, a: &[f64], b: &[f64]) {
        self.array("Float64", name, 3, |d| {
            for (a, b) in a.iter().zip(b) {
                for v in [*a, *b, 0.0] {
                    d.extend_from_slice(&v.to_le_bytes());
                }
            }
        });
    }
}

/// One `.vtu` document for all particles (fluid and wall). Point data: velocity
/// [m/s], density [kg/m³], pressure [Pa], phase (0 water, 1 air, 2 wall),
/// concentration C [kg/m³], then the extra columns.
pub fn vtu_document(p: &Particles, extra: &[super::columns::ExtraColumn]) -> Vec<u8> {
    let n = p.len();
    // per point: velocity and position (3 Float64 each), density, pressure,
    // concentration and the extra columns (Float64), phase (Int32), connectivity
    // and offset (Int64), type (UInt8); each array's UInt64 byte count
    let point_bytes = 8 * (3 + 3 + 3 + extra.len()) + 4 + 8 * 2 + 1;
    let arrays = 10 + extra.len();
    let mut a = Appended { xml: String::with_capacity(2048), data: Vec::with_capacity(n * point_bytes + 8 * arrays) };
    a.xml.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n");
    let _ = writeln!(a.xml, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">");
    a.xml.push_str("<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    a.vectors(Some("velocity"), &p.vx[..n], &p.vz[..n]);
    a.f64s(Some("density"), n, |i| p.rho[i]);
    a.f64s(Some("pressure"), n, |i| p.p[i]);
    a.array("Int32", Some("phase"), 1, |d| p.phase[..n].iter().for_each(|&ph| d.extend_from_slice(&(ph as i32).to_le_bytes())));
    a.f64s(Some("concentration"), n, |i| p.conc[i]);
    for c in extra {
        a.f64s(Some(c.name), n, |i| c.at(i));
    }
    a.xml.push_str("</PointData>\n<Points>\n");
    a.vectors(None, &p.x[..n], &p.z[..n]);
    a.xml.push_str("</Points>\n<Cells>\n");
    a.array("Int64", Some("connectivity"), 1, |d| (0..n as i64).for_each(|i| d.extend_from_slice(&i.to_le_bytes())));
    a.array("Int64", Some("offsets"), 1, |d| (1..=n as i64).for_each(|i| d.extend_from_slice(&i.to_le_bytes())));
    // VTK_VERTEX
    a.array("UInt8", Some("types"), 1, |d| d.resize(d.len() + n, 1));
    a.xml.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");
    let mut out = a.xml.into_bytes();
    out.extend_from_slice(&a.data);
    out.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
    out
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
    use crate::output::columns::ExtraColumn;
    use crate::particles::Phase;

    /// The document's arrays read back: (name, type, components, raw bytes).
    fn arrays(d: &[u8]) -> Vec<(String, String, usize, Vec<u8>)> {
        let head_end = d.windows(2).position(|w| w == b"\n_").unwrap() + 2;
        let head = std::str::from_utf8(&d[..head_end]).unwrap();
        let data = &d[head_end..];
        let attr = |tag: &str, key: &str| tag.split(&format!(" {key}=\"")).nth(1).map(|r| r[..r.find('"').unwrap()].to_string());
        head.split("<DataArray").skip(1)
            .map(|tag| {
                let offset: usize = attr(tag, "offset").unwrap().parse().unwrap();
                let len = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
                let comps = attr(tag, "NumberOfComponents").map_or(1, |c| c.parse().unwrap());
                (attr(tag, "Name").unwrap_or_default(), attr(tag, "type").unwrap(), comps, data[offset + 8..offset + 8 + len].to_vec())
            })
            .collect()
    }

    fn f64s(b: &[u8]) -> Vec<f64> {
        b.chunks(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
    }

    #[test]
    fn appended_arrays_read_back_bit_for_bit() {
        let mut p = Particles::default();
        p.push_fluid(0.1, 0.2, 1000.0, 0.1, Phase::Water);
        p.push_fluid(0.3, 0.4, 1.2, 0.1, Phase::Air);
        p.push_wall(0.0, 0.0, 0.0, 1.0);
        p.vx[0] = -1.0 / 3.0;
        p.p[1] = 101325.5;
        p.conc[0] = 0.7;
        let colour = [1.0, 0.25];
        let d = vtu_document(&p, &[ExtraColumn { header: "colour [-]", name: "colour", values: &colour }]);
        let head = String::from_utf8_lossy(&d[..200]);
        assert!(head.contains("NumberOfPoints=\"3\" NumberOfCells=\"3\""), "{head}");
        assert!(d.ends_with(b"</AppendedData>\n</VTKFile>\n"));
        let a = arrays(&d);
        let names: Vec<&str> = a.iter().map(|x| x.0.as_str()).collect();
        assert_eq!(names, ["velocity", "density", "pressure", "phase", "concentration", "colour", "", "connectivity", "offsets", "types"]);
        assert_eq!(f64s(&a[0].3), [-1.0 / 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(a[0].2, 3);
        assert_eq!(f64s(&a[1].3), p.rho);
        assert_eq!(f64s(&a[2].3), p.p);
        assert_eq!(a[3].1, "Int32");
        assert_eq!(a[3].3, [0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0]);
        assert_eq!(f64s(&a[4].3), p.conc);
        assert_eq!(f64s(&a[5].3), [1.0, 0.25, 0.0]);
        assert_eq!(f64s(&a[6].3), [0.1, 0.2, 0.0, 0.3, 0.4, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(a[7].3.len(), 3 * 8);
        assert_eq!(a[8].3[16..24], 3i64.to_le_bytes());
        assert_eq!(a[9].3, [1, 1, 1]);
        let c = pvd_document(&[(0.0, "frames/frame_00000.vtu".into())]);
        assert!(c.contains("file=\"frames/frame_00000.vtu\""));
    }
}
