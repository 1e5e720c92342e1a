//! The Hysing et al. (2009) test-case-1 time series in `reference_data/` (MooNMD,
//! level 4, converted from the benchmark's `c1g3l4.txt`) agrees with the
//! benchmark's Table IV (`hysing_2009_case1.csv`) at its extrema: the check that
//! the conversion kept the right columns. The Table IV times are given to
//! ±0.01 s (`reference_data/README.md`); the values are the finest levels of all
//! groups, which agree to about 0.1 %.

mod common;

use twophase_sph::verify::reference::{read_table, RefTable};

/// Relative agreement of the series' extrema with Table IV.
const VALUE_TOL: f64 = 1e-3;
/// Agreement of the times of the extrema [s] (Table IV's ±0.01 s).
const TIME_TOL: f64 = 0.01;

fn table(name: &str) -> RefTable {
    read_table(&common::repo_path(&format!("reference_data/{name}"))).unwrap()
}

fn column(t: &RefTable, name: &str) -> Vec<f64> {
    t.column(name).unwrap_or_else(|| panic!("no column {name} in {:?}", t.header))
}

#[test]
fn moonmd_series_matches_table_iv_at_its_extrema() {
    let s = table("hysing_2009_case1_moonmd_l4.csv");
    let v = table("hysing_2009_case1_values.csv");
    let (t, circ, zc, vr) = (column(&s, "t_s"), column(&s, "circularity"), column(&s, "centroid_z_m"), column(&s, "rise_velocity_m_per_s"));
    assert_eq!(t.len(), 2102);
    assert!(t.windows(2).all(|w| w[1] > w[0]), "times ascend");
    let want = |c: &str| column(&v, c)[0];

    let k = (0..vr.len()).max_by(|&a, &b| vr[a].total_cmp(&vr[b])).unwrap();
    assert!((vr[k] / want("rise_velocity_max_m_per_s") - 1.0).abs() < VALUE_TOL, "largest rise velocity {}", vr[k]);
    assert!((t[k] - want("t_rise_velocity_max_s")).abs() < TIME_TOL, "at t = {}", t[k]);

    let k = (0..circ.len()).min_by(|&a, &b| circ[a].total_cmp(&circ[b])).unwrap();
    assert!((circ[k] / want("circularity_min") - 1.0).abs() < VALUE_TOL, "smallest circularity {}", circ[k]);
    assert!((t[k] - want("t_circularity_min_s")).abs() < TIME_TOL, "at t = {}", t[k]);

    let last = t.len() - 1;
    assert!((t[last] - 3.0).abs() < TIME_TOL, "ends at t = {}", t[last]);
    assert!((zc[last] / want("centroid_z_at_t3_m") - 1.0).abs() < VALUE_TOL, "centroid at t = 3 s {}", zc[last]);
    // the initial state: the bubble at rest, round, centred at z = 0.5 m
    assert!(vr[0].abs() < 2e-3 && (circ[0] - 1.0).abs() < 1e-9 && (zc[0] - 0.5).abs() < 1e-4);
}
