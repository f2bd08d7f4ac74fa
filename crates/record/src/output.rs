//! The output file: checked at creation, written under a temporary name beside the final one,
//! renamed when complete, removed when dropped unfinished.

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::RecordError;

/// A file being written under a temporary name.
#[derive(Debug)]
pub(crate) struct TempOutput {
    final_path: PathBuf,
    temp_path: PathBuf,
    committed: bool,
}

impl TempOutput {
    /// Checks `path` and creates the temporary file `.<name>.partial` in the same directory (so the
    /// rename stays on one file system). Fails when `path` is a directory, its directory is
    /// missing, or the directory is not writable.
    pub(crate) fn create(path: &Path) -> Result<(Self, File), RecordError> {
        if path.is_dir() {
            return Err(RecordError::OutputIsDirectory {
                path: path.to_path_buf(),
            });
        }
        let name = path.file_name().ok_or_else(|| RecordError::NoFileName {
            path: path.to_path_buf(),
        })?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(RecordError::MissingDirectory {
                path: path.to_path_buf(),
                dir,
            });
        }
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(".partial");
        let temp_path = dir.join(temp_name);
        let file = File::create(&temp_path).map_err(|source| RecordError::Io {
            path: temp_path.clone(),
            action: "creating the temporary file",
            source,
        })?;
        // An existing final file that cannot be replaced should fail now, not after the run.
        if let Ok(meta) = std::fs::metadata(path)
            && meta.permissions().readonly()
        {
            let _ = std::fs::remove_file(&temp_path);
            return Err(RecordError::Io {
                path: path.to_path_buf(),
                action: "checking the existing file",
                source: std::io::Error::new(
                    std::io::ErrorKind::PermissionDenied,
                    "the file exists and is read-only",
                ),
            });
        }
        Ok((
            Self {
                final_path: path.to_path_buf(),
                temp_path,
                committed: false,
            },
            file,
        ))
    }

    /// The temporary path.
    #[cfg_attr(not(feature = "rerun"), allow(dead_code))]
    pub(crate) fn temp_path(&self) -> &Path {
        &self.temp_path
    }

    /// Renames the temporary file to the final name.
    pub(crate) fn commit(mut self) -> Result<(), RecordError> {
        std::fs::rename(&self.temp_path, &self.final_path).map_err(|source| RecordError::Io {
            path: self.final_path.clone(),
            action: "renaming the finished temporary file",
            source,
        })?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for TempOutput {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.temp_path);
        }
    }
}
