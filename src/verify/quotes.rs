//! Numbers the docs quote from the report, checked against `summary.json` (the
//! report issue: findings whose numbers cannot go stale). A quoted number is
//! followed by a Markdown comment naming its row:
//!
//! ```text
//! largest speed 0.0020<!-- summary still_water_modern max_speed_end dx_0.02__model_riemann --> m/s
//! order −0.93<!-- summary dam_break_open observed_order_front_vs_ko_l1 at walls=riemann -->
//! 0.32<!-- summary paper/still_water_modern mean_error_26 dx_0.01__model_riemann --> %
//! ```
//!
//! The fields are the study (`paper/` in front reads `paper/summary.json`), the
//! metric and a selector: a run's folder name (the row whose parameters start
//! `run NAME:`), `at …` (a sweep's group, as its convergence rows state it),
//! `level AXIS=SPACING[ at …]` (a fit's order at one level, `level_order_…`), or
//! nothing when the study has one row of that metric. A metric ending in
//! `.ci95_low` or `.ci95_high` names that end of the row's 95 % interval. Bold (`**1.2**`) may close
//! before the comment. The number holds when it is the row's value rounded to the
//! digits printed: |printed − value| ≤ ½ unit of its last digit.

use crate::verify::evaluate::run_prefix;
use crate::verify::summary::SummaryRow;
use std::path::Path;

/// The opening of a quote's comment.
pub const MARKER: &str = "<!-- summary ";

/// One quoted number and the row it names.
#[derive(Debug, Clone, PartialEq)]
pub struct Quote {
    /// 1-based line in the document.
    pub line: usize,
    /// The number as printed (a Unicode minus read as `-`).
    pub printed: String,
    /// Report folder below the report root ("" for the standard report, "paper").
    pub report: String,
    pub study: String,
    /// The row's metric (without a [`CI_ENDS`] suffix).
    pub metric: String,
    /// Which end of the row's 95 % interval is quoted ([`CI_ENDS`]), or `None` for its value.
    pub ci_end: Option<usize>,
    /// Run name, `at …` group, or "" for the study's only row of the metric.
    pub selector: String,
}

/// A quote that does not hold, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct Stale {
    pub line: usize,
    pub message: String,
}

/// Every quote in `text`; an unreadable one is returned as a [`Stale`] at once.
pub fn quotes(text: &str) -> (Vec<Quote>, Vec<Stale>) {
    let (mut found, mut bad) = (Vec::new(), Vec::new());
    for (k, line) in text.lines().enumerate() {
        let mut rest = line;
        let mut offset = 0;
        while let Some(at) = rest.find(MARKER) {
            let start = offset + at;
            let Some(len) = line[start..].find("-->") else {
                bad.push(Stale { line: k + 1, message: "a summary comment is not closed on its line".into() });
                break;
            };
            let body = line[start + MARKER.len()..start + len].trim();
            match parse_quote(k + 1, &line[..start], body) {
                Ok(q) => found.push(q),
                Err(message) => bad.push(Stale { line: k + 1, message }),
            }
            offset = start + len + 3;
            rest = &line[offset..];
        }
    }
    (found, bad)
}

/// The quote on line `line` whose comment holds `body`, after the text `before`.
fn parse_quote(line: usize, before: &str, body: &str) -> Result<Quote, String> {
    let printed = number_before(before).ok_or_else(|| format!("no number right before `{MARKER}{body} -->`"))?;
    let mut words = body.splitn(3, ' ');
    let (Some(study), Some(metric)) = (words.next(), words.next()) else {
        return Err(format!("`{body}`: expected `STUDY METRIC [RUN | at GROUP]`"));
    };
    let selector = words.next().unwrap_or("").trim().to_string();
    let (report, study) = study.split_once('/').unwrap_or(("", study));
    let (metric, ci_end) = split_ci(metric);
    Ok(Quote { line, printed, report: report.into(), study: study.into(), metric: metric.into(), ci_end, selector })
}

/// The number that ends `before` (after any closing `**` and spaces).
fn number_before(before: &str) -> Option<String> {
    let trimmed = before.trim_end().trim_end_matches('*');
    let chars: Vec<char> = trimmed.chars().collect();
    let mut k = chars.len();
    while k > 0 && (chars[k - 1].is_ascii_digit() || matches!(chars[k - 1], '.' | 'e' | '-' | '+' | '−')) {
        k -= 1;
    }
    let s: String = chars[k..].iter().collect::<String>().replace('−', "-");
    let s = s.trim_start_matches('+').to_string();
    (s.parse::<f64>().is_ok()).then_some(s)
}

