//! Study files: the shipped ones load and plan; every bad study file gets an error
//! naming the file and the field (exit code 2).

mod common;
use twophase_sph::verify::plan::plan_study;
use twophase_sph::verify::study_load::{load_studies, parse_study};
use twophase_sph::params::{Lattice, SchemeKind};
use twophase_sph::verify::Profile;
use twophase_sph::SphError;

const GOOD: &str = r#"
[study]
name = "t"
title = "T"
case = "../cases/still_water.toml"
analysis = "hydrostatic"
metrics = ["finished", "mean_error_26", "max_speed_end"]
[profile.quick]
sweep = [{ key = "numerics.dx", values = [0.1, 0.125] }]
[profile.standard]
sweep = [{ key = "numerics.dx", values = [0.1] }]
[profile.paper]
sweep = [{ key = "numerics.dx", values = [0.1] }]
[[reference]]
metric = "mean_error_26"
file = "zamanipour_2017_table1.csv"
x = "dx"
y = "mean_error_percent"
parameter = "numerics.dx"
label = "Table 1"
[[bound]]
metric = "max_speed_end"
op = "<"
value = 0.05
times = "sqrt_g_a"
[convergence]
metric = "mean_error_26"
axis = "numerics.dx"
[[plot]]
kind = "metric_vs_axis"
metric = "mean_error_26"
axis = "numerics.dx"
"#;

fn bad(from: &str, to: &str) -> SphError {
    assert!(GOOD.contains(from), "test text `{from}` is in the good study");
    parse_study(&GOOD.replacen(from, to, 1), "study.toml").expect_err("expected an error")
}

fn assert_names(e: &SphError, field: &str, word: &str) {
    let msg = e.to_string();
    assert!(msg.starts_with("study.toml: "), "names the file: {msg}");
    assert!(msg.contains(field), "names the field `{field}`: {msg}");
    assert!(msg.contains(word), "mentions `{word}`: {msg}");
    assert_eq!(e.exit_code(), 2, "a bad study file exits 2");
}

#[test]
fn good_study_parses() {
    let s = parse_study(GOOD, "study.toml").unwrap();
    assert_eq!(s.study.name, "t");
    assert_eq!(s.profile.quick.sweep[0].values.as_ref().map(|v| v.len()), Some(2));
}

#[test]
fn unknown_and_missing_fields() {
    assert_names(&bad("title = \"T\"", "title = \"T\"\ncolour = 1"), "study", "unknown field `colour`");
    assert_names(
        &bad("[profile.paper]\nsweep = [{ key = \"numerics.dx\", values = [0.1] }]\n", ""),
        "profile",
        "missing field `paper`",
    );
    assert_names(&bad("op = \"<\"", "op = \"<<\""), "bound[0].op", "<<");
    assert_names(&bad("analysis = \"hydrostatic\"", "analysis = \"dam\""), "study.analysis", "dam");
    assert_names(&bad("name = \"t\"", "name = 3"), "study.name", "string");
}

