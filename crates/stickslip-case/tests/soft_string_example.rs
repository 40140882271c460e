//! `examples/well-3d-soft-string.toml` is the library's sample of the soft-string
//! normal force (issue #6), key for key.

use std::path::Path;
use stickslip::samples;

#[test]
fn soft_string_example_is_the_library_sample() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/well-3d-soft-string.toml");
    let loaded = stickslip_case::load(&path, &[]).unwrap();
    assert_eq!(loaded.spec, samples::well_3d_soft_string());
}
