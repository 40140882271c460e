//! Key paths into a case file: `friction.dynamic_ratio`, `string[1].id_m`,
//! `well.survey[3]`. The same notation names keys in `--set`, in error messages and
//! in the model's own errors.
//!
//! The path type is the model library's own ([`stickslip::key::Path`]), so that a
//! [`stickslip::ModelError`] names its key in the same type that `--set` and the
//! case file's spans use.

pub use stickslip::key::{Path as KeyPath, Segment};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints_paths() {
        for text in [
            "friction.dynamic_ratio",
            "string[1].id_m",
            "well.survey[3][0]",
        ] {
            assert_eq!(KeyPath::parse(text).unwrap().to_string(), text);
        }
        assert!(KeyPath::parse("").is_err());
        assert!(KeyPath::parse("a..b").is_err());
        assert!(KeyPath::parse("a[x]").is_err());
        assert!(KeyPath::parse("a[1").is_err());
        assert!(KeyPath::parse("a[1]b").is_err());
    }

    #[test]
    fn prefix_test() {
        let a = KeyPath::parse("string[1].id_m").unwrap();
        assert!(a.starts_with(&KeyPath::parse("string[1]").unwrap()));
        assert!(!a.starts_with(&KeyPath::parse("string[0]").unwrap()));
        assert_eq!(a.parent().to_string(), "string[1]");
    }
}
