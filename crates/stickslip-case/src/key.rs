//! Key paths into a case file: `friction.dynamic_ratio`, `string[1].id_m`,
//! `well.survey[3]`. The same notation names keys in `--set`, in error messages and
//! in the model's own errors.

use std::fmt;

/// One step of a key path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Segment {
    /// A key of a table.
    Key(String),
    /// An element of an array (0-based).
    Index(usize),
}

/// A dotted key path with optional `[i]` indexes, e.g. `string[1].id_m`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct KeyPath(pub Vec<Segment>);

impl KeyPath {
    /// Parse `a.b[2].c`. Keys are bare TOML keys (letters, digits, `_`, `-`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut segments = Vec::new();
        let mut rest = text.trim();
        if rest.is_empty() {
            return Err("the key is empty".into());
        }
        loop {
            let end = rest.find(['.', '[']).unwrap_or(rest.len());
            let key = &rest[..end];
            let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
            if key.is_empty() || !key.chars().all(bare) {
                return Err(format!(
                    "`{key}` is not a key name (letters, digits, `_` and `-`)"
                ));
            }
            segments.push(Segment::Key(key.to_string()));
            rest = &rest[end..];
            while let Some(inner) = rest.strip_prefix('[') {
                let close = inner
                    .find(']')
                    .ok_or_else(|| "a `[` without its `]`".to_string())?;
                let index = inner[..close].trim().parse::<usize>().map_err(|_| {
                    format!(
                        "`[{}]` is not an index (a whole number from 0)",
                        &inner[..close]
                    )
                })?;
                segments.push(Segment::Index(index));
                rest = &inner[close + 1..];
            }
            if rest.is_empty() {
                return Ok(Self(segments));
            }
            rest = rest
                .strip_prefix('.')
                .ok_or_else(|| format!("unexpected `{rest}` after `]`"))?;
        }
    }

    /// True when `self` is `other` or lies inside it.
    pub fn starts_with(&self, other: &KeyPath) -> bool {
        self.0.len() >= other.0.len() && self.0[..other.0.len()] == other.0[..]
    }

    /// The path without its last segment (the empty path stays empty).
    pub fn parent(&self) -> KeyPath {
        let n = self.0.len().saturating_sub(1);
        KeyPath(self.0[..n].to_vec())
    }

    /// A longer path.
    pub fn join(&self, segment: Segment) -> KeyPath {
        let mut v = self.0.clone();
        v.push(segment);
        KeyPath(v)
    }

    /// True for the document root.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("(top level)");
        }
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Segment::Key(k) if i == 0 => write!(f, "{k}")?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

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
