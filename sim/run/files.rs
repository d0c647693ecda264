//! Whole files or none: every output of a run is written beside its path, then renamed.

use super::error::RunError;
use std::path::Path;

/// Writes `content` to a temporary file beside `path`, then renames it: a killed run leaves
/// whole files or none.
pub(crate) fn write_file_at(path: &Path, content: &[u8]) -> Result<(), RunError> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    std::fs::write(&tmp, content)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|err| RunError::Io { path: path.to_path_buf(), err })
}
