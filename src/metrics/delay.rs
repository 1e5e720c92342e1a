//! How late a computed time series follows a reference curve (bubble issue): for a
//! reference time t_r, the delay is t* − t_r [s], where t* is the first time our
//! series reaches the reference's value y_ref(t_r), linearly interpolated between
//! our samples. "Reaches" is read in the direction the reference moves from its
//! first point: a reference falling from y_ref(t_0) to y_ref(t_r) is reached when
//! ours ≤ y_ref(t_r). With `relative`, each series is first divided by its own
//! first value, so that an estimator's offset at t = 0 cancels.

use super::curve::interpolate;

/// Our series and the reference curve, both on the run's time axis [s], ascending.
#[derive(Debug, Clone, Copy)]
pub struct DelayInput<'a> {
    pub ours_t: &'a [f64],
    pub ours_y: &'a [f64],
    pub ref_t: &'a [f64],
    pub ref_y: &'a [f64],
}

/// t* − `at` [s]; `None` when `at` lies outside the reference's span, the reference
/// has not moved from its first value by then, a first value is 0 or not finite
/// (with `relative`), or ours never reaches the value.
pub fn delay(input: DelayInput, at: f64, relative: bool) -> Option<f64> {
    let DelayInput { ours_t, ours_y, ref_t, ref_y } = input;
    if ours_t.is_empty() || ours_t.len() != ours_y.len() {
        return None;
    }
    let first = |y: &[f64]| y.first().copied().filter(|v| v.is_finite() && *v != 0.0);
    let (ours0, ref0) = if relative { (first(ours_y)?, first(ref_y)?) } else { (1.0, 1.0) };
    let ref_start = *ref_y.first()? / ref0;
    let target = interpolate(ref_t, ref_y, at)? / ref0;
    let sign = (target - ref_start).signum();
    if !target.is_finite() || target == ref_start {
        return None;
    }
    let reached = |y: f64| sign * (y - target) >= 0.0;
    let k = ours_y.iter().position(|&y| reached(y / ours0))?;
    if k == 0 {
        return Some(ours_t[0] - at);
    }
    let (ta, tb, ya, yb) = (ours_t[k - 1], ours_t[k], ours_y[k - 1] / ours0, ours_y[k] / ours0);
    Some(ta + (tb - ta) * (target - ya) / (yb - ya) - at)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input<'a>(ot: &'a [f64], oy: &'a [f64], rt: &'a [f64], ry: &'a [f64]) -> DelayInput<'a> {
        DelayInput { ours_t: ot, ours_y: oy, ref_t: rt, ref_y: ry }
    }

    #[test]
    fn a_series_shifted_by_a_quarter_second_is_a_quarter_second_late() {
        // reference y = 1 − t on [0, 2]; ours y = 1 − (t − 0.25) after t = 0.25.
        let rt = [0.0, 2.0];
        let ry = [1.0, -1.0];
        let ot: Vec<f64> = (0..=30).map(|k| k as f64 * 0.1).collect();
        let oy: Vec<f64> = ot.iter().map(|t| (1.25 - t).min(1.0)).collect();
        let d = delay(input(&ot, &oy, &rt, &ry), 1.2, false).unwrap();
        assert!((d - 0.25).abs() < 1e-12, "{d}");
    }

    #[test]
    fn relative_divides_each_series_by_its_first_value() {
        // ours is the reference scaled by 0.95 (an offset at t = 0), on time: raw it
        // reaches the reference's value at t = 1 early, relative it is on time.
        let rt = [0.0, 2.0];
        let ry = [1.0, 0.8];
        let ot = [0.0, 1.0, 2.0];
        let oy = [0.95, 0.95 * 0.9, 0.95 * 0.8];
        let raw = delay(input(&ot, &oy, &rt, &ry), 1.0, false).unwrap();
        assert!((raw - (0.05 / 0.095 - 1.0)).abs() < 1e-12, "{raw}");
        let rel = delay(input(&ot, &oy, &rt, &ry), 1.0, true).unwrap();
        assert!(rel.abs() < 1e-12, "{rel}");
    }

    #[test]
    fn a_rising_reference_is_reached_from_below() {
        let rt = [0.0, 1.0];
        let ry = [0.0, 1.0];
        let ot = [0.0, 1.0, 2.0];
        let oy = [0.0, 0.25, 0.75];
        // the reference's 0.5 at t = 0.5; ours reaches 0.5 at t = 1.5
        let d = delay(input(&ot, &oy, &rt, &ry), 0.5, false).unwrap();
        assert!((d - 1.0).abs() < 1e-12, "{d}");
    }

    #[test]
    fn none_when_never_reached_outside_the_reference_or_flat() {
        let rt = [0.0, 2.0];
        let ry = [1.0, 0.0];
        let ot = [0.0, 1.0, 2.0];
        let oy = [1.0, 0.9, 0.8];
        assert_eq!(delay(input(&ot, &oy, &rt, &ry), 1.5, false), None);
        assert_eq!(delay(input(&ot, &oy, &rt, &ry), 2.5, false), None);
        assert_eq!(delay(input(&ot, &oy, &rt, &[1.0, 1.0]), 1.0, false), None);
        assert_eq!(delay(input(&ot, &[0.0, 0.0, 0.0], &rt, &ry), 1.0, true), None);
        assert_eq!(delay(input(&[], &[], &rt, &ry), 1.0, false), None);
    }

    #[test]
    fn a_series_already_past_the_value_at_its_start_is_early_by_the_whole_time() {
        let rt = [0.0, 2.0];
        let ry = [1.0, 0.0];
        let ot = [0.0, 1.0];
        let oy = [0.2, 0.1];
        let d = delay(input(&ot, &oy, &rt, &ry), 1.0, false).unwrap();
        assert!((d + 1.0).abs() < 1e-12, "{d}");
    }
}
