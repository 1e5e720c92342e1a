//! The front page's scoreboard cells of a study (the report issue: "the paper's
//! figure, ours with each scheme, the bound, the verdict"): the study's headline
//! metric at its finest Δx, one value per scheme, evaluated once from the runs and
//! their summary rows (`study_report`) and rendered by `index`.

use crate::verify::evaluate::run_params;
use crate::verify::result::RunResult;
use crate::verify::summary::{enum_name, SummaryRow};

/// One scheme's value of the headline metric.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeValue {
    /// `paper` or `riemann` (the run's `scheme=` parameter).
    pub scheme: String,
    pub value: f64,
    /// The run it comes from (the first, in plan order, at the scheme's finest Δx).
    pub run: String,
    /// Δx [m] of that run.
    pub dx: f64,
    pub pass: bool,
}

/// The headline of one study.
#[derive(Debug, Clone, PartialEq)]
pub struct Headline {
    pub metric: String,
    pub unit: String,
    /// The paper's (or the reference's) value beside the paper scheme's run, if
    /// the study compares the metric with one.
    pub reference: Option<f64>,
    pub bound: Option<String>,
    /// In the order the schemes first appear.
    pub schemes: Vec<SchemeValue>,
}

/// What the scoreboard needs of one run: the parameter text of its summary rows,
/// its scheme and Δx (from the run's resolved parameters, not parsed from text).
#[derive(Debug, Clone, PartialEq)]
pub struct RunKey {
    pub name: String,
    /// `evaluate::run_params` of the run: the `params` of each of its rows.
    pub params: String,
    pub scheme: String,
    /// Δx [m].
    pub dx: f64,
}

impl RunKey {
    pub fn of(run: &RunResult) -> Self {
        Self { name: run.run.clone(), params: run_params(run), scheme: enum_name(&run.summary.solver.scheme), dx: run.summary.solver.dx }
    }
}

/// The headline of `metric` from a study's runs (in plan order) and summary
/// rows, or None when no run has a finite value of it.
pub fn headline(metric: &str, runs: &[RunKey], rows: &[SummaryRow]) -> Option<Headline> {
    let valued: Vec<(&RunKey, &SummaryRow)> = runs
        .iter()
        .filter_map(|k| rows.iter().find(|r| r.metric == metric && r.params == k.params && r.value.is_finite()).map(|r| (k, r)))
        .collect();
    let (_, first) = valued.first()?;
    let mut out = Headline { metric: metric.into(), unit: first.unit.clone(), reference: None, bound: first.bound.clone(), schemes: Vec::new() };
    for (k, _) in &valued {
        if out.schemes.iter().any(|v| v.scheme == k.scheme) {
            continue;
        }
        let of_scheme = valued.iter().filter(|(o, _)| o.scheme == k.scheme);
        let finest = of_scheme.clone().map(|(o, _)| o.dx).fold(f64::INFINITY, f64::min);
        if let Some((run, r)) = of_scheme.clone().find(|(o, _)| o.dx == finest) {
            out.reference = out.reference.or(r.reference);
            out.schemes.push(SchemeValue { scheme: run.scheme.clone(), value: r.value, run: run.name.clone(), dx: run.dx, pass: r.pass });
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(name: &str, scheme: &str, dx: f64, value: f64, reference: Option<f64>) -> (RunKey, SummaryRow) {
        let params = format!("run {name}: scheme={scheme}, dx [m]={dx}");
        let key = RunKey { name: name.into(), params: params.clone(), scheme: scheme.into(), dx };
        let row = SummaryRow { study: "s".into(), metric: "err".into(), params, value, unit: "%".into(), reference, bound: Some("< 1".into()), pass: value < 1.0, ci95: None };
        (key, row)
    }

    #[test]
    fn finest_run_of_each_scheme_with_the_reference() {
        let (keys, rows): (Vec<RunKey>, Vec<SummaryRow>) = [
            run("dx_0.04__paper", "paper", 0.04, 2.0, Some(1.6)),
            run("dx_0.02__paper", "paper", 0.02, 1.5, Some(1.51)),
            run("dx_0.02__paper_b", "paper", 0.02, 9.0, Some(1.51)),
            run("dx_0.02__riemann", "riemann", 0.02, 0.4, Some(1.51)),
            run("dx_0.04__riemann", "riemann", 0.04, 0.5, Some(1.6)),
            run("dx_0.01__riemann_nan", "riemann", 0.01, f64::NAN, Some(1.41)),
        ]
        .into_iter()
        .unzip();
        let h = headline("err", &keys, &rows).unwrap();
        assert_eq!(h.reference, Some(1.51));
        assert_eq!(h.schemes.len(), 2);
        assert_eq!((h.schemes[0].scheme.as_str(), h.schemes[0].value, h.schemes[0].run.as_str()), ("paper", 1.5, "dx_0.02__paper"));
        assert_eq!((h.schemes[1].scheme.as_str(), h.schemes[1].value, h.schemes[1].pass), ("riemann", 0.4, true), "a run without a value is passed over");
        assert!(headline("other", &keys, &rows).is_none());
    }
}
