//! Provenance of a report: the git commit the binary was built from (`build.rs`;
//! "unknown" without git; "+ uncommitted changes" when its sources differed) and
//! the UTC date (from `SOURCE_DATE_EPOCH` when set, for reproducible reports).

use std::time::{SystemTime, UNIX_EPOCH};

/// Seconds per day.
const DAY_S: i64 = 86_400;

/// The commit this binary was built from, as text (`build.rs`): the full hash,
/// with " + uncommitted changes" when its sources differed from that commit, or
/// "unknown" when it was built without git. A run records the code that ran, not
/// the state of whatever directory it ran in.
pub fn git_commit() -> String {
    match (option_env!("SPH_GIT_COMMIT"), option_env!("SPH_GIT_DIRTY")) {
        (Some(c), Some("1")) => format!("{c} + uncommitted changes"),
        (Some(c), _) => c.to_string(),
        _ => "unknown".into(),
    }
}

/// Civil date (y, m, d) of a day count since 1970-01-01 (H. Hinnant's algorithm).
pub fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// "YYYY-MM-DD HH:MM UTC" of a Unix time.
pub fn utc_text(unix_s: i64) -> String {
    let (y, m, d) = civil_from_days(unix_s.div_euclid(DAY_S));
    let s = unix_s.rem_euclid(DAY_S);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02} UTC", s / 3600, (s % 3600) / 60)
}

/// Now (or `SOURCE_DATE_EPOCH`), as `utc_text`.
pub fn report_date() -> String {
    let t = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|v| v.trim().parse::<i64>().ok())
        .unwrap_or_else(|| SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64));
    utc_text(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn dates() {
        assert_eq!(utc_text(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc_text(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc_text(1_700_000_000), "2023-11-14 22:13 UTC");
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
        assert!(!git_commit().is_empty());
        if let Some(short) = option_env!("SPH_GIT_HASH") {
            // the full hash of the same build, with or without the dirty mark
            assert!(git_commit().starts_with(short), "{} / {short}", git_commit());
        }
    }
}
