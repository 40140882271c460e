//! Any bytes given to the case parser (TOML, schema, validation) end in a case or in
//! an error that names the file (or, for a `survey_file` it cannot read, that file);
//! nothing panics.

#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use stickslip_case::CaseError;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data).into_owned();
    if let Err(e) = stickslip_case::load_str(Path::new("case.toml"), text, &[]) {
        let message = e.to_string();
        let file = match &e {
            CaseError::Read { path, .. } => path.display().to_string(),
            _ => "case.toml".to_string(),
        };
        assert!(message.starts_with(&file), "{message}");
    }
});
