//! What the diagnostic examples share: the case named on their command line.

use twophase_sph::case::{build, load_case, Case, Setup};
use twophase_sph::SphError;

/// The case file and `key=value` overrides on the command line of example
/// `example`, loaded and built; prints the usage line or the error and exits with
/// status 2 where they cannot be.
pub fn case_from_args(example: &str) -> (Case, Setup) {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 2 {
        eprintln!("usage: {example} CASE.toml [key=value ...]");
        std::process::exit(2);
    }
    let case = load_case(std::path::Path::new(&args[1]), &args[2..]).unwrap_or_else(|e| fail(e));
    let set_up = build(&case, &args[1]).unwrap_or_else(|e| fail(e));
    (case, set_up)
}

/// Print `e` and exit with status 2.
fn fail(e: SphError) -> ! {
    eprintln!("{e}");
    std::process::exit(2)
}
