//! Random FMI call sequences into HauvPlant through its C ABI.
#![no_main]
include!("fmi_calls.rs");

static GUID: std::sync::OnceLock<std::ffi::CString> = std::sync::OnceLock::new();
static REALS: std::sync::OnceLock<Vec<u32>> = std::sync::OnceLock::new();

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let g = GUID.get_or_init(|| {
        std::ffi::CString::new(fmi2::guid::<hauv_plant::HauvPlant>().unwrap()).unwrap()
    });
    let reals = REALS.get_or_init(real_vrs::<hauv_plant::Var>);
    drive(data, g, reals);
});