/// Half a unit of the last printed digit of `printed` ("0.0020" → 5e-5).
fn half_unit(printed: &str) -> f64 {
    let (mantissa, exp) = match printed.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (printed, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    0.5 * 10f64.powi(exp - decimals)
}

/// Suffixes of a quote's metric that name an end of the row's 95 % confidence
/// interval (`observed_order_X.ci95_low`) instead of its value, with the end's index.
const CI_ENDS: [(&str, usize); 2] = [(".ci95_low", 0), (".ci95_high", 1)];

/// A quote's metric without a [`CI_ENDS`] suffix, and the end it names.
fn split_ci(metric: &str) -> (&str, Option<usize>) {
    CI_ENDS.iter().find_map(|(suffix, k)| metric.strip_suffix(suffix).map(|m| (m, Some(*k)))).unwrap_or((metric, None))
}

impl Quote {
    /// The metric as the comment names it (with its interval suffix, if any).
    fn named_metric(&self) -> String {
        let suffix = CI_ENDS.iter().find(|(_, k)| Some(*k) == self.ci_end).map_or("", |(s, _)| s);
        format!("{}{suffix}", self.metric)
    }
}

/// The row a quote names, or why none is.
pub fn find<'a>(q: &Quote, rows: &'a [SummaryRow]) -> Result<&'a SummaryRow, String> {
    let of_metric: Vec<&SummaryRow> = rows.iter().filter(|r| r.study == q.study && r.metric == q.metric).collect();
    if of_metric.is_empty() {
        return Err(format!("no row `{}` in study `{}`", q.metric, q.study));
    }
    let hits: Vec<&SummaryRow> = if q.selector.is_empty() {
        of_metric
    } else if q.selector.starts_with("level ") {
        of_metric.into_iter().filter(|r| r.params.starts_with(&format!("{};", q.selector))).collect()
    } else if q.selector.starts_with("at ") {
        of_metric.into_iter().filter(|r| r.params.contains(&format!(" {};", q.selector)) || r.params.ends_with(&format!(" {}", q.selector))).collect()
    } else {
        of_metric.into_iter().filter(|r| r.params.starts_with(&run_prefix(&q.selector))).collect()
    };
    match hits.as_slice() {
        [one] => Ok(one),
        [] => Err(format!("no row `{}` of study `{}` matches `{}`", q.named_metric(), q.study, q.selector)),
        many => Err(format!("{} rows `{}` of study `{}` match `{}`: name the run or group", many.len(), q.named_metric(), q.study, q.selector)),
    }
}

/// Whether `q` holds against `rows`.
pub fn check(q: &Quote, rows: &[SummaryRow]) -> Result<(), Stale> {
    let stale = |message| Stale { line: q.line, message };
    let row = find(q, rows).map_err(stale)?;
    let printed: f64 = q.printed.parse().map_err(|_| stale(format!("`{}` is not a number", q.printed)))?;
    let value = match q.ci_end {
        None => row.value,
        Some(k) => row.ci95.map_or(f64::NAN, |c| c[k]),
    };
    if !value.is_finite() {
        return Err(stale(format!("{} printed, the report's row has no value ({} {} {})", q.printed, q.study, q.named_metric(), q.selector)));
    }
    let tolerance = half_unit(&q.printed) * (1.0 + 1e-9);
    if (printed - value).abs() <= tolerance {
        Ok(())
    } else {
        Err(stale(format!("{} printed, the report has {} ({} {} {})", q.printed, value, q.study, q.named_metric(), q.selector)))
    }
}

/// The summary rows of report folder `report` ("" or "paper") below `root`.
pub fn read_rows(root: &Path, report: &str) -> crate::Result<Vec<SummaryRow>> {
    let path = root.join(report).join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| crate::SphError::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| crate::SphError::input(path.display().to_string(), "-", format!("not a summary.json: {e}")))
}

