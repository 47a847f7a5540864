//! Random FMI call sequences into HauvController through its C ABI.
#![no_main]
include!("fmi_calls.rs");

fuzz_fmu!(hauv_controller::HauvController, hauv_controller::Var);
