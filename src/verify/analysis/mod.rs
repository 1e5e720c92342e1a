//! Analyses: what a study measures in each run. An analysis reads a finished
//! run's frames and `run.json` and yields named scalar metrics, the scales bounds
//! may be expressed in, time series (one value per frame) and an end-time profile
//! against its reference. A new kind of study (surface tension, dam break,
//! concentration) adds a variant here and a file beside `hydrostatic.rs`; the
//! sweep, reference, bound, plot and report machinery is shared.

pub mod bubble_benchmark;
pub mod dam_break;
pub mod diffusion;
pub mod hydrostatic;
pub mod laplace;
pub mod measured;
pub mod rising_bubble;
pub mod tank_flow;

pub use measured::{Measured, ProfileData, ProfilePoint, RefCurve, Series};

use crate::case::Case;
use crate::error::Result;
use crate::output::RunSummary;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Every frame of a finished run in order, as (time [s], state). Frame k was
/// written at k·Δt_out, the last one at the end time reached.
pub fn frames<'a>(dir: &'a Path, case: &'a Case, summary: &'a RunSummary) -> impl Iterator<Item = Result<(f64, crate::particles::Particles)>> + 'a {
    (0..summary.frames).map(move |k| {
        let p = crate::output::frames::read_frame_csv(&dir.join(format!("frames/frame_{k:05}.csv")))?;
        Ok(((k as f64 * case.time.output_interval).min(summary.t_end), p))
    })
}

/// Every frame as [`frames`] gives it, with the set-up's particle masses filled
/// in (frames carry none; they are written in set-up order), so that volumes are
/// m_i/ρ_i as the run had them (the Riemann scheme's masses follow the initial
/// hydrostatic density, the paper's are ρ_0 per cell).
pub fn frames_with_masses<'a>(dir: &'a Path, case: &'a Case, summary: &'a RunSummary) -> Result<impl Iterator<Item = Result<(f64, crate::particles::Particles)>> + 'a> {
    let file = dir.join("run.json").display().to_string();
    let masses = crate::case::build(case, &file)?.particles.mass;
    Ok(frames(dir, case, summary).map(move |frame| {
        let (t, mut p) = frame?;
        if p.len() != masses.len() {
            return Err(crate::error::SphError::input(&file, "frames", format!("a frame has {} particles, the set-up {}", p.len(), masses.len())));
        }
        p.mass.copy_from_slice(&masses);
        Ok((t, p))
    }))
}

/// The `finished` metric: 1 when the run reached its end time (status "ok"), else 0.
pub fn finished(summary: &RunSummary) -> f64 {
    if summary.status == "ok" {
        1.0
    } else {
        0.0
    }
}

/// RMS speed [m/s] over the fluid particles that `keep` selects, in index order
/// (NaN without any).
pub fn rms_speed(p: &crate::particles::Particles, keep: impl Fn(usize) -> bool) -> f64 {
    let (s, n) = (0..p.n_fluid).filter(|&i| keep(i)).fold((0.0, 0usize), |(s, n), i| (s + p.vx[i] * p.vx[i] + p.vz[i] * p.vz[i], n + 1));
    if n == 0 {
        f64::NAN
    } else {
        (s / n as f64).sqrt()
    }
}

/// Mass of one phase at the end minus at the start [kg/m] (NaN when not recorded).
pub fn mass_change(summary: &RunSummary, phase: &str) -> f64 {
    summary.mass_end.get(phase).copied().unwrap_or(f64::NAN) - summary.mass_start.get(phase).copied().unwrap_or(f64::NAN)
}

/// A named quantity with its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricInfo {
    pub name: &'static str,
    /// Unit as written in headers ("%", "m/s", "-").
    pub unit: &'static str,
    /// One line for the report.
    pub about: &'static str,
}

/// Which analysis a study uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisKind {
    /// Still water against the hydrostatic column (eq. 26, Tables 1–2, Fig. 5).
    Hydrostatic,
    /// A static drop against the Laplace law Δp = σ/R (surface tension).
    Laplace,
    /// Dam break: surge front and residual column height against experiments.
    DamBreak,
    /// Pure diffusion of a Gaussian on fixed particles (eqs. 21–23): effective D,
    /// errors against the exact 2D solution, solute conservation, extrema.
    Diffusion,
    /// The rising bubble with concentration (eqs. 30–32, Figs. 13–16).
    RisingBubble,
    /// The rising-bubble benchmark of Hysing et al. (2009): centroid, rise
    /// velocity, circularity.
    BubbleBenchmark,
    /// A tank that should stay at rest, as the control of a flow in it: the
    /// water's speeds, the background flow in a bubble's path, the lid gap.
    TankFlow,
}

