//! Safe extraction of an FMU (or SSP) archive.
//!
//! Every entry is checked before anything is written: no absolute paths or drive letters, no `..`,
//! no backslashes, no symbolic links, nothing that would land outside the extraction folder, and
//! limits on the number of entries and on the bytes actually inflated (zip bombs).

use crate::Error;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// Limits on what one archive may unpack to.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Largest total of uncompressed bytes.
    pub max_bytes: u64,
    /// Largest number of entries.
    pub max_entries: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_bytes: 2 << 30,
            max_entries: 20_000,
        }
    }
}

fn bad(archive: &Path, reason: String) -> Error {
    Error::Archive {
        path: archive.to_path_buf(),
        reason,
    }
}

/// The relative path an entry name may be written to, or why it may not.
fn safe_relative(name: &str) -> Result<PathBuf, String> {
    if name.contains('\\') {
        return Err(format!(
            "entry \"{name}\" uses a backslash; ZIP paths use \"/\""
        ));
    }
    if name.starts_with('/') || name.as_bytes().get(1) == Some(&b':') {
        return Err(format!("entry \"{name}\" has an absolute path"));
    }
    let p = Path::new(name);
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::Normal(s) => out.push(s),
            Component::CurDir => {}
            Component::ParentDir => {
                return Err(format!(
                    "entry \"{name}\" climbs out of the archive with \"..\""
                ));
            }
            Component::RootDir | Component::Prefix(_) => {
                return Err(format!("entry \"{name}\" has an absolute path"));
            }
        }
    }
    Ok(out)
}

/// Extract `archive` into the existing, empty folder `dest`.
pub fn extract(archive: &Path, dest: &Path, limits: Limits) -> Result<(), Error> {
    let f = std::fs::File::open(archive).map_err(|e| bad(archive, format!("cannot open: {e}")))?;
    let mut zip =
        zip::ZipArchive::new(f).map_err(|e| bad(archive, format!("not a ZIP archive: {e}")))?;
    if zip.len() > limits.max_entries {
        return Err(bad(
            archive,
            format!(
                "{} entries, more than the limit of {}",
                zip.len(),
                limits.max_entries
            ),
        ));
    }
    // First pass: check every entry's name and kind, so a bad archive writes nothing at all.
    let mut plan = Vec::with_capacity(zip.len());
    for i in 0..zip.len() {
        let e = zip
            .by_index_raw(i)
            .map_err(|e| bad(archive, format!("entry {i} is unreadable: {e}")))?;
        let name = e
            .name()
            .map_err(|er| bad(archive, format!("entry {i} has an unreadable name: {er}")))?
            .into_owned();
        if e.is_symlink() {
            return Err(bad(archive, format!("entry \"{name}\" is a symbolic link")));
        }
        let rel = safe_relative(&name).map_err(|r| bad(archive, r))?;
        let target = dest.join(&rel);
        if !target.starts_with(dest) {
            return Err(bad(
                archive,
                format!("entry \"{name}\" would land outside {}", dest.display()),
            ));
        }
        plan.push((i, rel, e.is_dir()));
    }
    let mut total: u64 = 0;
    for (i, rel, is_dir) in plan {
        let target = dest.join(&rel);
        if is_dir {
            std::fs::create_dir_all(&target)
                .map_err(|e| bad(archive, format!("cannot create {}: {e}", target.display())))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| bad(archive, format!("cannot create {}: {e}", parent.display())))?;
        }
        let mut e = zip
            .by_index(i)
            .map_err(|e| bad(archive, format!("entry {i} is unreadable: {e}")))?;
        let mut out = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&target)
            .map_err(|e| bad(archive, format!("cannot create {}: {e}", target.display())))?;
        let budget = limits.max_bytes.saturating_sub(total);
        let copied = std::io::copy(&mut (&mut e).take(budget + 1), &mut out).map_err(|err| {
            bad(
                archive,
                format!("cannot inflate \"{}\": {err}", rel.display()),
            )
        })?;
        total += copied;
        if total > limits.max_bytes {
            return Err(bad(
                archive,
                format!(
                    "unpacks to more than the limit of {} bytes",
                    limits.max_bytes
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_checked() {
        assert!(safe_relative("binaries/linux64/x.so").is_ok());
        assert!(safe_relative("./modelDescription.xml").is_ok());
        for bad in ["/etc/passwd", "../x", "a/../../x", "C:/x", "a\\b"] {
            assert!(safe_relative(bad).is_err(), "{bad}");
        }
    }
}
