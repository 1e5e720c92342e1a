//! The verification harness behind the `verify` binary (issue 3).
//!
//! A study is data: a TOML file in `verification/studies/` (read by `study_load`,
//! checked by `study_check`) names a base case, the
//! parameters swept per profile, the metrics, the reference each metric is compared
//! with, the acceptance bounds and the plots (`study`). `plan` expands a study into
//! runs (one `--set` list each, the run folder named from the overrides), `runner`
//! runs them (reusing finished runs, `--jobs` in parallel, one progress bar),
//! `analysis` turns a run's frames into metrics and time series (`result`),
//! `snapshots` keeps particle pictures at chosen times,
//! `evaluate` compares them with references and bounds (`summary`), `study_report`
//! writes each study's tables and `study_plots` its plots (both from a
//! `study_ctx::Ctx`), `index` the top-level `index.html`, and
//! `shard` the `--shard I/N` manifests and `verify merge`. `app` ties it together;
//! `quotes` checks the numbers the docs quote against `summary.json`.

pub mod analysis;
pub mod app;
pub mod cost;
pub mod evaluate;
pub mod index;
pub mod plan;
pub mod quotes;
pub mod reference;
pub mod result;
pub mod runner;
pub mod scoreboard;
pub mod shard;
pub mod snapshots;
pub mod study;
pub mod study_check;
pub mod study_load;
pub mod study_ctx;
pub mod study_plots;
pub mod study_report;
pub mod summary;

/// How thoroughly to verify: the same studies at different resolutions and times.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// For CI: coarse, short (all studies in minutes on 2 cores).
    Quick,
    /// Default: the paper's trends, mostly at coarser Δx (about 2 hours on 2 cores).
    Standard,
    /// The paper's own resolutions and times.
    Paper,
}

impl Profile {
    /// Every profile, from the coarsest.
    pub const ALL: [Profile; 3] = [Profile::Quick, Profile::Standard, Profile::Paper];

    /// Lower-case name, as in study files and folder names.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Standard => "standard",
            Profile::Paper => "paper",
        }
    }
}
