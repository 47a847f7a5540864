//! The master's archive opener on arbitrary bytes: it may refuse, it must not write outside the
//! extraction folder or crash.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("in.fmu");
    std::fs::write(&file, data).unwrap();
    let dest = dir.path().join("x");
    std::fs::create_dir(&dest).unwrap();
    let limits = cosim::archive::Limits {
        max_bytes: 1 << 20,
        max_entries: 64,
    };
    let _ = cosim::archive::extract(&file, &dest, limits);
    // Nothing but the archive and the extraction folder exists beside it.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(names.len() <= 2, "{names:?}");
});