#[test]
fn names_axes_metrics_and_scales_are_checked() {
    assert_names(&bad("\"finished\", \"mean", "\"finishd\", \"mean"), "study.metrics[0]", "finishd");
    assert_names(&bad("values = [0.1, 0.125]", "values = []"), "profile.quick.sweep[0].values", "at least one");
    assert_names(
        &bad("values = [0.1, 0.125]", "values = [0.1, 0.1]"),
        "profile.quick.sweep[0].values[1]",
        "twice",
    );
    assert_names(
        &bad("{ key = \"numerics.dx\", values = [0.1, 0.125] }", "{ key = \"numerics.dx\" }"),
        "profile.quick.sweep[0]",
        "either",
    );
    let with = |w: &str| format!("{{ key = \"numerics.dx\", values = [0.1, 0.125], with = {{ {w} }} }}");
    assert_names(
        &bad("{ key = \"numerics.dx\", values = [0.1, 0.125] }", &with("\"numerics.h_factor\" = [1.3]")),
        "profile.quick.sweep[0].with.\"numerics.h_factor\"",
        "one value per axis value (2), has 1",
    );
    assert_names(
        &bad("{ key = \"numerics.dx\", values = [0.1, 0.125] }", &with("\"numerics.dx\" = [1.0, 2.0]")),
        "profile.quick.sweep[0].with.\"numerics.dx\"",
        "own key",
    );
    assert_names(
        &bad("{ key = \"numerics.dx\", values = [0.1, 0.125] }", &with("\"numerics.h_factor\" = [1.3, [1]]")),
        "profile.quick.sweep[0].with.\"numerics.h_factor\"[1]",
        "expected a number",
    );
    assert_names(
        &bad(
            "{ key = \"numerics.dx\", values = [0.1, 0.125] }",
            &format!("{}, {{ key = \"numerics.h_factor\", values = [2.0] }}", with("\"numerics.h_factor\" = [1.3, 1.5]")),
        ),
        "profile.quick.sweep[1]",
        "`numerics.h_factor` is set by two axes",
    );
    let good_with = GOOD.replacen(
        "{ key = \"numerics.dx\", values = [0.1, 0.125] }",
        &with("\"numerics.h_factor\" = [1.3, 1.5]"),
        1,
    );
    assert!(parse_study(&good_with, "study.toml").is_ok(), "companions of the right length parse");
    assert_names(&bad("times = \"sqrt_g_a\"", "times = \"furlongs\""), "bound[0].times", "furlongs");
    assert_names(&bad("metric = \"max_speed_end\"\nop", "metric = \"nothing\"\nop"), "bound[0].metric", "nothing");
    assert_names(
        &bad("axis = \"numerics.dx\"\n[[plot]]", "axis = \"numerics.chi\"\n[[plot]]"),
        "convergence.axis",
        "numerics.chi",
    );
    assert_names(
        &bad("file = \"zamanipour_2017_table1.csv\"", "file = \"../x.csv\""),
        "reference[0].file",
        "no path",
    );
    assert_names(&bad("kind = \"metric_vs_axis\"", "kind = \"pie\""), "plot[0].kind", "pie");
    assert_names(&bad("name = \"t\"", "name = \"a b\""), "study.name", "letters");
}

#[test]
fn convergence_is_one_block_or_several_of_values_or_errors() {
    use twophase_sph::verify::study::ConvergenceOf;
    let one = parse_study(GOOD, "study.toml").unwrap();
    assert_eq!(one.convergence.len(), 1, "a [convergence] table is one block");
    assert_eq!((one.convergence[0].of, one.convergence[0].quantity()), (ConvergenceOf::Value, "mean_error_26".to_string()));
    let block = |of: &str| format!("[[convergence]]\nmetric = \"mean_error_26\"\naxis = \"numerics.dx\"\n{of}");
    let two = format!("{}\n{}\n[[plot]]", block(""), block("of = \"error\"\n"));
    let many = parse_study(&GOOD.replacen("[convergence]\nmetric = \"mean_error_26\"\naxis = \"numerics.dx\"\n[[plot]]", &two, 1), "study.toml").unwrap();
    assert_eq!(many.convergence.len(), 2, "[[convergence]] tables are several");
    assert_eq!(many.convergence[1].of, ConvergenceOf::Error);
    assert_eq!((many.convergence[1].quantity(), many.convergence[1].quantity_text()), ("mean_error_26_abs_error".to_string(), "|mean_error_26 − reference|".to_string()));
    assert_names(&bad("axis = \"numerics.dx\"\n[[plot]]", "axis = \"numerics.dx\"\nof = \"errors\"\n[[plot]]"), "convergence", "errors");
    let limit = parse_study(&GOOD.replacen("axis = \"numerics.dx\"\n[[plot]]", "axis = \"numerics.dx\"\nof = \"limit\"\n[[plot]]", 1), "study.toml").unwrap();
    assert_eq!((limit.convergence[0].of, limit.convergence[0].quantity()), (ConvergenceOf::Limit, "mean_error_26".to_string()));
    // a value and its limit would give the same rows
    let both = format!("{}\n{}\n[[plot]]", block(""), block("of = \"limit\"\n"));
    assert_names(&bad("[convergence]\nmetric = \"mean_error_26\"\naxis = \"numerics.dx\"\n[[plot]]", &both), "convergence", "twice");
    let twice = format!("{}\n{}\n[[plot]]", block("of = \"error\"\n"), block("of = \"error\"\n"));
    assert_names(&bad("[convergence]\nmetric = \"mean_error_26\"\naxis = \"numerics.dx\"\n[[plot]]", &twice), "convergence", "twice");
    // an error needs the metric's reference
    let max_speed = "[convergence]\nmetric = \"max_speed_end\"\naxis = \"numerics.dx\"\nof = \"error\"\n[[plot]]";
    assert_names(&bad("[convergence]\nmetric = \"mean_error_26\"\naxis = \"numerics.dx\"\n[[plot]]", max_speed), "convergence.of", "needs a [[reference]]");
}