impl AnalysisKind {
    /// Scalar metrics at the end of a run.
    pub fn metrics(self) -> &'static [MetricInfo] {
        match self {
            AnalysisKind::Hydrostatic => hydrostatic::METRICS,
            AnalysisKind::Laplace => laplace::METRICS,
            AnalysisKind::DamBreak => dam_break::METRICS,
            AnalysisKind::Diffusion => diffusion::METRICS,
            AnalysisKind::RisingBubble => rising_bubble::METRICS,
            AnalysisKind::BubbleBenchmark => bubble_benchmark::METRICS,
            AnalysisKind::TankFlow => tank_flow::METRICS,
        }
    }
    /// Time series (one value per frame).
    pub fn series(self) -> &'static [MetricInfo] {
        match self {
            AnalysisKind::Hydrostatic => hydrostatic::SERIES,
            AnalysisKind::Laplace => laplace::SERIES,
            AnalysisKind::DamBreak => dam_break::SERIES,
            AnalysisKind::Diffusion => diffusion::SERIES,
            AnalysisKind::RisingBubble => rising_bubble::SERIES,
            AnalysisKind::BubbleBenchmark => bubble_benchmark::SERIES,
            AnalysisKind::TankFlow => tank_flow::SERIES,
        }
    }
    /// Scales a bound's `times` may name.
    pub fn scales(self) -> &'static [MetricInfo] {
        match self {
            AnalysisKind::Hydrostatic => hydrostatic::SCALES,
            AnalysisKind::Laplace => laplace::SCALES,
            AnalysisKind::DamBreak => dam_break::SCALES,
            AnalysisKind::Diffusion => diffusion::SCALES,
            AnalysisKind::RisingBubble => rising_bubble::SCALES,
            AnalysisKind::BubbleBenchmark => bubble_benchmark::SCALES,
            AnalysisKind::TankFlow => tank_flow::SCALES,
        }
    }
    /// Text for the report: what is measured and how (definitions, exclusions).
    pub fn method(self) -> &'static str {
        match self {
            AnalysisKind::Hydrostatic => hydrostatic::METHOD,
            AnalysisKind::Laplace => laplace::METHOD,
            AnalysisKind::DamBreak => dam_break::METHOD,
            AnalysisKind::Diffusion => diffusion::METHOD,
            AnalysisKind::RisingBubble => rising_bubble::METHOD,
            AnalysisKind::BubbleBenchmark => bubble_benchmark::METHOD,
            AnalysisKind::TankFlow => tank_flow::METHOD,
        }
    }
    /// Measure one run in `dir` (frames and run.json), made from `case`.
    pub fn analyse(self, dir: &Path, case: &Case, summary: &RunSummary) -> Result<Measured> {
        match self {
            AnalysisKind::Hydrostatic => hydrostatic::analyse(dir, case, summary),
            AnalysisKind::Laplace => laplace::analyse(dir, case, summary),
            AnalysisKind::DamBreak => dam_break::analyse(dir, case, summary),
            AnalysisKind::Diffusion => diffusion::analyse(dir, case, summary),
            AnalysisKind::RisingBubble => rising_bubble::analyse(dir, case, summary),
            AnalysisKind::BubbleBenchmark => bubble_benchmark::analyse(dir, case, summary),
            AnalysisKind::TankFlow => tank_flow::analyse(dir, case, summary),
        }
    }
    /// Unit of a scalar metric, series or scale by name.
    pub fn unit_of(self, name: &str) -> Option<&'static str> {
        self.metrics()
            .iter()
            .chain(self.series())
            .chain(self.scales())
            .find(|m| m.name == name)
            .map(|m| m.unit)
    }
}

#[cfg(test)]
mod tests {
    use crate::particles::{Particles, Phase};

    #[test]
    fn rms_speed_over_the_selected_particles() {
        let mut p = Particles::default();
        p.push_fluid(0.0, 0.0, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.1, 0.0, 1000.0, 1.0, Phase::Water);
        p.push_fluid(0.2, 0.0, 1.2, 1.0, Phase::Air);
        p.vx = vec![3.0, 0.0, 10.0];
        p.vz = vec![0.0, 4.0, 0.0];
        // water: speeds 3 and 4, RMS √(25/2); all three: √(125/3)
        assert!((super::rms_speed(&p, |i| p.phase[i] == Phase::Water) - 12.5_f64.sqrt()).abs() < 1e-12);
        assert!((super::rms_speed(&p, |_| true) - (125.0_f64 / 3.0).sqrt()).abs() < 1e-12);
        assert!(super::rms_speed(&p, |_| false).is_nan());
    }
}
