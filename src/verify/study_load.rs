//! Reading study files: size limit, TOML syntax, the schema of `study` (every
//! error names the file and the field), the shared blocks of `study.include`,
//! then `study_check`'s validation.

use super::study::{SharedBlocks, Study, StudyFile};
use crate::error::{Result, SphError};
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

/// Largest study file (or included file) accepted [bytes].
pub const MAX_STUDY_BYTES: u64 = 1 << 20;

/// Read and validate one study file, with the files it includes.
pub fn load_study(path: &Path) -> Result<Study> {
    let file = path.display().to_string();
    let text = read_limited(path, "the study file")?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let spec = parse_study_in(&text, &file, Some(dir))?;
    let case_path = dir.join(&spec.study.case);
    Ok(Study {
        spec,
        file: path.to_path_buf(),
        case_path,
    })
}

/// Parse and validate study text; `file` names it in errors. A study with
/// `study.include` must be read from its file ([`load_study`]).
pub fn parse_study(text: &str, file: &str) -> Result<StudyFile> {
    parse_study_in(text, file, None)
}

/// Parse and validate study text whose includes are relative to `dir` (none: an
/// include is an error).
pub fn parse_study_in(text: &str, file: &str, dir: Option<&Path>) -> Result<StudyFile> {
    let mut spec: StudyFile = parse_toml(text, file)?;
    let includes = spec.study.include.clone();
    if includes.is_empty() {
        super::study_check::validate(&spec, file)?;
        return Ok(spec);
    }
    let Some(dir) = dir else {
        return Err(SphError::input(file, "study.include", "included files are read relative to the study file: load it from its file"));
    };
    let mut shared: Vec<SharedBlocks> = Vec::with_capacity(includes.len());
    for (k, inc) in includes.iter().enumerate() {
        if inc.as_os_str().is_empty() {
            return Err(SphError::input(file, format!("study.include[{k}]"), "an empty path: name a file relative to the study file"));
        }
        let path = dir.join(inc);
        let text = read_limited(&path, "the file included by study.include")
            .map_err(|e| SphError::input(file, format!("study.include[{k}]"), e.to_string()))?;
        shared.push(parse_toml(&text, &path.display().to_string())?);
    }
    // the last first, so that the first listed ends up in front
    for blocks in shared.into_iter().rev() {
        spec.prepend(blocks);
    }
    let names: Vec<String> = includes.iter().map(|p| p.display().to_string()).collect();
    super::study_check::validate(&spec, &format!("{file} (with {}, whose blocks come first)", names.join(", ")))?;
    Ok(spec)
}

/// The text of `path`, at most [`MAX_STUDY_BYTES`]; `what` names it in errors.
fn read_limited(path: &Path, what: &str) -> Result<String> {
    let file = path.display().to_string();
    let unreadable = |e: std::io::Error| SphError::input(&file, "(file)", format!("cannot read {what}: {e}"));
    let meta = std::fs::metadata(path).map_err(unreadable)?;
    if meta.len() > MAX_STUDY_BYTES {
        return Err(SphError::input(
            &file,
            "(file)",
            format!("{} bytes is larger than the {MAX_STUDY_BYTES} bytes a study file may have", meta.len()),
        ));
    }
    std::fs::read_to_string(path).map_err(unreadable)
}

/// TOML text into `T`, every error naming `file` and the field.
fn parse_toml<T: DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| SphError::input(file, "(syntax)", e.to_string().trim_end().to_string()))?;
    serde_path_to_error::deserialize(table).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        SphError::input(file, if path == "." { "(top level)".to_string() } else { path }, inner.message().to_string())
    })
}

/// Every `*.toml` in `dir`, sorted by file name, loaded.
pub fn load_studies(dir: &Path) -> Result<Vec<Study>> {
    let rd = std::fs::read_dir(dir).map_err(|e| SphError::Usage(format!("--studies {}: {e}", dir.display())))?;
    let mut paths: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(SphError::Usage(format!("--studies {}: no study files (*.toml) there", dir.display())));
    }
    let studies: Vec<Study> = paths.iter().map(|p| load_study(p)).collect::<Result<_>>()?;
    for (k, s) in studies.iter().enumerate() {
        if let Some(o) = studies[..k].iter().find(|o| o.name() == s.name()) {
            return Err(SphError::input(
                s.file_label(),
                "study.name",
                format!("`{}` is already the name of {}", s.name(), o.file_label()),
            ));
        }
    }
    Ok(studies)
}
