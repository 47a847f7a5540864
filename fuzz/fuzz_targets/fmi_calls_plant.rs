//! Random FMI call sequences into HauvPlant through its C ABI.
#![no_main]
include!("fmi_calls.rs");

fuzz_fmu!(hauv_plant::HauvPlant, hauv_plant::Var);
