//! `test-fmus OUT_DIR`: build the C test FMUs into OUT_DIR (see the library's documentation).

fn main() {
    let Some(out) = std::env::args_os().nth(1) else {
        eprintln!("usage: test-fmus OUT_DIR");
        std::process::exit(2);
    };
    match test_fmus::build(std::path::Path::new(&out)) {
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
