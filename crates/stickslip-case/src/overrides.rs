//! `--set KEY=VALUE`: change any key of a case without editing the file.
//!
//! The value is read as a TOML value (`0.5`, `true`, `"text"`, `[[0, 0], [10, 60]]`);
//! a bare word such as `characteristic` is taken as a string. The override is made on
//! the parsed document before it is checked against the case format, so a key that
//! does not exist is reported as unknown exactly as it would be in the file.

use crate::error::CaseError;
use crate::key::{KeyPath, Segment};
use std::borrow::Cow;
use std::str::FromStr;
use toml::Spanned;
use toml::de::{DeArray, DeTable, DeValue};

/// One `KEY=VALUE` override.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The argument as given, for messages.
    pub arg: String,
    /// Where to put the value.
    pub key: KeyPath,
    /// The value's text.
    pub value: String,
}

impl FromStr for Override {
    type Err = CaseError;

    fn from_str(arg: &str) -> Result<Self, CaseError> {
        let bad = |reason: String| CaseError::BadOverride {
            arg: arg.to_string(),
            reason,
        };
        let (key, value) = arg.split_once('=').ok_or_else(|| {
            bad("expected KEY=VALUE, e.g. friction.dynamic_ratio=0.5".to_string())
        })?;
        let key = KeyPath::parse(key).map_err(bad)?;
        let value = value.trim();
        if value.is_empty() {
            return Err(bad("no value after `=`".into()));
        }
        Ok(Self {
            arg: arg.to_string(),
            key,
            value: value.to_string(),
        })
    }
}

impl Override {
    /// The value as a TOML value; a bare word is a string.
    fn parse_value(&self) -> Result<Spanned<DeValue<'_>>, CaseError> {
        match DeValue::parse(&self.value) {
            Ok(v) => Ok(v),
            Err(_) if is_bare_word(&self.value) => Ok(Spanned::new(
                0..0,
                DeValue::String(Cow::Borrowed(self.value.as_str())),
            )),
            Err(e) => Err(CaseError::BadOverride {
                arg: self.arg.clone(),
                reason: format!(
                    "the value is not a TOML value (a number, true/false, a \"string\" or an \
                     [array]): {}",
                    e.message().trim()
                ),
            }),
        }
    }

    /// Put the value into `root`, creating tables on the way where needed.
    pub(crate) fn apply<'i>(&'i self, root: &mut DeTable<'i>) -> Result<(), CaseError> {
        let value = self.parse_value()?;
        set_in_table(root, self.key.segments(), value, &KeyPath::default()).map_err(|reason| {
            CaseError::BadOverride {
                arg: self.arg.clone(),
                reason,
            }
        })
    }
}

fn is_bare_word(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_alphabetic())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

fn set_in_table<'i>(
    table: &mut DeTable<'i>,
    path: &[Segment],
    value: Spanned<DeValue<'i>>,
    done: &KeyPath,
) -> Result<(), String> {
    let Some(Segment::Key(key)) = path.first() else {
        return Err(format!("{done} is a table; give a key name, not an index"));
    };
    let here = done.join(Segment::Key(key.clone()));
    if path.len() == 1 {
        table.insert(Spanned::new(0..0, Cow::Owned(key.to_string())), value);
        return Ok(());
    }
    if table.get(key.as_ref()).is_none() {
        if let Segment::Index(i) = path[1] {
            return Err(format!(
                "{here} is not in the case, so it has no element [{i}]"
            ));
        }
        table.insert(
            Spanned::new(0..0, Cow::Owned(key.to_string())),
            Spanned::new(0..0, DeValue::Table(DeTable::new())),
        );
    }
    match table.get_mut(key.as_ref()) {
        Some(v) => set_in_value(v.get_mut(), &path[1..], value, &here),
        None => Err(format!("{here} could not be created")),
    }
}

fn set_in_value<'i>(
    target: &mut DeValue<'i>,
    path: &[Segment],
    value: Spanned<DeValue<'i>>,
    done: &KeyPath,
) -> Result<(), String> {
    match (&path[0], target) {
        (Segment::Key(_), DeValue::Table(t)) => set_in_table(t, path, value, done),
        (Segment::Index(i), DeValue::Array(a)) => set_in_array(a, *i, path, value, done),
        (Segment::Key(_), other) => Err(format!(
            "{done} is {}, not a table, so it has no keys",
            article(other.type_str())
        )),
        (Segment::Index(_), other) => Err(format!(
            "{done} is {}, not an array, so it has no elements",
            article(other.type_str())
        )),
    }
}

fn set_in_array<'i>(
    array: &mut DeArray<'i>,
    i: usize,
    path: &[Segment],
    value: Spanned<DeValue<'i>>,
    done: &KeyPath,
) -> Result<(), String> {
    let n = array.len();
    let here = done.join(Segment::Index(i));
    match array.get_mut(i) {
        Some(slot) if path.len() == 1 => {
            *slot = value;
            Ok(())
        }
        Some(slot) => set_in_value(slot.get_mut(), &path[1..], value, &here),
        None if i == n && path.len() == 1 => {
            array.push(value);
            Ok(())
        }
        None => Err(format!(
            "{done} has {n} element{} ({}); [{i}] is not one of them",
            if n == 1 { "" } else { "s" },
            match n {
                0 => "none".to_string(),
                1 => "[0]".to_string(),
                _ => format!("[0] to [{}]", n - 1),
            }
        )),
    }
}

fn article(type_name: &str) -> String {
    let an = type_name.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {type_name}", if an { "an" } else { "a" })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn applied(doc: &str, args: &[&str]) -> Result<String, String> {
        let overrides: Vec<Override> = args
            .iter()
            .map(|a| a.parse::<Override>())
            .collect::<Result<_, _>>()
            .map_err(|e| e.to_string())?;
        let mut root = DeTable::parse(doc).map_err(|e| e.to_string())?.into_inner();
        for o in &overrides {
            o.apply(&mut root).map_err(|e| e.to_string())?;
        }
        let de = toml::de::Deserializer::from(Spanned::new(0..0, root));
        let table: toml::Table = serde::Deserialize::deserialize(de).map_err(|e| e.to_string())?;
        Ok(toml::to_string(&table)
            .map_err(|e| e.to_string())?
            .trim()
            .to_string())
    }

    #[test]
    fn sets_numbers_words_arrays_and_nested_keys() {
        let doc = "[a]\nx = 1\n[[s]]\ny = 2\n[[s]]\ny = 3\n";
        let out = applied(
            doc,
            &[
                "a.x=0.5",
                "a.w=characteristic",
                "s[1].y=[1, 2]",
                "b.c.d=true",
            ],
        )
        .unwrap();
        assert!(out.contains("x = 0.5"), "{out}");
        assert!(out.contains("w = \"characteristic\""), "{out}");
        assert!(out.contains("y = [1, 2]"), "{out}");
        assert!(out.contains("[b.c]\nd = true"), "{out}");
    }

    #[test]
    fn explains_what_is_wrong() {
        let doc = "[a]\nx = 1\n[[s]]\ny = 2\n";
        let err = |args: &[&str]| applied(doc, args).unwrap_err();
        assert!(err(&["a.x"]).contains("expected KEY=VALUE"));
        assert!(err(&["a.x="]).contains("no value"));
        assert!(err(&["s[3].y=1"]).contains("s has 1 element ([0])"));
        assert!(err(&["a.x.z=1"]).contains("a.x is an integer, not a table"));
        assert!(err(&["a.x=[1,"]).contains("not a TOML value"));
    }
}