#[test]
fn curve_x_shift_must_be_finite_and_stride_at_least_1() {
    let curve = |shift: &str| {
        format!(
            "{GOOD}[[curve]]\nname = \"err\"\nmetric = \"mean_error_26\"\nfile = \"zamanipour_2017_table2.csv\"\nx = \"t_s\"\ny = \"grenier_et_al_percent\"\nlabel = \"Table 2\"\n{shift}"
        )
    };
    let spec = parse_study(&curve("x_shift = 0.175\n"), "study.toml").unwrap();
    assert_eq!(spec.curve[0].x_shift, 0.175);
    assert_eq!(parse_study(&curve(""), "study.toml").unwrap().curve[0].x_shift, 0.0, "x_shift defaults to 0");
    for v in ["nan", "inf", "-inf"] {
        let e = parse_study(&curve(&format!("x_shift = {v}\n")), "study.toml").expect_err("non-finite x_shift");
        assert_names(&e, "curve[0].x_shift", "finite");
    }
    assert_eq!(parse_study(&curve("stride = 25\n"), "study.toml").unwrap().curve[0].stride, Some(25));
    let e = parse_study(&curve("stride = 0\n"), "study.toml").expect_err("stride 0");
    assert_names(&e, "curve[0].stride", "at least 1");
    let e = parse_study(&curve("stride = -2\n"), "study.toml").expect_err("negative stride");
    assert!(e.to_string().contains("stride"), "{e}");
}

#[test]
fn delays_name_a_curve_a_time_and_a_new_metric() {
    let study = |delay: &str| {
        format!(
            "{GOOD}[[curve]]\nname = \"err\"\nmetric = \"mean_error_26\"\nfile = \"zamanipour_2017_table2.csv\"\nx = \"t_s\"\ny = \"grenier_et_al_percent\"\nlabel = \"Table 2\"\n[[delay]]\n{delay}"
        )
    };
    let spec = parse_study(&study("name = \"err_delay\"\ncurve = \"err\"\nat = 1.0\nrelative = true\n"), "study.toml").unwrap();
    assert_eq!((spec.delay[0].at, spec.delay[0].relative), (1.0, true));
    assert!(twophase_sph::verify::study_check::known_metrics(&spec).contains(&"err_delay".to_string()));
    assert!(!parse_study(&study("name = \"d\"\ncurve = \"err\"\nat = 1.0\n"), "study.toml").unwrap().delay[0].relative, "relative defaults to false");
    let e = parse_study(&study("name = \"d\"\ncurve = \"nothing\"\nat = 1.0\n"), "study.toml").expect_err("unknown curve");
    assert_names(&e, "delay[0].curve", "nothing");
    for at in ["0.0", "-1.0", "nan"] {
        let e = parse_study(&study(&format!("name = \"d\"\ncurve = \"err\"\nat = {at}\n")), "study.toml").expect_err("bad time");
        assert_names(&e, "delay[0].at", "> 0");
    }
    for taken in ["mean_error_26", "err_l2", "a b"] {
        let e = parse_study(&study(&format!("name = \"{taken}\"\ncurve = \"err\"\nat = 1.0\n")), "study.toml").expect_err("name taken");
        assert_names(&e, "delay[0].name", "new name");
    }
    let twice = study("name = \"d\"\ncurve = \"err\"\nat = 1.0\n[[delay]]\nname = \"d\"\ncurve = \"err\"\nat = 2.0\n");
    assert_names(&parse_study(&twice, "study.toml").expect_err("twice"), "delay[1].name", "new name");
}

