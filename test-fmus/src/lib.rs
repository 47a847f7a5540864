//! FMUs that behave like the exports of other tools, for the master's tests.
//!
//! The HAUV FMUs and the export layer's test FMU are built with this project's export layer, which
//! keeps every rule; a master must also cope with FMUs that do what other exporters do. Each FMU
//! here is one kind of `c/fmu.c` (see its header comment) with a hand-written `modelDescription.xml`:
//!
//! | FMU | stands in for |
//! |---|---|
//! | `Counter` | a model that ends its own simulation (fmi2Discard + fmi2Terminated) |
//! | `Alloc` | exports that need the host's memory callbacks, call libm without linking it, read the tolerance, and step 1/30 s |
//! | `Feedthrough` | direct feedthrough of Real, Integer, Boolean and String; limits and an enumeration it does not check |
//!
//! and Model Exchange only, from `c/me.c`:
//!
//! | FMU | stands in for |
//! |---|---|
//! | `BouncingBall` | a state event (a root of an event indicator) that changes the states |
//! | `Timer` | a time event announced by the event iteration |
//! | `Stiff` | a stiff linear system (eigenvalues -1 and -1e5) with directional derivatives |
//!
//! and FMI 3.0 Co-Simulation, from `c/fmu3.c` (its own declarations of the FMI 3.0 types, in
//! `c/fmi3types.h`), every common and Co-Simulation function exported, the ones they do not
//! support failing with a logged reason:
//!
//! | FMU | stands in for |
//! |---|---|
//! | `Ender3` | a model that ends its own simulation (fmi3OK with terminateSimulation, lastSuccessfulTime = end_time) |
//! | `Feedthrough3` | direct feedthrough of Float64 (times a gain), Int32, Boolean and String |
//! | `EarlyReturn3` | early return from fmi3DoStep at internal events every 0.25 s, when the host allows it |
//!
//! [`build`] compiles them with the system's C compiler (`cc`, or `$CC`) and packs each into
//! `<id>.fmu`; the `test-fmus` binary does the same from the command line.

#![forbid(unsafe_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The source every Co-Simulation FMU is compiled from.
const SOURCE: &str = include_str!("../c/fmu.c");

/// The source every Model Exchange FMU is compiled from.
const ME_SOURCE: &str = include_str!("../c/me.c");

/// The FMI 2.0 types both sources include (`#include "fmi2types.h"`, beside them).
const TYPES: &str = include_str!("../c/fmi2types.h");

/// The source every FMI 3.0 FMU is compiled from.
const FMI3_SOURCE: &str = include_str!("../c/fmu3.c");

/// The FMI 3.0 types and signatures it includes (`#include "fmi3types.h"`, beside it).
const FMI3_TYPES: &str = include_str!("../c/fmi3types.h");

/// The second DLL of the win64 Counter (see [`build_win64_counter`]).
const HELPER: &str = include_str!("../c/counterhelper.c");

/// (model identifier, compile-time kind, modelDescription.xml) of every FMU.
pub const FMUS: [(&str, &str, &str); 3] = [
    ("Counter", "KIND_COUNTER", include_str!("../c/Counter.xml")),
    ("Alloc", "KIND_ALLOC", include_str!("../c/Alloc.xml")),
    (
        "Feedthrough",
        "KIND_FEEDTHROUGH",
        include_str!("../c/Feedthrough.xml"),
    ),
];

/// (model identifier, compile-time kind, modelDescription.xml) of every Model Exchange FMU.
pub const ME_FMUS: [(&str, &str, &str); 3] = [
    (
        "BouncingBall",
        "KIND_BOUNCING",
        include_str!("../c/BouncingBall.xml"),
    ),
    ("Timer", "KIND_TIMER", include_str!("../c/Timer.xml")),
    ("Stiff", "KIND_STIFF", include_str!("../c/Stiff.xml")),
];

/// (model identifier, compile-time kind, modelDescription.xml) of every FMI 3.0 FMU.
pub const FMI3_FMUS: [(&str, &str, &str); 3] = [
    ("Ender3", "KIND_END3", include_str!("../c/Ender3.xml")),
    (
        "Feedthrough3",
        "KIND_FEEDTHROUGH3",
        include_str!("../c/Feedthrough3.xml"),
    ),
    (
        "EarlyReturn3",
        "KIND_EARLY3",
        include_str!("../c/EarlyReturn3.xml"),
    ),
];

/// The binaries folder of an FMI 2.0 FMU for Linux on x86-64.
const FMI2_PLATFORM: &str = "linux64";

/// The same for FMI 3.0, which names platforms by tuple.
const FMI3_PLATFORM: &str = "x86_64-linux";

