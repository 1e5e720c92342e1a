//! `summary.json`: one row per checked figure,
//! `{study, metric, params, value, unit, reference, bound, pass}` (observed orders
//! also `ci95`: [low, high]), and the text
//! that states a run's parameters in every row and table.

use crate::output::RunSummary;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SummaryRow {
    pub study: String,
    pub metric: String,
    /// The parameters that produced the value (run, Δx, χ, ...), as text.
    pub params: String,
    /// NaN (written as `null`) where the metric could not be measured.
    #[serde(deserialize_with = "crate::verify::analysis::measured::nan")]
    pub value: f64,
    pub unit: String,
    /// The reference value (paper, analytical, experiment), if any.
    pub reference: Option<f64>,
    /// The acceptance bound, if any, as text (e.g. "< 0.1566 (0.05 × sqrt_g_a)").
    pub bound: Option<String>,
    /// Whether the bound holds (true when there is no bound).
    pub pass: bool,
    /// 95 % confidence interval [low, high] of an observed order (Student t on the
    /// fit's residual degrees of freedom); absent for other rows and for fits
    /// through two points.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ci95: Option<[f64; 2]>,
}

/// A serde enum's name as written in case files ("repulsive").
pub fn enum_name<T: Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|j| j.as_str().map(String::from))
        .unwrap_or_else(|| "?".into())
}

/// A run's solver parameters as (name with unit, value) pairs (from `run.json`'s
/// resolved parameters).
pub fn param_pairs(s: &RunSummary) -> Vec<(String, String)> {
    use crate::report::format::sig_trim;
    const DIGITS: usize = 6;
    let p = &s.solver;
    let num = |v: f64| sig_trim(v, DIGITS);
    vec![
        ("scheme".into(), enum_name(&p.scheme)),
        ("dx [m]".into(), format!("{}", p.dx)),
        ("h/dx [-]".into(), num(p.h / p.dx)),
        ("c0_water [m/s]".into(), num(p.phases[0].c0)),
        ("c0_air [m/s]".into(), num(p.phases[1].c0)),
        ("rho0_water [kg/m^3]".into(), num(p.phases[0].rho0)),
        ("rho0_air [kg/m^3]".into(), num(p.phases[1].rho0)),
        ("nu_water [m^2/s]".into(), num(p.phases[0].nu)),
        ("nu_air [m^2/s]".into(), num(p.phases[1].nu)),
        ("chi [-]".into(), format!("{}", p.chi)),
        ("wall_model".into(), format!("{}{}", enum_name(&p.wall_model), if p.riemann_wall_jump.is_pair() { "" } else { ", Riemann jump along the wall normal" })),
        ("wall_tangential".into(), enum_name(&p.wall.tangential)),
        ("wall_kappa [-]".into(), wall_kappa(s)),
        ("lattice".into(), lattice_of(s)),
        ("continuity".into(), enum_name(&p.continuity)),
        ("viscosity".into(), enum_name(&p.viscosity)),
        ("alpha [-]".into(), format!("{}", p.alpha)),
        ("delta [-]".into(), format!("{}", p.delta)),
        ("delta_form".into(), if p.delta > 0.0 { enum_name(&p.delta_form) } else { "-".into() }),
        ("xsph [-]".into(), format!("{}", p.xsph)),
        ("artificial_stress [-]".into(), format!("{}", p.artificial_stress)),
        ("riemann_diffusion [-]".into(), riemann_diffusion_of(p)),
        ("shepard_period [steps]".into(), format!("{}", p.shepard_period)),
        ("shepard_form".into(), enum_name(&p.shepard_form)),
        ("cfl [-]".into(), format!("{}", p.cfl)),
        ("integrator".into(), enum_name(&p.integrator)),
        ("g [m/s^2]".into(), format!("{}", p.gravity)),
        ("sigma [N/m]".into(), format!("{}{}", p.surface_tension.sigma, if p.surface_tension.colour_normalised { ", colour normalised" } else { "" })),
        ("curvature_correction".into(), format!("{}", p.surface_tension.curvature_correction)),
        ("csf_density_scaled".into(), format!("{}", p.surface_tension.density_scaled)),
        ("background_pressure [Pa]".into(), format!("{}", p.background_pressure)),
        ("relax_time [s]".into(), s.relax.map_or_else(|| "0".into(), |r| format!("{}", r.time))),
        ("relax_damping [s]".into(), s.relax.map_or_else(|| "-".into(), |r| format!("{}", r.damping))),
    ]
}

/// κ of the repulsive walls' strength (`physics::repulsive_wall`; 1 = SPHysics2D's
/// calibration); "-" without repulsive wall particles.
fn wall_kappa(s: &RunSummary) -> String {
    let walls = s.particles.get("wall").copied().unwrap_or(0);
    if s.solver.wall_model == crate::params::WallModel::Repulsive && walls > 0 {
        crate::report::format::sig_trim(s.solver.wall.calibration, 6)
    } else {
        "-".into()
    }
}

/// κ_d of the Riemann scheme's density diffusion, with its CSF options where set.
fn riemann_diffusion_of(p: &crate::params::SolverParams) -> String {
    let share = if p.riemann_diffusion_csf { ", CSF share removed" } else { "" };
    let band = p.riemann_diffusion_band.map_or_else(String::new, |kb| format!(", {kb} in the CSF band"));
    format!("{}{share}{band}", p.riemann_diffusion)
}

/// The case's fluid lattice ("square" unless `numerics.lattice` says otherwise).
fn lattice_of(s: &RunSummary) -> String {
    s.params.pointer("/numerics/lattice").and_then(|v| v.as_str()).unwrap_or("square").to_string()
}

/// A run's solver parameters in one line, with the end time reached.
pub fn solver_text(s: &RunSummary) -> String {
    let mut v: Vec<String> = param_pairs(s).into_iter().map(|(k, v)| format!("{k}={v}")).collect();
    v.push(format!("t_end [s]={}", s.t_end));
    v.join(", ")
}

/// The parameters equal in every run ("name=value, ...") and the names that vary.
pub fn common_params(runs: &[&RunSummary]) -> (String, Vec<String>) {
    let all: Vec<Vec<(String, String)>> = runs.iter().map(|s| param_pairs(s)).collect();
    let Some(first) = all.first() else { return (String::new(), vec![]) };
    let (mut same, mut varies) = (Vec::new(), Vec::new());
    for (k, (name, value)) in first.iter().enumerate() {
        if all.iter().all(|r| r[k].1 == *value) {
            same.push(format!("{name}={value}"));
        } else {
            varies.push(name.clone());
        }
    }
    (same.join(", "), varies)
}
