//! `OUT/index.html`: a self-contained front page (no server, no network, no script)
//! stating the code's commit, the date and the profile, the overall verdict, and a
//! scoreboard: one row per study (what it checks, its headline metric as the paper
//! gives it and as ours gives it with each scheme (`scoreboard`), its checks and
//! failures, the failing metrics, a thumbnail of its first plot), linking to the study's own page
//! `OUT/STUDY/index.html` with its tables, plots and every check; a check there
//! shows only the run parameters in which its run differs from the study's others
//! (the common ones are stated once).

use super::scoreboard::Headline;
use super::study_report::StudyOutput;
use super::summary::SummaryRow;
use super::Profile;
use crate::report::format::{md_num, md_opt, sig_trim};
use std::fmt::Write;

/// Significant digits of values in the page.
const DIGITS: usize = 4;

/// What the page states besides the studies.
#[derive(Debug, Clone)]
pub struct Provenance {
    pub commit: String,
    pub date: String,
    pub profile: Profile,
    /// How the report was made ("verify --profile quick", "verify merge ...").
    pub command: String,
    /// Whether `OUT/performance/performance.md` (made by `sph bench --report OUT`) is there.
    pub performance: bool,
    /// Whether `OUT/performance/cases.md` (made by `sph bench --cases --report OUT`) is there.
    pub performance_cases: bool,
    /// What a report of the finished runs only leaves out (`verify --finished-only`).
    pub partial: Option<String>,
}

/// HTML-escape text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The "k=v" items of a check's parameter text.
fn param_items(params: &str) -> Vec<&str> {
    params.split(", ").filter(|x| !x.is_empty()).collect()
}

/// The parameter items every row of a study shares (in the first row's order).
fn common_items(rows: &[SummaryRow]) -> Vec<String> {
    let items: Vec<Vec<&str>> = rows.iter().map(|r| param_items(&r.params)).collect();
    let Some(first) = items.first() else { return Vec::new() };
    first.iter().filter(|item| items.iter().all(|r| r.contains(item))).map(|s| s.to_string()).collect()
}

fn rows_table(rows: &[SummaryRow]) -> String {
    let common = common_items(rows);
    let mut s = String::new();
    if !common.is_empty() {
        let _ = writeln!(s, "<p class=\"m\">Parameters of every check below: {}.</p>", esc(&common.join(", ")));
    }
    s.push_str("<table>\n<tr><th>metric</th><th>value</th><th>unit</th><th>reference</th><th>bound</th><th>pass</th><th>parameters (where the run differs)</th></tr>\n");
    for r in rows {
        let own: Vec<&str> = param_items(&r.params).into_iter().filter(|x| !common.iter().any(|c| c == x)).collect();
        let _ = writeln!(
            s,
            "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"p\">{}</td></tr>",
            if r.pass { "" } else { " class=\"fail\"" },
            esc(&r.metric),
            esc(&md_num(r.value, DIGITS)),
            esc(&r.unit),
            esc(&md_opt(r.reference, DIGITS)),
            esc(r.bound.as_deref().unwrap_or("")),
            if r.pass { "yes" } else { "<b>NO</b>" },
            esc(&own.join(", "))
        );
    }
    s.push_str("</table>\n");
    s
}

/// A path relative to OUT made relative to OUT/STUDY/.
fn in_study(name: &str, file: &str) -> String {
    file.strip_prefix(&format!("{name}/")).map(String::from).unwrap_or_else(|| format!("../{file}"))
}

