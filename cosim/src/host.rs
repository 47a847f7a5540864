//! Libraries an FMU expects its host process to have loaded: the `--preload` libraries of the
//! command line and of a system file (`preload = [...]`), and libpython for FMUs written in
//! Python (PythonFMU's Linux binaries do not link libpython: they expect a Python host).
//!
//! Every such library is loaded with RTLD_GLOBAL, so that the FMU binaries loaded after it see
//! its symbols, and kept for the life of the process. On Windows a preloaded DLL is loaded and
//! kept, and nothing else is done (a DLL names the DLLs it needs).

use crate::Error;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The preloaded libraries, by the name they were asked for, kept loaded until the process ends.
static LOADED: Mutex<Vec<(PathBuf, libloading::Library)>> = Mutex::new(Vec::new());
/// Folders where a project's `.venv/bin/python` is looked for besides the current directory:
/// the folders of the system files read (and, in turn, their parents).
static ROOTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Remember a system file's folder, whose workspace (it or a parent holding `.venv`) names the
/// Python interpreter whose libpython an FMU written in Python is given.
pub fn add_search_root(dir: &Path) {
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let mut roots = ROOTS.lock().unwrap_or_else(|e| e.into_inner());
    if !roots.contains(&dir) {
        roots.push(dir);
    }
}

/// Load `lib` (a path, or a bare name the dynamic loader looks for) with RTLD_GLOBAL and keep it.
/// Loading the same name twice does nothing. A library that cannot be loaded is an error that
/// names it.
pub fn preload(lib: &Path) -> Result<(), Error> {
    let mut loaded = LOADED.lock().unwrap_or_else(|e| e.into_inner());
    if loaded.iter().any(|(p, _)| p == lib) {
        return Ok(());
    }
    // SAFETY: loading a library runs its initialisers; the user (or the system file) named it.
    let l = unsafe { open_global(lib) }
        .map_err(|e| Error::System(format!("cannot preload the library {}: {e}", lib.display())))?;
    loaded.push((lib.to_path_buf(), l));
    Ok(())
}

/// # Safety
/// Loading a library runs its initialisers.
unsafe fn open_global(lib: &Path) -> Result<libloading::Library, libloading::Error> {
    #[cfg(unix)]
    {
        use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
        // SAFETY: the caller's contract.
        unsafe { Library::open(Some(lib), RTLD_NOW | RTLD_GLOBAL) }.map(Into::into)
    }
    #[cfg(not(unix))]
    {
        // SAFETY: the caller's contract.
        unsafe { libloading::Library::new(lib) }
    }
}

/// Whether a loader's message says the binary needs Python's C API from its host: an undefined
/// symbol with a `Py` or `_Py` prefix.
pub fn wants_python(message: &str) -> bool {
    message
        .split("undefined symbol: ")
        .skip(1)
        .any(|s| s.starts_with("_Py") || s.starts_with("Py"))
}

/// The Python interpreters to ask for their libpython, in order: the project's
/// `.venv/bin/python` in the current directory, in a system file's folder or one of its parents,
/// then `python3` on PATH.
fn interpreters() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::env::current_dir().into_iter().collect();
    for r in ROOTS.lock().unwrap_or_else(|e| e.into_inner()).iter() {
        dirs.extend(r.ancestors().map(Path::to_path_buf));
    }
    let mut out: Vec<PathBuf> = Vec::new();
    for d in dirs {
        let p = d.join(".venv").join("bin").join("python");
        if p.is_file() && !out.contains(&p) {
            out.push(p);
        }
    }
    out.push(PathBuf::from("python3"));
    out
}

/// Asks an interpreter where its shared library is: LIBDIR joined with LDLIBRARY or INSTSONAME
/// (also under MULTIARCH, as Debian installs it), each that exists, then INSTSONAME alone for the
/// loader to find.
const ASK: &str = "import os, sysconfig as s; g = s.get_config_var; \
    d, m = g('LIBDIR') or '', g('MULTIARCH') or ''; \
    n = [x for x in (g('LDLIBRARY'), g('INSTSONAME')) if x and '.so' in x]; \
    p = [os.path.join(d, y, x) for x in n for y in ('', m) if os.path.isfile(os.path.join(d, y, x))]; \
    print('\\n'.join(p + [x for x in n[-1:] if x == g('INSTSONAME')]))";

/// The outcome of giving the process a libpython, kept from the first FMU that asked.
static PYTHON: Mutex<Option<Result<String, String>>> = Mutex::new(None);

/// Load the libpython of the first interpreter that names one that loads (the project's `.venv`,
/// then `python3`), once per process. Returns a line for the log (the library and the interpreter
/// it came from), or why none could be loaded.
pub fn preload_python() -> Result<String, String> {
    let mut done = PYTHON.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(r) = done.as_ref() {
        return r.clone();
    }
    let r = find_and_load_python();
    *done = Some(r.clone());
    r
}

fn find_and_load_python() -> Result<String, String> {
    let mut tried = Vec::new();
    for py in interpreters() {
        let out = match std::process::Command::new(&py).args(["-c", ASK]).output() {
            Ok(o) if o.status.success() => o,
            Ok(o) => {
                let err = String::from_utf8_lossy(&o.stderr);
                tried.push(format!("{} failed: {}", py.display(), err.trim()));
                continue;
            }
            Err(e) => {
                tried.push(format!("{} does not run: {e}", py.display()));
                continue;
            }
        };
        for lib in String::from_utf8_lossy(&out.stdout).lines() {
            let lib = Path::new(lib.trim());
            match preload(lib) {
                Ok(()) => {
                    return Ok(format!(
                        "loaded {} (the shared library of {}) for an FMU that expects a Python host",
                        lib.display(),
                        py.display()
                    ));
                }
                Err(e) => tried.push(e.to_string()),
            }
        }
        tried.push(format!("{}: no shared libpython", py.display()));
    }
    Err(format!(
        "no libpython could be loaded ({}); give one with --preload",
        tried.join("; ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn python_symbols_are_told_from_others() {
        assert!(wants_python(
            "PDController.so: undefined symbol: _Py_NoneStruct"
        ));
        assert!(wants_python("x.so: undefined symbol: PyLong_FromLong"));
        assert!(!wants_python("x.so: undefined symbol: fmax"));
        assert!(!wants_python("x.so: cannot open shared object file"));
    }

    #[test]
    fn a_missing_library_is_an_error_that_names_it() {
        let e = preload(Path::new("/nonexistent/libnothing.so")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/libnothing.so"), "{e}");
    }
}
