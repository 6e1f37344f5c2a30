//! Output files that are never half-written, and the JSON envelope of every command's report.
//!
//! [`AtomicFile`] writes into a temporary file beside the destination and renames it over the
//! destination only when [`AtomicFile::commit`] is called: an error, a panic or a kill part-way
//! leaves the previous file (or no file) in place, never a truncated one. Rename within one
//! directory is atomic on POSIX file systems.

use serde::Serialize;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Version of the JSON output contract (docs/schema/). Bumped when a key is renamed or removed.
pub const SCHEMA_VERSION: u32 = 1;

/// A file being written: bytes go to `.<name>.tmp-<pid>` beside `dest`, renamed on commit and
/// deleted if dropped uncommitted.
#[derive(Debug)]
pub struct AtomicFile {
    dest: PathBuf,
    tmp: PathBuf,
    file: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Open a temporary file in the destination's directory (so the rename cannot cross file
    /// systems). Fails if the directory does not exist or is not writable.
    pub fn create(dest: &Path) -> io::Result<AtomicFile> {
        let name = dest
            .file_name()
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
        if dest.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "is a directory, not a file",
            ));
        }
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".tmp-{}", std::process::id()));
        let tmp = dest.with_file_name(tmp_name);
        let file = File::create(&tmp)?;
        Ok(AtomicFile {
            dest: dest.to_path_buf(),
            tmp,
            file: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The destination path (for messages).
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Flush, sync and rename the temporary file over the destination.
    pub fn commit(mut self) -> io::Result<()> {
        let file = self.file.take().expect("AtomicFile committed twice");
        let file = file.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&self.tmp, &self.dest)
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write(buf),
            None => Err(io::Error::other("AtomicFile already committed")),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Write `contents` to `dest` atomically.
pub fn write_atomic(dest: &Path, contents: &[u8]) -> io::Result<()> {
    let mut f = AtomicFile::create(dest)?;
    f.write_all(contents)?;
    f.commit()
}

/// The JSON envelope: `{"schema_version": 1, "command": "...", <the report's fields>}`.
#[derive(Serialize)]
struct Envelope<'a, R: Serialize> {
    schema_version: u32,
    command: &'a str,
    #[serde(flatten)]
    report: &'a R,
}

/// Serialise a command's typed report as pretty JSON inside the envelope. Non-finite numbers
/// serialise as `null` (serde_json's rule): a report must not carry one as an answer.
pub fn to_json<R: Serialize>(command: &str, report: &R) -> Result<String, serde_json::Error> {
    serde_json::to_string_pretty(&Envelope {
        schema_version: SCHEMA_VERSION,
        command,
        report,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commit_renames_and_drop_leaves_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let dest = dir.path().join("out.csv");
        std::fs::write(&dest, "old").unwrap();
        {
            let mut f = AtomicFile::create(&dest).unwrap();
            f.write_all(b"half").unwrap();
            // dropped without commit: the old file stays, the temporary is gone
        }
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        write_atomic(&dest, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn missing_directory_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        assert!(AtomicFile::create(&dir.path().join("no/such/dir/x.csv")).is_err());
        assert!(AtomicFile::create(dir.path()).is_err());
    }

    #[test]
    fn envelope_flattens_the_report() {
        #[derive(Serialize)]
        struct R {
            airspeed_m_s: f64,
        }
        let s = to_json("turn", &R { airspeed_m_s: 60.0 }).unwrap();
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["schema_version"], 1);
        assert_eq!(v["command"], "turn");
        assert_eq!(v["airspeed_m_s"], 60.0);
    }
}