fn study_section(st: &StudyOutput, commit: &str) -> String {
    let mut s = String::new();
    let failed = st.rows.iter().filter(|r| !r.pass).count();
    let _ = writeln!(
        s,
        "<h1 id=\"{0}\">{1}</h1>\n<p>Study <code>{0}</code> (folder <a href=\"./\"><code>{0}/</code></a>; <a href=\"../index.html\">all studies</a>). {2}</p>",
        esc(&st.name),
        esc(&st.title),
        esc(&st.description)
    );
    let _ = writeln!(s, "<p class=\"m\">Method: {}</p>", esc(&st.method));
    let codes: Vec<String> = st
        .codes
        .iter()
        .map(|(c, n)| format!("<code>{}</code> ({n} run{})", esc(c), if *n == 1 { "" } else { "s" }))
        .collect();
    let _ = writeln!(
        s,
        "<p class=\"m\">Simulations run by: {}.{}</p>",
        codes.join(", "),
        if st.codes.iter().any(|(c, _)| *c != commit) {
            " <b>Some runs were made by other code than this report's; after a physics change rerun them with <code>--rerun</code>.</b>"
        } else {
            ""
        }
    );
    let _ = writeln!(s, "<p>{} checks, {} failed.</p>\n<h3>Tables</h3>\n<ul>", st.rows.len(), failed);
    for (label, file) in &st.tables {
        let _ = writeln!(s, "<li><a href=\"{}\">{}</a></li>", esc(&in_study(&st.name, file)), esc(label));
    }
    s.push_str("</ul>\n<h3>Plots</h3>\n");
    for (caption, file) in &st.plots {
        let _ = writeln!(
            s,
            "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\" width=\"600\"></a><figcaption>{1} (<a href=\"{0}\">{0}</a>)</figcaption></figure>",
            esc(&in_study(&st.name, file)),
            esc(caption)
        );
    }
    let _ = writeln!(s, "<h3>Checks</h3>\n{}", rows_table(&st.rows));
    s
}

const STYLE: &str = "<style>body{font-family:sans-serif;max-width:80em;margin:1em auto;padding:0 1em}table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #999;padding:2px 6px;text-align:left;vertical-align:top}tr.fail{background:#fdd}td.p{font-size:80%;color:#444}figure{display:inline-block;margin:0.5em}figcaption{max-width:600px;font-size:85%}p.m{font-size:90%;color:#333}img.t{border:1px solid #ccc}span.r{font-size:75%;color:#555;word-break:break-all}td code{word-break:break-all}</style>";

fn head(title: &str) -> String {
    format!("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n{STYLE}</head><body>\n", esc(title))
}

fn provenance(p: &Provenance) -> String {
    format!(
        "<p>Code commit: <code>{}</code>. Date: {}. Profile: <code>{}</code>. Made by: <code>{}</code>. Checked against Zamanipour, Omidvar &amp; Tayebi (2017) and the data in <code>reference_data/</code>.</p>\n{}",
        esc(&p.commit),
        esc(&p.date),
        p.profile.name(),
        esc(&p.command),
        p.partial.as_ref().map_or_else(String::new, |n| format!("<p><strong>{}</strong></p>\n", esc(n)))
    )
}

/// The failing metrics of a study with their counts ("max_speed_end (5)").
fn failing_metrics(st: &StudyOutput) -> String {
    let mut seen: Vec<(&str, usize)> = Vec::new();
    for r in st.rows.iter().filter(|r| !r.pass) {
        match seen.iter_mut().find(|(m, _)| *m == r.metric) {
            Some(e) => e.1 += 1,
            None => seen.push((&r.metric, 1)),
        }
    }
    seen.iter().map(|(m, n)| format!("<code>{}</code> ({n})", esc(m))).collect::<Vec<_>>().join(", ")
}

/// A scheme's cell: value, verdict mark and the run it is from.
fn scheme_cell(h: &Headline, scheme: &str) -> String {
    match h.schemes.iter().find(|v| v.scheme == scheme) {
        Some(v) => format!(
            "{}{}<br><span class=\"r\">{}</span>",
            sig_trim(v.value, DIGITS),
            if v.pass { "" } else { " ✗" },
            esc(&v.run)
        ),
        None => "–".into(),
    }
}

