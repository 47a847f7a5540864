//! Random FMI call sequences into HauvController through its C ABI.
#![no_main]
include!("fmi_calls.rs");

static GUID: std::sync::OnceLock<std::ffi::CString> = std::sync::OnceLock::new();

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let g = GUID.get_or_init(|| {
        std::ffi::CString::new(fmi2::guid::<hauv_controller::HauvController>().unwrap()).unwrap()
    });
    drive(data, g);
});
