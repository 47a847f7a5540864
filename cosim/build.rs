//! Compiles the variadic logger shim (stable Rust cannot define a C variadic function).
fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .compile("cosim_logger");
}