/// The headline cells: metric, the paper's, ours per scheme, bound.
fn headline_cells(st: &StudyOutput) -> String {
    match &st.headline {
        Some(h) => format!(
            "<td><code>{}</code> [{}]</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>",
            esc(&h.metric),
            esc(&h.unit),
            h.reference.map_or("–".into(), |r| sig_trim(r, DIGITS)),
            scheme_cell(h, "paper"),
            scheme_cell(h, "riemann"),
            esc(h.bound.as_deref().unwrap_or("–"))
        ),
        None => "<td>–</td><td>–</td><td>–</td><td>–</td><td>–</td>".into(),
    }
}

/// The front page: provenance, verdict, one scoreboard row per study.
pub fn index_html(p: &Provenance, studies: &[StudyOutput]) -> String {
    let n_rows: usize = studies.iter().map(|s| s.rows.len()).sum();
    let n_failed: usize = studies.iter().map(|s| s.rows.iter().filter(|r| !r.pass).count()).sum();
    let n_studies_failed = studies.iter().filter(|s| s.rows.iter().any(|r| !r.pass)).count();
    let mut s = head("twophase-sph verification");
    let _ = writeln!(s, "<h1>twophase-sph verification report</h1>");
    s.push_str(&provenance(p));
    let verdict = if n_failed == 0 {
        "every bound holds".to_string()
    } else {
        format!("<b>{n_failed} of {n_rows} checks fail</b>, in {n_studies_failed} of {} studies (each failing bound is a finding the study's page states in numbers)", studies.len())
    };
    let _ = writeln!(s, "<p>Verdict: {verdict}. Machine-readable: <a href=\"summary.json\">summary.json</a>.</p>");
    if p.performance {
        s.push_str("<p>Speed (throughput vs N, speed-up vs threads, the PySPH comparison): <a href=\"performance/performance.md\">performance/performance.md</a>, made by <code>sph bench --report</code>.</p>\n");
    }
    if p.performance_cases {
        s.push_str("<p>Whole runs of shipped cases beside PySPH (wall time, steps, Δt limits, context switches): <a href=\"performance/cases.md\">performance/cases.md</a>, made by <code>sph bench --cases --report</code>.</p>\n");
    }
    s.push_str("<p>Headline: the study's metric at its finest Δx, the first run there per scheme (✗: its bound fails); <i>paper</i> is the reference value the study compares it with.</p>\n");
    s.push_str("<table>\n<tr><th>study</th><th>what it checks</th><th>headline</th><th>paper</th><th>ours, paper's scheme</th><th>ours, modern scheme</th><th>bound</th><th>runs</th><th>checks failed</th><th>failing metrics (checks)</th><th>first plot</th></tr>\n");
    for st in studies {
        let failed = st.rows.iter().filter(|r| !r.pass).count();
        let runs: usize = st.codes.iter().map(|(_, n)| n).sum();
        let thumb = st
            .plots
            .first()
            .map(|(c, f)| format!("<a href=\"{0}/index.html\"><img class=\"t\" src=\"{1}\" alt=\"{2}\" width=\"120\"></a>", esc(&st.name), esc(f), esc(c)))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "<tr{}><td><a href=\"{1}/index.html\">{1}</a></td><td>{2}</td>{3}<td>{4}</td><td>{5} of {6}</td><td>{7}</td><td>{8}</td></tr>",
            if failed == 0 { "" } else { " class=\"fail\"" },
            esc(&st.name),
            esc(&st.title),
            headline_cells(st),
            runs,
            failed,
            st.rows.len(),
            failing_metrics(st),
            thumb
        );
    }
    s.push_str("</table>\n<p>Every table is also in CSV with units in its header; <code>timings.csv</code> (wall time) is the only file that differs between identical runs.</p>\n</body></html>\n");
    s
}

