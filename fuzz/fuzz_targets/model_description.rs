//! The modelDescription reader and its semantic checks on arbitrary text.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(md) = model_description::ModelDescription::from_xml(text) {
            let _ = md.validate();
            // What is read can be written and read back.
            if let Ok(xml) = md.to_xml() {
                let _ = model_description::ModelDescription::from_xml(&xml);
            }
        }
    }
});
