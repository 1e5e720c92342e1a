//! A frame's CSV text (`DIR/frames/frame_NNNNN.csv`: every column with its unit)
//! and reading one back; `frame_writer` writes the series.

pub use super::columns::ExtraColumn;
use super::float_text::push_exp;
use crate::error::{Result, SphError};
use crate::particles::Particles;
use std::path::Path;

/// CSV header: every column with its unit.
pub const CSV_HEADER: &str = "x [m],z [m],vx [m/s],vz [m/s],rho [kg/m^3],p [Pa],phase,C [kg/m^3]";

/// Column index of `C [kg/m^3]` in a frame.
const CONC_COLUMN: usize = 7;

/// The CSV text of one frame (all particles, fluid then wall).
pub fn frame_csv(p: &Particles) -> String {
    frame_csv_with(p, &[])
}

/// The CSV text of one frame with extra columns after the standard ones.
pub fn frame_csv_with(p: &Particles, extra: &[ExtraColumn]) -> String {
    let mut s = String::with_capacity(64 + p.len() * (110 + 14 * extra.len()));
    s.push_str(CSV_HEADER);
    for c in extra {
        s.push(',');
        s.push_str(c.header);
    }
    s.push('\n');
    for i in 0..p.len() {
        for v in [p.x[i], p.z[i], p.vx[i], p.vz[i], p.rho[i], p.p[i]] {
            push_exp(&mut s, v);
            s.push(',');
        }
        s.push_str(p.phase[i].name());
        s.push(',');
        push_exp(&mut s, p.conc[i]);
        for c in extra {
            s.push(',');
            push_exp(&mut s, c.at(i));
        }
        s.push('\n');
    }
    s
}

/// Read a frame CSV written by [`frame_csv`] back into particles (positions,
/// velocities, density, pressure, phase, concentration (0 in frames written
/// before it existed); masses and wall normals are not stored and come back as
/// zero).
pub fn read_frame_csv(path: &Path) -> Result<Particles> {
    let file = path.display().to_string();
    let mut rd = csv::Reader::from_path(path).map_err(|e| SphError::input(&file, "(csv)", e.to_string()))?;
    let mut p = Particles::default();
    let mut walls = Vec::new();
    for (k, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| SphError::input(&file, format!("row {}", k + 2), e.to_string()))?;
        let num = |c: usize| -> Result<f64> {
            rec.get(c)
                .and_then(|s| s.parse::<f64>().ok())
                .ok_or_else(|| SphError::input(&file, format!("row {} column {}", k + 2, c + 1), "expected a number"))
        };
        let v = [num(0)?, num(1)?, num(2)?, num(3)?, num(4)?, num(5)?];
        let phase = match rec.get(6) {
            Some("water") => crate::particles::Phase::Water,
            Some("air") => crate::particles::Phase::Air,
            Some("wall") => crate::particles::Phase::Wall,
            other => return Err(SphError::input(&file, format!("row {} column 7", k + 2), format!("expected water, air or wall, got {other:?}"))),
        };
        if phase == crate::particles::Phase::Wall {
            walls.push(v);
            continue;
        }
        let conc = if rec.len() > CONC_COLUMN { num(CONC_COLUMN)? } else { 0.0 };
        p.push_fluid(v[0], v[1], v[4], 0.0, phase);
        let i = p.len() - 1;
        p.conc[i] = conc;
        p.vx[i] = v[2];
        p.vz[i] = v[3];
        p.p[i] = v[5];
    }
    for v in walls {
        p.push_wall(v[0], v[1], 0.0, 0.0);
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;
    #[test]
    fn csv_round_trip() {
        let mut p = Particles::default();
        p.push_fluid(0.1, 0.2, 1000.5, 0.4, Phase::Water);
        p.push_fluid(0.3, 0.7, 1.2001, 0.001, Phase::Air);
        p.push_wall(0.0, 0.0, 0.0, 1.0);
        p.vx[0] = -0.25;
        p.p[1] = 3.5;
        p.conc[1] = 0.125;
        let dir = std::env::temp_dir().join(format!("sph_frame_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("f.csv");
        std::fs::write(&path, frame_csv(&p)).unwrap();
        let q = read_frame_csv(&path).unwrap();
        assert_eq!(q.x, p.x);
        assert_eq!(q.vx, p.vx);
        assert_eq!(q.rho[..2], p.rho[..2]);
        assert_eq!(q.p[..2], p.p[..2]);
        assert_eq!(q.phase, p.phase);
        assert_eq!(q.conc[..2], p.conc[..2]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn extra_columns_follow_the_standard_ones() {
        let mut p = Particles::default();
        p.push_fluid(0.1, 0.2, 1000.0, 0.4, Phase::Water);
        p.push_wall(0.0, 0.0, 0.0, 1.0);
        let c = [1.0];
        let text = frame_csv_with(&p, &[ExtraColumn { header: "colour [-]", name: "colour", values: &c }]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], format!("{CSV_HEADER},colour [-]"));
        assert!(lines[1].ends_with(",water,0e0,1e0"));
        assert!(lines[2].ends_with(",wall,0e0,0e0"), "walls get 0: {}", lines[2]);
    }
}