/// A study's own page, `OUT/STUDY/index.html`.
pub fn study_html(p: &Provenance, st: &StudyOutput) -> String {
    let mut s = head(&st.title);
    s.push_str(&study_section(st, &p.commit));
    s.push_str(&provenance(p));
    s.push_str("</body></html>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(metric: &str, params: String, value: f64, reference: Option<f64>, pass: bool) -> SummaryRow {
        SummaryRow { study: "s".into(), metric: metric.into(), params, value, unit: "%".into(), reference, bound: Some("< 1".into()), pass, ci95: None }
    }

    fn study(rows: Vec<SummaryRow>, headline: Option<Headline>) -> StudyOutput {
        StudyOutput {
            name: "s".into(),
            title: "S".into(),
            description: String::new(),
            method: String::new(),
            tables: vec![],
            plots: vec![],
            rows,
            codes: vec![],
            headline,
        }
    }

    #[test]
    fn page_states_provenance_and_marks_failures() {
        let r = |pass| row("m<1>", "dx=0.1 m".into(), 1.0, Some(2.0), pass);
        let st = StudyOutput {
            method: "how".into(),
            tables: vec![("t".into(), "s/results.md".into())],
            plots: vec![("p".into(), "s/p.svg".into())],
            codes: vec![("old".into(), 2)],
            ..study(vec![r(true), r(false)], None)
        };
        let p = Provenance {
            commit: "abc123".into(),
            date: "2024-01-01 00:00 UTC".into(),
            profile: Profile::Quick,
            command: "verify".into(),
            performance: true,
            performance_cases: true,
            partial: None,
        };
        let h = index_html(&p, std::slice::from_ref(&st));
        for t in ["abc123", "2024-01-01", "quick", "summary.json", "performance/performance.md", "performance/cases.md", "1 of 2 checks fail", "href=\"s/index.html\"", "src=\"s/p.svg\"", "<code>m&lt;1&gt;</code> (1)", "class=\"fail\""] {
            assert!(h.contains(t), "front page: {t}");
        }
        // the checks and their parameters live on the study's page
        assert!(!h.contains("dx=0.1 m"), "{h}");
        let page = study_html(&p, &st);
        for t in ["abc123", "href=\"results.md\"", "src=\"p.svg\"", "m&lt;1&gt;", "class=\"fail\"", "<code>old</code> (2 runs)", "--rerun", "Parameters of every check below: dx=0.1 m."] {
            assert!(page.contains(t), "study page: {t}");
        }
    }

    #[test]
    fn scoreboard_shows_the_paper_and_each_scheme() {
        use super::super::scoreboard::SchemeValue;
        let v = |scheme: &str, value: f64, run: &str, pass: bool| SchemeValue { scheme: scheme.into(), value, run: run.into(), dx: 0.02, pass };
        let h = Headline { metric: "err".into(), unit: "%".into(), reference: Some(1.51), bound: Some("< 1".into()), schemes: vec![v("paper", 1.32, "a", false), v("riemann", 0.36, "b", true)] };
        let st = study(vec![], Some(h));
        assert_eq!(
            headline_cells(&st),
            "<td><code>err</code> [%]</td><td>1.51</td><td>1.32 ✗<br><span class=\"r\">a</span></td><td>0.36<br><span class=\"r\">b</span></td><td>&lt; 1</td>"
        );
        let none = StudyOutput { headline: None, ..st };
        assert_eq!(headline_cells(&none).matches("<td>–</td>").count(), 5);
    }

    /// The front page's size does not grow with the number of checks.
    #[test]
    fn front_page_stays_small_with_many_checks() {
        let rows: Vec<SummaryRow> =
            (0..20_000).map(|k| row(&format!("metric_{}", k % 7), format!("scheme=paper, dx [m]={k}, h/dx [-]=1.3, c0_water [m/s]=22.1"), k as f64, None, k % 3 != 0)).collect();
        let st = study(rows, None);
        let p = Provenance { commit: "c".into(), date: "d".into(), profile: Profile::Standard, command: "verify".into(), performance: false, performance_cases: false, partial: None };
        let h = index_html(&p, std::slice::from_ref(&st));
        assert!(h.len() < 10_000, "{} bytes", h.len());
        // the study page states the common parameters once, each check its own dx only
        let page = study_html(&p, &st);
        assert!(page.contains("Parameters of every check below: scheme=paper, h/dx [-]=1.3, c0_water [m/s]=22.1."));
        assert!(page.contains("<td class=\"p\">dx [m]=7</td>"));
    }
}
