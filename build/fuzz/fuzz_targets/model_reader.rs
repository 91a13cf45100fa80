//! The model reader (wetmodes-model JSON: parsing, duplicate keys, format checks, validation)
//! on arbitrary bytes: it must answer Ok or a ModelError, never panic, hang or overflow.
#![no_main]

use libfuzzer_sys::fuzz_target;
use wetmodes::model::Model;

fuzz_target!(|data: &[u8]| {
    // The CLI and the FMU read the file as UTF-8 text first; other bytes are refused there.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(model) = Model::from_json(text, "fuzz input") {
        // A model that reads back must write and read again to the same model.
        let again = Model::from_json(&model.to_json(), "written again").expect("round trip");
        assert_eq!(again, model);
    }
});