#[test]
fn snapshot_plots_are_checked() {
    let snap = |body: &str| format!("kind = \"snapshots\"\n{body}");
    let from = "kind = \"metric_vs_axis\"\nmetric = \"mean_error_26\"\naxis = \"numerics.dx\"";
    let ok = GOOD.replacen(from, &snap("times = [0.5, 1.0]\nfield = \"p\""), 1);
    let spec = parse_study(&ok, "study.toml").unwrap();
    assert_eq!(spec.plot[0].times.as_deref(), Some(&[0.5, 1.0][..]));
    assert_names(&bad(from, &snap("times = []")), "plot[0].times", "finite times");
    assert_names(&bad(from, &snap("times = [-1.0]")), "plot[0].times", "finite times");
    assert_names(&bad(from, &snap("times = [1.0]\nfield = \"colour\"")), "plot[0].field", "colour");
    assert_names(&bad(from, &snap("times = [1.0]\ntime_scale = \"furlongs\"")), "plot[0].time_scale", "furlongs");
    assert_names(&bad(from, &snap("times = [1.0]\nmetric = \"mean_error_26\"")), "plot[0]", "no metric");
    assert_names(&bad(from, &format!("{from}\ntimes = [1.0]")), "plot[0].times", "only snapshots");
    // a zoom on the air takes its box from a phase snapshots plot at the same times
    let zoomed = GOOD.replacen(from, &snap("times = [0.5, 1.0]\nfield = \"phase\"\nzoom = \"air\""), 1);
    assert_eq!(parse_study(&zoomed, "study.toml").unwrap().plot[0].zoom, Some(twophase_sph::verify::study::Zoom::Air));
    assert_names(&bad(from, &snap("times = [1.0]\nfield = \"p\"\nzoom = \"air\"")), "plot[0].zoom", "phase");
    assert!(parse_study(&GOOD.replacen(from, &snap("times = [1.0]\nzoom = \"bubble\""), 1), "study.toml").unwrap_err().to_string().contains("bubble"));
    assert_names(&bad(from, &format!("{from}\nzoom = \"air\"")), "plot[0].times", "zoom");
}

