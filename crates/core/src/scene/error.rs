//! Scene errors: what is wrong, where (file, line, column, key), what would be valid.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a scene something was found.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Location {
    /// The scene (or particle) file, if the scene came from a file.
    pub file: Option<PathBuf>,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// 1-based column, where known.
    pub column: Option<usize>,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self
            .file
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "<scene>".to_string());
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "{file}:{l}:{c}"),
            (Some(l), None) => write!(f, "{file}:{l}"),
            _ => write!(f, "{file}"),
        }
    }
}

/// Everything that can be wrong with a scene before a run starts.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The scene or a file it names could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file that could not be read.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not valid TOML, or does not fit the schema (unknown key,
    /// wrong type, missing key).
    #[error("{location}: {message}{}", key_suffix(key))]
    Syntax {
        /// Where.
        location: Location,
        /// The dotted key path, where known (`materials[1].density`).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A value is out of range or refers to something that does not exist.
    #[error("{location}: `{key}`: {message}")]
    Invalid {
        /// Where.
        location: Location,
        /// The dotted key path (`interactions[0].restitution`).
        key: String,
        /// What is wrong and what would be valid.
        message: String,
    },
}

fn key_suffix(key: &str) -> String {
    if key.is_empty() {
        String::new()
    } else {
        format!(" (key `{key}`)")
    }
}

impl SceneError {
    /// An out-of-range value at `key`, location filled in later by the loader.
    pub fn invalid(key: impl Into<String>, message: impl Into<String>) -> Self {
        SceneError::Invalid {
            location: Location::default(),
            key: key.into(),
            message: message.into(),
        }
    }

    /// Where the error is, if it has a place in a file.
    pub fn location(&self) -> Option<&Location> {
        match self {
            SceneError::Io { .. } => None,
            SceneError::Syntax { location, .. } | SceneError::Invalid { location, .. } => {
                Some(location)
            }
        }
    }

    /// The key path the error concerns ("" where none).
    pub fn key(&self) -> &str {
        match self {
            SceneError::Io { .. } => "",
            SceneError::Syntax { key, .. } | SceneError::Invalid { key, .. } => key,
        }
    }

    /// The error placed in the scene file `path` where it has no file yet
    /// (errors found after loading, e.g. while a `[bed]` is generated):
    /// the file, and the line and column of its key when `text` (the
    /// file's content) is given. Errors that already name a file are kept.
    pub fn in_file(mut self, path: &Path, text: Option<&str>) -> Self {
        let key = self.key().to_string();
        if let Some(loc) = self.location_mut() {
            if loc.file.is_none() {
                loc.file = Some(path.to_path_buf());
                if let Some(off) = text.and_then(|t| super::spans::offset_of(t, &key)) {
                    let (line, column) = super::spans::line_column(text.unwrap_or(""), off);
                    loc.line = Some(line);
                    loc.column = Some(column);
                }
            }
        }
        self
    }

    pub(crate) fn location_mut(&mut self) -> Option<&mut Location> {
        match self {
            SceneError::Io { .. } => None,
            SceneError::Syntax { location, .. } | SceneError::Invalid { location, .. } => {
                Some(location)
            }
        }
    }
}
