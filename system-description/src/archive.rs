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
    extract_matching(archive, dest, limits, |_| true)
}

/// Extract the entries of `archive` whose names `wanted` accepts into the existing, empty folder
/// `dest`. Every entry is checked as [`extract`] checks it, the unwanted ones too (an archive with
/// one bad name is refused whole), but only the wanted ones are inflated and count towards
/// `limits.max_bytes`. A master opening an FMU needs its description, its resources and the
/// host's binary folder, not the binaries of other platforms.
pub fn extract_matching(
    archive: &Path,
    dest: &Path,
    limits: Limits,
    wanted: impl Fn(&str) -> bool,
) -> Result<(), Error> {
    let (mut zip, plan) = checked(archive, Some(dest), limits)?;
    let mut total: u64 = 0;
    for (i, name, rel, is_dir) in plan {
        if !wanted(&name) {
            continue;
        }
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
            return Err(too_big(archive, limits));
        }
    }
    Ok(())
}

/// The bytes of the entry `name` of `archive` (`None` when it has no such file), read into memory
/// without writing anything: what reading an FMU's modelDescription.xml needs. The archive is
/// checked as [`extract`] checks it, and the entry may inflate to at most `limits.max_bytes`.
pub fn read_entry(archive: &Path, name: &str, limits: Limits) -> Result<Option<Vec<u8>>, Error> {
    let (mut zip, plan) = checked(archive, None, limits)?;
    let Some((i, _, rel, _)) = plan.into_iter().find(|(_, n, _, d)| !d && n == name) else {
        return Ok(None);
    };
    let e = zip
        .by_index(i)
        .map_err(|e| bad(archive, format!("entry {i} is unreadable: {e}")))?;
    let mut data = Vec::new();
    e.take(limits.max_bytes.saturating_add(1))
        .read_to_end(&mut data)
        .map_err(|err| {
            bad(
                archive,
                format!("cannot inflate \"{}\": {err}", rel.display()),
            )
        })?;
    if data.len() as u64 > limits.max_bytes {
        return Err(too_big(archive, limits));
    }
    Ok(Some(data))
}

fn too_big(archive: &Path, limits: Limits) -> Error {
    bad(
        archive,
        format!(
            "unpacks to more than the limit of {} bytes",
            limits.max_bytes
        ),
    )
}

/// Each entry of an archive: its index, its name, the relative path it may be written to, and
/// whether it is a folder.
type Plan = Vec<(usize, String, PathBuf, bool)>;

/// Open `archive` and check the number of entries and every entry's name and kind (and, when it
/// is to be extracted, that each lands inside `dest`), so that a bad archive writes nothing.
fn checked(
    archive: &Path,
    dest: Option<&Path>,
    limits: Limits,
) -> Result<(zip::ZipArchive<std::fs::File>, Plan), Error> {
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
        if let Some(dest) = dest
            && !dest.join(&rel).starts_with(dest)
        {
            return Err(bad(
                archive,
                format!("entry \"{name}\" would land outside {}", dest.display()),
            ));
        }
        let is_dir = e.is_dir();
        plan.push((i, name, rel, is_dir));
    }
    Ok((zip, plan))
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

    /// A ZIP archive of `entries` (name, bytes) at `path`.
    fn zip_of(path: &Path, entries: &[(&str, &[u8])]) {
        use std::io::Write;
        let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        for (name, data) in entries {
            z.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            z.write_all(data).unwrap();
        }
        z.finish().unwrap();
    }

    const FMU: [(&str, &[u8]); 4] = [
        ("modelDescription.xml", b"<fmiModelDescription/>"),
        ("binaries/linux64/M.so", b"linux"),
        ("binaries/win64/M.dll", b"windows"),
        ("resources/table.csv", b"1,2"),
    ];

    #[test]
    fn only_the_wanted_entries_are_written() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("m.fmu");
        zip_of(&fmu, &FMU);
        let dest = tmp.path().join("x");
        std::fs::create_dir(&dest).unwrap();
        extract_matching(&fmu, &dest, Limits::default(), |n| !n.contains("win64")).unwrap();
        assert!(dest.join("binaries/linux64/M.so").is_file());
        assert!(dest.join("resources/table.csv").is_file());
        assert!(dest.join("modelDescription.xml").is_file());
        assert!(!dest.join("binaries/win64").exists());
    }

    #[test]
    fn an_unwanted_bad_entry_still_refuses_the_archive() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("m.fmu");
        let mut entries = FMU.to_vec();
        entries.push(("binaries/win64/../../../escape", b"x"));
        zip_of(&fmu, &entries);
        let dest = tmp.path().join("x");
        std::fs::create_dir(&dest).unwrap();
        let e =
            extract_matching(&fmu, &dest, Limits::default(), |n| !n.contains("win64")).unwrap_err();
        assert!(e.to_string().contains("climbs out"), "{e}");
        assert_eq!(
            std::fs::read_dir(&dest).unwrap().count(),
            0,
            "nothing written"
        );
        let e = read_entry(&fmu, "modelDescription.xml", Limits::default()).unwrap_err();
        assert!(e.to_string().contains("climbs out"), "{e}");
    }

    #[test]
    fn the_byte_limit_counts_only_what_is_inflated() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("m.fmu");
        zip_of(&fmu, &FMU);
        let dest = tmp.path().join("x");
        std::fs::create_dir(&dest).unwrap();
        // 22 + 5 + 3 bytes wanted; the DLL's 7 would exceed the limit of 30.
        let limits = Limits {
            max_bytes: 30,
            max_entries: 10,
        };
        extract_matching(&fmu, &dest, limits, |n| !n.contains("win64")).unwrap();
        let dest = tmp.path().join("y");
        std::fs::create_dir(&dest).unwrap();
        let e = extract(&fmu, &dest, limits).unwrap_err();
        assert!(
            e.to_string().contains("more than the limit of 30 bytes"),
            "{e}"
        );
    }

    #[test]
    fn one_entry_is_read_into_memory() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = tmp.path().join("m.fmu");
        zip_of(&fmu, &FMU);
        let md = read_entry(&fmu, "modelDescription.xml", Limits::default()).unwrap();
        assert_eq!(md.as_deref(), Some(&b"<fmiModelDescription/>"[..]));
        assert_eq!(
            read_entry(&fmu, "missing.xml", Limits::default()).unwrap(),
            None
        );
        let small = Limits {
            max_bytes: 10,
            max_entries: 10,
        };
        let e = read_entry(&fmu, "modelDescription.xml", small).unwrap_err();
        assert!(
            e.to_string().contains("more than the limit of 10 bytes"),
            "{e}"
        );
        let many = Limits {
            max_bytes: 1 << 20,
            max_entries: 3,
        };
        let e = read_entry(&fmu, "modelDescription.xml", many).unwrap_err();
        assert!(
            e.to_string()
                .contains("4 entries, more than the limit of 3"),
            "{e}"
        );
    }
}