#[test]
fn shipped_studies_load_and_plan_every_profile() {
    let studies = load_studies(&common::repo_path("verification/studies")).unwrap();
    let names: Vec<&str> = studies.iter().map(|s| s.name()).collect();
    let mut stems: Vec<String> = std::fs::read_dir(common::repo_path("verification/studies"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    assert_eq!(names, stems, "every study file loads, named as its file");
    for must in ["still_water", "still_water_table2", "laplace", "dam_break_open", "dam_break_walled"] {
        assert!(names.contains(&must), "{must} is shipped");
    }
    let sw = studies.iter().position(|s| s.name() == "still_water").unwrap();
    let out = std::path::Path::new("/nonexistent/out");
    let quick = plan_study(&studies[sw], sw, Profile::Quick, out).unwrap();
    assert_eq!(quick.iter().map(|r| r.name.as_str()).collect::<Vec<_>>(), ["dx_0.05", "dx_0.04"]);
    assert_eq!(quick[1].case.numerics.dx, 0.04);
    assert_eq!(quick[1].case.time.end, 0.5);
    assert_eq!(quick[1].dir, out.join("still_water/runs/quick/dx_0.04"));
    let paper = plan_study(&studies[sw], sw, Profile::Paper, out).unwrap();
    assert_eq!(paper.iter().map(|r| r.case.numerics.dx).collect::<Vec<_>>(), [0.03, 0.02, 0.01, 0.008]);
    let chi = plan_study(&studies[sw + 1], sw + 1, Profile::Standard, out).unwrap();
    // each χ with the paper's scheme and the modern one (the schemes issue)
    assert_eq!(chi.iter().map(|r| r.case.numerics.chi).collect::<Vec<_>>(), [0.01, 0.01, 0.02, 0.02, 0.04, 0.04, 0.08, 0.08, 0.1, 0.1]);
    assert!(chi.iter().all(|r| r.case.numerics.dx == 0.04 && r.case.time.end == 2.0));
    assert_eq!(chi[0].name, "chi_0.01__scheme_paper");
    assert_eq!(chi[1].name, "chi_0.01__scheme_riemann");
    let schemes: Vec<SchemeKind> = chi.iter().map(|r| r.case.numerics.scheme).collect();
    assert_eq!(schemes[..2], [SchemeKind::Paper, SchemeKind::Riemann]);
    assert_eq!((chi[1].case.numerics.lattice, chi[1].case.numerics.relax_time), (Lattice::Hexagonal, 2.0));
    let quick_chi = plan_study(&studies[sw + 1], sw + 1, Profile::Quick, out).unwrap();
    assert_eq!(quick_chi[0].name, "chi_0.01", "the quick profile keeps the paper's scheme only");
}

#[test]
fn a_bad_override_fails_at_planning_naming_the_study_and_run() {
    let dir = common::temp_dir("verify_bad_override");
    let case = common::repo_path("verification/cases/still_water.toml");
    let text = GOOD
        .replace("../cases/still_water.toml", case.to_str().unwrap())
        .replace("values = [0.1, 0.125]", "values = [0.1, -0.125]");
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let studies = load_studies(&dir).unwrap();
    let e = plan_study(&studies[0], 0, Profile::Quick, &dir).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("s.toml") && msg.contains("profile.quick run dx_-0.125") && msg.contains("numerics.dx"),
        "{msg}"
    );
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn skip_leaves_out_runs_naming_axes_and_values() {
    let dir = common::temp_dir("verify_skip");
    let case = common::repo_path("verification/cases/still_water.toml");
    let quick = "sweep = [{ key = \"numerics.dx\", values = [0.1, 0.125] }]";
    let with_skip = |skip: &str| {
        GOOD.replace("../cases/still_water.toml", case.to_str().unwrap()).replacen(
            quick,
            &format!(
                "sweep = [{{ key = \"numerics.dx\", values = [0.1, 0.125] }}, {{ name = \"w\", variants = [{{ name = \"a\" }}, {{ name = \"b\" }}] }}]\nskip = {skip}"
            ),
            1,
        )
    };
    let plan = |skip: &str| {
        std::fs::write(dir.join("s.toml"), with_skip(skip)).unwrap();
        let studies = load_studies(&dir)?;
        plan_study(&studies[0], 0, Profile::Quick, &dir)
    };
    let names = |skip: &str| plan(skip).unwrap().into_iter().map(|r| r.name).collect::<Vec<_>>();
    // a run is left out when it has one of the entry's values on every axis it names
    assert_eq!(names("[{ \"numerics.dx\" = [0.125], w = [\"b\"] }]"), ["dx_0.1__w_a", "dx_0.1__w_b", "dx_0.125__w_a"]);
    assert_eq!(names("[{ w = [\"a\"] }, { \"numerics.dx\" = [0.1] }]"), ["dx_0.125__w_b"]);
    assert_eq!(names("[]").len(), 4);
    let parse_err = |skip: &str| parse_study(&with_skip(skip), "study.toml").expect_err(skip);
    assert_names(&parse_err("[{}]"), "profile.quick.skip[0]", "names no axis");
    assert_names(&parse_err("[{ h = [1.0] }]"), "profile.quick.skip[0].h", "not an axis");
    assert_names(&parse_err("[{ w = [] }]"), "profile.quick.skip[0].w", "no value");
    assert_names(&parse_err("[{ \"numerics.dx\" = [0.2] }]"), "profile.quick.skip[0].numerics.dx[0]", "not on the axis");
    assert_names(&parse_err("[{ \"numerics.dx\" = [\"0.1\"] }]"), "skip[0].numerics.dx[0]", "0.1, 0.125");
    assert_names(&parse_err("[{ w = [1.0] }]"), "profile.quick.skip[0].w[0]", "a, b");
    let e = plan("[{ \"numerics.dx\" = [0.1, 0.125] }]").expect_err("every run left out");
    assert!(e.to_string().contains("profile.quick.skip") && e.to_string().contains("every run"), "{e}");
    assert_eq!(e.exit_code(), 2);
}

#[test]
fn ripples_name_a_series_a_start_and_a_new_metric() {
    let study = |ripple: &str| format!("{GOOD}[[ripple]]\n{ripple}");
    let spec = parse_study(&study("name = \"jitter\"\nmetric = \"relative_error\"\nafter = 0.3\n"), "study.toml").unwrap();
    assert_eq!((spec.ripple[0].metric.as_str(), spec.ripple[0].after), ("relative_error", 0.3));
    assert!(twophase_sph::verify::study_check::known_metrics(&spec).contains(&"jitter".to_string()));
    assert_eq!(parse_study(&study("name = \"j\"\nmetric = \"relative_error\"\n"), "study.toml").unwrap().ripple[0].after, 0.0, "after defaults to 0");
    let e = parse_study(&study("name = \"j\"\nmetric = \"finished\"\n"), "study.toml").expect_err("a metric, not a series");
    assert_names(&e, "ripple[0].metric", "not a time series");
    for after in ["-0.1", "nan", "inf"] {
        let e = parse_study(&study(&format!("name = \"j\"\nmetric = \"relative_error\"\nafter = {after}\n")), "study.toml").expect_err("bad start");
        assert_names(&e, "ripple[0].after", "≥ 0");
    }
    for taken in ["mean_error_26", "a b"] {
        let e = parse_study(&study(&format!("name = \"{taken}\"\nmetric = \"relative_error\"\n")), "study.toml").expect_err("name taken");
        assert_names(&e, "ripple[0].name", "new name");
    }
    let twice = study("name = \"j\"\nmetric = \"relative_error\"\n[[ripple]]\nname = \"j\"\nmetric = \"relative_error\"\n");
    assert_names(&parse_study(&twice, "study.toml").expect_err("twice"), "ripple[1].name", "new name");
}

#[test]
fn include_puts_shared_blocks_first_and_names_the_file_at_fault() {
    let dir = common::temp_dir("verify_include");
    std::fs::create_dir_all(dir.join("shared")).unwrap();
    let case = common::repo_path("verification/cases/still_water.toml");
    let with_include = |inc: &str| {
        GOOD.replace("../cases/still_water.toml", case.to_str().unwrap())
            .replacen("metrics = [", &format!("include = {inc}\nmetrics = ["), 1)
    };
    let shared_bound = "[[bound]]\nmetric = \"finished\"\nop = \"==\"\nvalue = 1.0\n";
    let load = |inc: &str, shared: &str| {
        std::fs::write(dir.join("shared/blocks.toml"), shared).unwrap();
        std::fs::write(dir.join("s.toml"), with_include(inc)).unwrap();
        twophase_sph::verify::study_load::load_study(&dir.join("s.toml"))
    };
    let s = load("[\"shared/blocks.toml\"]", shared_bound).unwrap();
    let bounds: Vec<&str> = s.spec.bound.iter().map(|b| b.metric.as_str()).collect();
    assert_eq!(bounds, ["finished", "max_speed_end"], "the included bound comes before the study's own");
    assert_eq!(s.spec.reference.len(), 1, "kinds the included file lacks are the study's alone");
    // two includes of the same file: its blocks twice, in order
    assert_eq!(load("[\"shared/blocks.toml\", \"shared/blocks.toml\"]", shared_bound).unwrap().spec.bound.len(), 3);
    let msg = |inc: &str, shared: &str| load(inc, shared).expect_err(inc).to_string();
    // an included file holds blocks only; its field errors name it
    let m = msg("[\"shared/blocks.toml\"]", "[study]\nname = \"x\"\n");
    assert!(m.contains("blocks.toml: ") && m.contains("unknown field `study`"), "{m}");
    let m = msg("[\"shared/blocks.toml\"]", "[[bound]]\nmetric = \"finished\"\nop = \"=\"\nvalue = 1.0\n");
    assert!(m.contains("blocks.toml: bound[0].op"), "{m}");
    let m = msg("[\"shared/blocks.toml\"]", "[[bound\n");
    assert!(m.contains("blocks.toml: (syntax)"), "{m}");
    // a missing or empty path names the study's field
    let m = msg("[\"shared/none.toml\"]", shared_bound);
    assert!(m.contains("s.toml: study.include[0]: ") && m.contains("none.toml"), "{m}");
    let m = msg("[\"shared/blocks.toml\", \"\"]", shared_bound);
    assert!(m.contains("s.toml: study.include[1]: ") && m.contains("empty path"), "{m}");
    // validation of the merged study names the study and its includes
    let m = msg("[\"shared/blocks.toml\"]", "[[bound]]\nmetric = \"no_such_metric\"\nop = \"<\"\nvalue = 1.0\n");
    assert!(m.contains("s.toml (with shared/blocks.toml, whose blocks come first): bound[0].metric"), "{m}");
    // text alone has no folder to read includes from
    assert_names(
        &parse_study(&with_include("[\"shared/blocks.toml\"]"), "study.toml").unwrap_err(),
        "study.include",
        "relative to the study file",
    );
}

#[test]
fn the_hysing_studies_share_their_benchmark_blocks() {
    let studies = load_studies(&common::repo_path("verification/studies")).unwrap();
    let get = |name: &str| &studies.iter().find(|s| s.name() == name).unwrap().spec;
    let bubble = get("hysing_bubble");
    let refs: Vec<&str> = bubble.reference.iter().map(|r| r.metric.as_str()).collect();
    assert_eq!(refs, ["rise_velocity_max", "centroid_z_end", "circularity_contour_min", "circularity_min"]);
    for name in ["hysing_bubble", "hysing_smoothing_length", "hysing_sound_speed"] {
        let s = get(name);
        assert_eq!((s.curve.len(), s.delay.len(), s.ripple.len(), s.bound.len()), (4, 2, 1, 3), "{name}");
        assert_eq!(s.curve, bubble.curve, "{name}: the same curves as hysing_bubble");
    }
}
