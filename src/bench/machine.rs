//! The machine a benchmark ran on: CPU model (`/proc/cpuinfo`), cores, the load
//! average just before measuring (`/proc/loadavg`), the cores' busy share over a
//! short window (`/proc/stat`), free memory
//! (`/proc/meminfo`), the code's commit and the date.

use crate::report::meta::{git_commit, report_date};
use serde::Serialize;

/// Bytes per kB in `/proc/meminfo`.
const KIB: u64 = 1024;

/// Provenance of one benchmark session.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Machine {
    pub cpu_model: String,
    /// Logical cores available to this process.
    pub cores: usize,
    /// 1-, 5- and 15-minute load averages before measuring [-].
    pub load_before: [f64; 3],
    pub commit: String,
    pub date: String,
}

/// The CPU model name ("unknown" without `/proc/cpuinfo`).
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split(':').nth(1)).map(|m| m.trim().to_string()))
        .unwrap_or_else(|| "unknown".into())
}

/// Load averages (1, 5, 15 min); NaN without `/proc/loadavg`.
pub fn load_average() -> [f64; 3] {
    let s = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let mut v = s.split_whitespace().map(|w| w.parse::<f64>().unwrap_or(f64::NAN));
    [v.next().unwrap_or(f64::NAN), v.next().unwrap_or(f64::NAN), v.next().unwrap_or(f64::NAN)]
}

/// Busy and total jiffies of all cores from `/proc/stat`'s `cpu` line: busy is
/// user + nice + system + irq + softirq (idle, iowait and steal are not).
fn cpu_jiffies(stat: &str) -> Option<(u64, u64)> {
    let line = stat.lines().find(|l| l.starts_with("cpu "))?;
    let v: Vec<u64> = line.split_whitespace().skip(1).map(|w| w.parse().ok()).collect::<Option<_>>()?;
    let at = |k: usize| v.get(k).copied().unwrap_or(0);
    let busy = at(0) + at(1) + at(2) + at(5) + at(6);
    Some((busy, busy + at(3) + at(4) + at(7)))
}

/// The share of all cores that other processes kept busy over `window` [-]
/// (call it while this process idles); None without `/proc/stat`.
pub fn busy_share(window: std::time::Duration) -> Option<f64> {
    let read = || std::fs::read_to_string("/proc/stat").ok().and_then(|s| cpu_jiffies(&s));
    let a = read()?;
    std::thread::sleep(window);
    let b = read()?;
    let total = b.1.checked_sub(a.1)?;
    (total > 0).then(|| b.0.saturating_sub(a.0) as f64 / total as f64)
}

/// Available memory [B] (`MemAvailable`), if known.
pub fn available_memory() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = s.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * KIB)
}

/// Logical cores available to this process.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

impl Machine {
    /// Describe this machine now (read the load before starting any measurement).
    pub fn now() -> Self {
        Self { cpu_model: cpu_model(), cores: cores(), load_before: load_average(), commit: git_commit(), date: report_date() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn busy_jiffies_leave_out_idle_iowait_and_steal() {
        // user nice system idle iowait irq softirq steal guest guest_nice
        let stat = "cpu  100 20 30 800 40 5 5 70 0 0\ncpu0 50 10 15 400 20 2 3 35 0 0\n";
        assert_eq!(cpu_jiffies(stat), Some((160, 1070)));
        assert_eq!(cpu_jiffies("intr 1 2\n"), None);
    }

    #[test]
    fn describes_this_machine() {
        let m = Machine::now();
        assert!(m.cores >= 1 && !m.cpu_model.is_empty() && !m.commit.is_empty());
    }
}
