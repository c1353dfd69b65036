//! Where the REPL keeps its history: `$CLIPSX_HISTORY` if set (tests point it at a temporary
//! file), else `clipsx/history` under the user's data folder (`$XDG_DATA_HOME`, by default
//! `~/.local/share`).

use std::path::PathBuf;

/// The environment variable that overrides the history file's path.
pub const HISTORY_VAR: &str = "CLIPSX_HISTORY";

/// The history file, or `None` when there is no home folder to put it in.
pub fn path() -> Option<PathBuf> {
    let var = |name: &str| std::env::var_os(name).filter(|v| !v.is_empty());
    if let Some(file) = var(HISTORY_VAR) {
        return Some(PathBuf::from(file));
    }
    let data = var("XDG_DATA_HOME")
        .map(PathBuf::from)
        .or_else(|| var("HOME").map(|home| PathBuf::from(home).join(".local/share")))?;
    Some(data.join("clipsx").join("history"))
}

/// Makes the history file's folder, so that saving can succeed.
pub fn prepare(path: &std::path::Path) {
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
}
