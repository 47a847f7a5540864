//! `test-fmus OUT_DIR [--win64]`: build the C test FMUs into OUT_DIR, and with `--win64` also the
//! win64 Counter (with its second DLL) into OUT_DIR/win64 (see the library's documentation).

fn main() {
    let Some(out) = std::env::args_os().nth(1) else {
        eprintln!("usage: test-fmus OUT_DIR [--win64]");
        std::process::exit(2);
    };
    let out = std::path::PathBuf::from(out);
    let win64 = std::env::args().nth(2).as_deref() == Some("--win64");
    let built = test_fmus::build(&out).and_then(|mut paths| {
        if win64 {
            paths.push(test_fmus::build_win64_counter(&out.join("win64"))?);
        }
        Ok(paths)
    });
    match built {
        Ok(paths) => {
            for p in paths {
                println!("{}", p.display());
            }
        }
        Err(e) => {
            eprintln!("test-fmus: {e}");
            std::process::exit(1);
        }
    }
}