/// Every quote of document `doc` checked against the reports below `root`: the
/// number of quotes and the stale ones.
pub fn check_document(doc: &Path, root: &Path) -> crate::Result<(usize, Vec<Stale>)> {
    let text = std::fs::read_to_string(doc).map_err(|e| crate::SphError::io(doc, e))?;
    let (found, mut stale) = quotes(&text);
    let mut reports: std::collections::BTreeMap<String, Vec<SummaryRow>> = Default::default();
    for q in &found {
        if !reports.contains_key(&q.report) {
            reports.insert(q.report.clone(), read_rows(root, &q.report)?);
        }
        if let Err(s) = check(q, &reports[&q.report]) {
            stale.push(s);
        }
    }
    stale.sort_by_key(|s| s.line);
    Ok((found.len(), stale))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(study: &str, metric: &str, params: &str, value: f64) -> SummaryRow {
        SummaryRow { study: study.into(), metric: metric.into(), params: params.into(), value, unit: "-".into(), reference: None, bound: None, pass: true, ci95: None }
    }

    /// The quote of `printed` naming `metric` (interval suffix allowed) at `selector` in study `s`.
    fn quote(printed: &str, metric: &str, selector: &str) -> Quote {
        parse_quote(1, &format!("value {printed}"), &format!("s {metric} {selector}")).expect("a well-formed quote")
    }

    #[test]
    fn reads_number_study_metric_and_selector() {
        let text = "speed **0.0020**<!-- summary s max_speed_end dx_0.02__model_riemann --> m/s and −0.93<!-- summary paper/s order at walls=riemann -->";
        let (q, bad) = quotes(text);
        assert!(bad.is_empty(), "{bad:?}");
        assert_eq!(q.len(), 2);
        assert_eq!((q[0].printed.as_str(), q[0].report.as_str(), q[0].selector.as_str()), ("0.0020", "", "dx_0.02__model_riemann"));
        assert_eq!((q[1].printed.as_str(), q[1].report.as_str(), q[1].study.as_str(), q[1].selector.as_str()), ("-0.93", "paper", "s", "at walls=riemann"));
    }

    #[test]
    fn a_number_holds_to_its_printed_digits() {
        let rows = vec![row("s", "m", "run a: dx=1", 0.00195), row("s", "m", "run b: dx=2", 1.5e-5), row("s", "o", "numerics.dx = [1, 2] at walls=x; slope", -0.925)];
        let q = quote;
        assert!(check(&q("0.0020", "m", "a"), &rows).is_ok());
        assert!(check(&q("0.0019", "m", "a"), &rows).is_ok());
        assert!(check(&q("0.0021", "m", "a"), &rows).is_err());
        assert!(check(&q("1.5e-5", "m", "b"), &rows).is_ok());
        assert!(check(&q("-0.93", "o", "at walls=x"), &rows).is_ok());
        assert!(check(&q("0.93", "o", "at walls=x"), &rows).is_err(), "the sign counts");
        assert!(check(&q("0.002", "m", ""), &rows).unwrap_err().message.contains("2 rows"));
        assert!(check(&q("0.002", "m", "c"), &rows).unwrap_err().message.contains("no row"));
    }

    #[test]
    fn a_confidence_interval_end_is_named_by_a_suffix() {
        let with_ci = SummaryRow { ci95: Some([0.571, 1.638]), ..row("s", "observed_order_e", "numerics.dx = [1, 2] at g=1; slope", 1.11) };
        let rows = vec![with_ci, row("s", "observed_order_f", "numerics.dx = [1, 2] at g=1; slope", 0.5)];
        let q = |printed: &str, metric: &str| quote(printed, metric, "at g=1");
        assert!(check(&q("1.11", "observed_order_e"), &rows).is_ok());
        assert!(check(&q("0.57", "observed_order_e.ci95_low"), &rows).is_ok());
        assert!(check(&q("1.64", "observed_order_e.ci95_high"), &rows).is_ok());
        assert!(check(&q("1.11", "observed_order_e.ci95_high"), &rows).is_err(), "the end, not the value");
        assert!(check(&q("0.5", "observed_order_f.ci95_low"), &rows).unwrap_err().message.contains("no value"), "a row without an interval");
    }

    #[test]
    fn a_level_is_named_by_its_spacing_and_group() {
        let rows = vec![
            row("s", "level_order_e", "level numerics.dx=0.0125 at h=2; order of e from numerics.dx=0.025 to 0.0125", 1.31),
            row("s", "level_order_e", "level numerics.dx=0.00625 at h=2; order of e from numerics.dx=0.0125 to 0.00625", 2.24),
            row("s", "level_order_e", "level numerics.dx=0.0125 at h=2.4; order of e from numerics.dx=0.025 to 0.0125", 0.5),
        ];
        let q = |printed: &str, sel: &str| quote(printed, "level_order_e", sel);
        assert!(check(&q("1.31", "level numerics.dx=0.0125 at h=2"), &rows).is_ok());
        assert!(check(&q("2.24", "level numerics.dx=0.00625 at h=2"), &rows).is_ok());
        assert!(check(&q("0.50", "level numerics.dx=0.0125 at h=2.4"), &rows).is_ok(), "h=2 is not a prefix match of h=2.4");
        assert!(check(&q("1.31", "level numerics.dx=0.0125"), &rows).unwrap_err().message.contains("no row"), "the group is part of the name");
    }

    #[test]
    fn a_comment_without_a_number_is_reported() {
        let (q, bad) = quotes("see <!-- summary s m a -->");
        assert!(q.is_empty() && bad.len() == 1 && bad[0].message.contains("no number"), "{bad:?}");
    }
}
