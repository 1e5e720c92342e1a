//! How much a time series jitters from frame to frame (bubble issue: the rise
//! velocity of a weakly-compressible bubble rides the closed column's acoustic
//! mode): the rms over the interior frames after a start time of each frame's
//! departure from the mean of its two neighbours, y_k − (y_{k−1} + y_{k+1})/2 (half
//! the second difference), in the series' unit. A straight line gives 0; a sine of
//! amplitude A and period T sampled every Δt gives A (1 − cos 2πΔt/T)/√2, so the
//! value depends on the frame interval and is compared between runs that share it.

/// The rms departure over frames k with t_k > `after` and both neighbours present;
/// `None` with fewer than one such frame, mismatched lengths, or a non-finite value.
pub fn ripple(t: &[f64], y: &[f64], after: f64) -> Option<f64> {
    if t.len() != y.len() || t.len() < 3 {
        return None;
    }
    let (mut sum, mut n) = (0.0, 0usize);
    for k in 1..t.len() - 1 {
        if t[k] > after {
            let d = y[k] - 0.5 * (y[k - 1] + y[k + 1]);
            sum += d * d;
            n += 1;
        }
    }
    let r = (sum / n as f64).sqrt();
    (n > 0 && r.is_finite()).then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 * dt).collect()
    }

    #[test]
    fn a_straight_line_has_none() {
        let t = frames(20, 0.05);
        let y: Vec<f64> = t.iter().map(|t| 0.1 + 2.0 * t).collect();
        assert!(ripple(&t, &y, 0.0).unwrap() < 1e-15);
    }

    #[test]
    fn a_sine_gives_its_amplitude_times_one_minus_cos_over_root_two() {
        // A = 0.01, T = 0.3 s, frames every 0.05 s: interior frames 1..=180 span
        // 30 whole periods, over which the mean of sin² is ½ exactly
        let (a, period, dt) = (0.01, 0.3, 0.05);
        let t = frames(182, dt);
        let w = 2.0 * std::f64::consts::PI / period;
        let y: Vec<f64> = t.iter().map(|t| 0.2 + a * (w * t).sin()).collect();
        let expect = a * (1.0 - (w * dt).cos()) / 2f64.sqrt();
        let r = ripple(&t, &y, 0.0).unwrap();
        assert!((r - expect).abs() < 1e-9 * expect, "{r} against {expect}");
    }

    #[test]
    fn only_frames_after_the_start_count() {
        // a spike at t = 0.1 is ignored after 0.2; a spike at 0.5 is not
        let t = frames(11, 0.1);
        let mut y = vec![0.0; 11];
        y[1] = 1.0;
        assert_eq!(ripple(&t, &y, 0.2), Some(0.0));
        y[5] = 1.0;
        // frames 3..=9 count (7); frame 5 departs by 1, frames 4 and 6 by −½
        let expect = ((1.0 + 0.25 + 0.25) / 7.0f64).sqrt();
        assert!((ripple(&t, &y, 0.2).unwrap() - expect).abs() < 1e-15);
    }

    #[test]
    fn too_short_mismatched_or_not_finite_is_none() {
        assert_eq!(ripple(&[0.0, 1.0], &[0.0, 1.0], 0.0), None);
        assert_eq!(ripple(&[0.0, 1.0, 2.0], &[0.0, 1.0], 0.0), None);
        assert_eq!(ripple(&[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0], 1.0), None, "no interior frame after 1");
        assert_eq!(ripple(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 2.0], 0.0), None);
    }
}
