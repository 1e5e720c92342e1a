//! Extra per-particle columns of a frame, shared by the CSV (`frames`) and VTK
//! (`vtu`) writers.

/// Extra per-particle columns of a frame (e.g. colour and curvature with surface
/// tension on): a header with its unit and one value per fluid particle (wall
/// particles get 0).
#[derive(Debug, Clone, Copy)]
pub struct ExtraColumn<'a> {
    /// Header, with the unit: `colour [-]`.
    pub header: &'a str,
    /// VTK array name: `colour`.
    pub name: &'a str,
    pub values: &'a [f64],
}

impl ExtraColumn<'_> {
    /// Value of particle i (0 beyond the fluid particles).
    pub fn at(&self, i: usize) -> f64 {
        self.values.get(i).copied().unwrap_or(0.0)
    }
}
