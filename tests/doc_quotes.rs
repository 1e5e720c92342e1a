//! The numbers `docs/FINDINGS.md` and `docs/SCHEMES.md` quote from the committed
//! report (`<!-- summary STUDY METRIC RUN -->` after each, `verify::quotes`) are the
//! report's values at the digits printed: a rerun that moves one fails here until
//! the doc is updated (`cargo run --release --bin verify -- quotes` lists them).

use std::path::Path;
use twophase_sph::verify::quotes::check_document;

/// Fewer quotes than this means the markers were lost, not that all hold.
const MIN_QUOTES: usize = 60;

#[test]
fn quoted_numbers_match_the_committed_report() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut total = 0;
    let mut stale = Vec::new();
    for doc in ["docs/FINDINGS.md", "docs/SCHEMES.md"] {
        let (n, bad) = check_document(&root.join(doc), &root.join("reports")).unwrap();
        total += n;
        stale.extend(bad.into_iter().map(|s| format!("{doc}:{}: {}", s.line, s.message)));
    }
    assert!(stale.is_empty(), "{} stale quotes:\n{}", stale.len(), stale.join("\n"));
    assert!(total >= MIN_QUOTES, "only {total} quoted numbers found");
}