/// Build every FMU into `out` (created if needed); returns the `.fmu` paths in the order of
/// [`FMUS`], [`ME_FMUS`], then [`FMI3_FMUS`]. Errors say which step failed, with the compiler's
/// output.
pub fn build(out: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let write = |name: &str, text: &str| -> Result<PathBuf, String> {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(path)
    };
    write("fmi2types.h", TYPES)?;
    write("fmi3types.h", FMI3_TYPES)?;
    let src = write("test-fmus-source.c", SOURCE)?;
    let me_src = write("test-fmus-me-source.c", ME_SOURCE)?;
    let fmi3_src = write("test-fmus-fmi3-source.c", FMI3_SOURCE)?;
    let fmi2 = FMUS
        .iter()
        .map(|f| (&src, f))
        .chain(ME_FMUS.iter().map(|f| (&me_src, f)));
    fmi2.map(|(src, (id, kind, xml))| build_one(out, src, id, kind, xml, FMI2_PLATFORM))
        .chain(
            FMI3_FMUS
                .iter()
                .map(|(id, kind, xml)| build_one(out, &fmi3_src, id, kind, xml, FMI3_PLATFORM)),
        )
        .collect()
}

/// Build `Counter.fmu` for win64 into `out` with MinGW-w64: `binaries/win64/Counter.dll` and,
/// beside it, `counterhelper.dll`, which Counter.dll imports (as exporters ship runtime DLLs).
pub fn build_win64_counter(out: &Path) -> Result<PathBuf, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let gcc = "x86_64-w64-mingw32-gcc";
    let run = |args: &[&str]| -> Result<(), String> {
        let o = Command::new(gcc)
            .current_dir(out)
            .args(args)
            .output()
            .map_err(|e| format!("cannot run {gcc}: {e}"))?;
        if o.status.success() {
            Ok(())
        } else {
            Err(format!(
                "{gcc} {}: {}",
                args.join(" "),
                String::from_utf8_lossy(&o.stderr)
            ))
        }
    };
    let write = |name: &str, text: &str| {
        std::fs::write(out.join(name), text)
            .map_err(|e| format!("cannot write {}: {e}", out.join(name).display()))
    };
    write("counterhelper.c", HELPER)?;
    write("fmi2types.h", TYPES)?;
    write("test-fmus-source.c", SOURCE)?;
    run(&[
        "-shared",
        "-O2",
        "-o",
        "counterhelper.dll",
        "counterhelper.c",
    ])?;
    run(&[
        "-shared",
        "-O2",
        "-DKIND_COUNTER",
        "-DWITH_HELPER",
        "-o",
        "Counter.dll",
        "test-fmus-source.c",
        "counterhelper.dll",
    ])?;
    let read =
        |name: &str| std::fs::read(out.join(name)).map_err(|e| format!("cannot read {name}: {e}"));
    let xml = FMUS[0].2;
    pack(
        &out.join("Counter.fmu"),
        &[
            ("modelDescription.xml", xml.as_bytes().to_vec()),
            ("binaries/win64/Counter.dll", read("Counter.dll")?),
            (
                "binaries/win64/counterhelper.dll",
                read("counterhelper.dll")?,
            ),
        ],
    )
}

/// Zip `files` (name, bytes) into `path`.
fn pack(path: &Path, files: &[(&str, Vec<u8>)]) -> Result<PathBuf, String> {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let zerr = |e: zip::result::ZipError| format!("cannot write {}: {e}", path.display());
    for (name, data) in files {
        zip.start_file(*name, opts).map_err(zerr)?;
        zip.write_all(data)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    zip.finish().map_err(zerr)?;
    Ok(path.to_path_buf())
}

/// Compile `src` as kind `kind` and pack it with `xml` into `out/<id>.fmu`, the binary in
/// `binaries/<platform>/`.
fn build_one(
    out: &Path,
    src: &Path,
    id: &str,
    kind: &str,
    xml: &str,
    platform: &str,
) -> Result<PathBuf, String> {
    let so = out.join(format!("{id}.so"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    // -fno-builtin keeps fmax a call into libm; no -lm, on purpose (see c/fmu.c).
    let output = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O2", "-fno-builtin", "-Wall"])
        .arg(format!("-D{kind}"))
        .arg(src)
        .arg("-o")
        .arg(&so)
        .output()
        .map_err(|e| format!("cannot run the C compiler \"{cc}\": {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "{cc} failed to build {id}:\n{}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let binary = std::fs::read(&so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let path = pack(
        &out.join(format!("{id}.fmu")),
        &[
            ("modelDescription.xml", xml.as_bytes().to_vec()),
            (&format!("binaries/{platform}/{id}.so"), binary),
        ],
    )?;
    std::fs::remove_file(&so).map_err(|e| format!("cannot remove {}: {e}", so.display()))?;
    Ok(path)
}
