//! The front page's scoreboard cells of a study (the report issue: "the paper's
//! figure, ours with each scheme, the bound, the verdict"): the study's headline
//! metric at its finest Δx, one value per scheme, evaluated once from the summary
//! rows and rendered by `index`.

use crate::verify::summary::SummaryRow;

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

/// `key=value` of a row's parameter text (`run NAME: scheme=paper, dx [m]=0.02, …`).
fn param<'a>(params: &'a str, key: &str) -> Option<&'a str> {
    let (_, rest) = params.split_once(&format!(" {key}="))?;
    Some(rest.split(',').next().unwrap_or(rest).trim())
}

fn run_name(params: &str) -> Option<&str> {
    params.strip_prefix("run ")?.split(':').next()
}

/// The headline of `metric` from a study's summary rows, or None when no run row
/// of it has a finite value.
pub fn headline(metric: &str, rows: &[SummaryRow]) -> Option<Headline> {
    let runs: Vec<(&SummaryRow, &str, &str, f64)> = rows
        .iter()
        .filter(|r| r.metric == metric && r.value.is_finite())
        .filter_map(|r| {
            let run = run_name(&r.params)?;
            let scheme = param(&r.params, "scheme")?;
            let dx = param(&r.params, "dx [m]")?.parse::<f64>().ok()?;
            Some((r, run, scheme, dx))
        })
        .collect();
    let first = runs.first()?;
    let mut schemes: Vec<&str> = Vec::new();
    for (_, _, s, _) in &runs {
        if !schemes.contains(s) {
            schemes.push(s);
        }
    }
    let mut out = Headline { metric: metric.into(), unit: first.0.unit.clone(), reference: None, bound: first.0.bound.clone(), schemes: Vec::new() };
    for scheme in schemes {
        let of: Vec<_> = runs.iter().filter(|(_, _, s, _)| *s == scheme).collect();
        let finest = of.iter().map(|(_, _, _, dx)| *dx).fold(f64::INFINITY, f64::min);
        if let Some((r, run, _, dx)) = of.iter().find(|(_, _, _, dx)| *dx == finest) {
            if out.reference.is_none() {
                out.reference = r.reference;
            }
            out.schemes.push(SchemeValue { scheme: scheme.into(), value: r.value, run: (*run).into(), dx: *dx, pass: r.pass });
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(run: &str, scheme: &str, dx: f64, value: f64, reference: Option<f64>) -> SummaryRow {
        SummaryRow {
            study: "s".into(),
            metric: "err".into(),
            params: format!("run {run}: scheme={scheme}, dx [m]={dx}, h/dx [-]=1.3"),
            value,
            unit: "%".into(),
            reference,
            bound: Some("< 1".into()),
            pass: value < 1.0,
            ci95: None,
        }
    }

    #[test]
    fn finest_run_of_each_scheme_with_the_reference() {
        let rows = vec![
            row("dx_0.04__paper", "paper", 0.04, 2.0, Some(1.6)),
            row("dx_0.02__paper", "paper", 0.02, 1.5, Some(1.51)),
            row("dx_0.02__paper_b", "paper", 0.02, 9.0, Some(1.51)),
            row("dx_0.02__riemann", "riemann", 0.02, 0.4, Some(1.51)),
            row("dx_0.04__riemann", "riemann", 0.04, 0.5, Some(1.6)),
        ];
        let h = headline("err", &rows).unwrap();
        assert_eq!(h.reference, Some(1.51));
        assert_eq!(h.schemes.len(), 2);
        assert_eq!((h.schemes[0].scheme.as_str(), h.schemes[0].value, h.schemes[0].run.as_str()), ("paper", 1.5, "dx_0.02__paper"));
        assert_eq!((h.schemes[1].scheme.as_str(), h.schemes[1].value, h.schemes[1].pass), ("riemann", 0.4, true));
        assert!(headline("other", &rows).is_none());
    }
}
