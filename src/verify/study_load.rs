//! Reading study files: size limit, TOML syntax, the schema of `study` (every
//! error names the file and the field), then `study_check`'s validation.

use super::study::{Study, StudyFile};
use crate::error::{Result, SphError};
use std::path::{Path, PathBuf};

/// Largest study file accepted [bytes].
pub const MAX_STUDY_BYTES: u64 = 1 << 20;

/// Read and validate one study file.
pub fn load_study(path: &Path) -> Result<Study> {
    let file = path.display().to_string();
    let unreadable = |e: std::io::Error| SphError::input(&file, "(file)", format!("cannot read the study file: {e}"));
    let meta = std::fs::metadata(path).map_err(unreadable)?;
    if meta.len() > MAX_STUDY_BYTES {
        return Err(SphError::input(
            &file,
            "(file)",
            format!("{} bytes is larger than the {MAX_STUDY_BYTES} bytes a study file may have", meta.len()),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(unreadable)?;
    let spec = parse_study(&text, &file)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let case_path = dir.join(&spec.study.case);
    Ok(Study {
        spec,
        file: path.to_path_buf(),
        case_path,
    })
}

/// Parse and validate study text; `file` names it in errors.
pub fn parse_study(text: &str, file: &str) -> Result<StudyFile> {
    let table: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| SphError::input(file, "(syntax)", e.to_string().trim_end().to_string()))?;
    let spec: StudyFile = serde_path_to_error::deserialize(table).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        SphError::input(file, if path == "." { "(top level)".to_string() } else { path }, inner.message().to_string())
    })?;
    super::study_check::validate(&spec, file)?;
    Ok(spec)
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
