//! Field-unit keys of case files: `od_in`, `length_ft`, `mud_density_ppg`, ... are
//! converted here, at the edge, to the SI key the model reads (`od_m`, `length_m`,
//! `mud_density_kg_m3`), so that nothing past the loader sees a field unit. The
//! conversion is made on the parsed document before it is checked against the case
//! format, keeping the line of the key the user wrote; a `--set` of a field-unit key
//! is converted the same way. Giving a value in both spellings is an error naming
//! both keys and their lines.

use crate::error::CaseError;
use crate::key::{KeyPath, Segment};
use crate::overrides::Override;
use crate::source::SourceText;
use std::borrow::Cow;
use stickslip::units::{
    FOOT_M, FOOT_POUND_NM, INCH_M, KILO, POUND_FORCE_N, POUND_PER_CUBIC_FOOT_KG_M3,
    POUND_PER_FOOT_KG_M, PPG_KG_M3, PSI_PA,
};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// A key in a field unit and the SI key it stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldKey {
    /// The table it may stand in, by its key path without indices (`string`,
    /// `friction.interval`).
    pub table: &'static str,
    /// The field-unit key.
    pub key: &'static str,
    /// The SI key.
    pub si: &'static str,
    /// The factor to SI: value in SI = value × factor.
    pub factor: f64,
    /// The field unit, for messages and docs.
    pub unit: &'static str,
}

const fn fk(
    table: &'static str,
    key: &'static str,
    si: &'static str,
    factor: f64,
    unit: &'static str,
) -> FieldKey {
    FieldKey {
        table,
        key,
        si,
        factor,
        unit,
    }
}

/// Every field-unit key (docs/case-format.md, "Field units").
pub const FIELD_KEYS: &[FieldKey] = &[
    fk("well", "bit_depth_ft", "bit_depth_m", FOOT_M, "ft"),
    fk(
        "well",
        "mud_density_ppg",
        "mud_density_kg_m3",
        PPG_KG_M3,
        "lb/US gal",
    ),
    fk("string", "length_ft", "length_m", FOOT_M, "ft"),
    fk("string", "od_in", "od_m", INCH_M, "in"),
    fk("string", "id_in", "id_m", INCH_M, "in"),
    fk("string", "outer_radius_in", "outer_radius_m", INCH_M, "in"),
    fk(
        "string",
        "density_lb_per_ft3",
        "density_kg_m3",
        POUND_PER_CUBIC_FOOT_KG_M3,
        "lb/ft³",
    ),
    fk(
        "string",
        "linear_mass_lb_per_ft",
        "linear_mass_kg_per_m",
        POUND_PER_FOOT_KG_M,
        "lb/ft",
    ),
    fk("string", "area_in2", "area_m2", INCH_M * INCH_M, "in²"),
    fk(
        "string",
        "polar_moment_in4",
        "polar_moment_m4",
        INCH_M * INCH_M * INCH_M * INCH_M,
        "in⁴",
    ),
    fk(
        "string",
        "shear_modulus_psi",
        "shear_modulus_pa",
        PSI_PA,
        "psi",
    ),
    fk("friction.interval", "from_md_ft", "from_md_m", FOOT_M, "ft"),
    fk("friction.interval", "to_md_ft", "to_md_m", FOOT_M, "ft"),
    fk("bit", "radius_in", "radius_m", INCH_M, "in"),
    fk(
        "bit",
        "weight_on_bit_lbf",
        "weight_on_bit_n",
        POUND_FORCE_N,
        "lbf",
    ),
    fk(
        "bit",
        "weight_on_bit_klbf",
        "weight_on_bit_n",
        KILO * POUND_FORCE_N,
        "klbf",
    ),
    fk(
        "string",
        "youngs_modulus_psi",
        "youngs_modulus_pa",
        PSI_PA,
        "psi",
    ),
    fk(
        "hoist",
        "block_speed_ft_per_h",
        "block_speed_m_per_h",
        FOOT_M,
        "ft/h",
    ),
    fk(
        "hoist",
        "hook_load_klbf",
        "hook_load_n",
        KILO * POUND_FORCE_N,
        "klbf",
    ),
    fk(
        "top_drive",
        "max_torque_ft_lbf",
        "max_torque_nm",
        FOOT_POUND_NM,
        "ft-lbf",
    ),
];

/// The field-unit key `key` of a table at `table` (a key path), if it is one.
fn field_key(table: &KeyPath, key: &str) -> Option<&'static FieldKey> {
    let context: Vec<&str> = table
        .segments()
        .iter()
        .filter_map(|s| match s {
            Segment::Key(k) => Some(k.as_ref()),
            Segment::Index(_) => None,
        })
        .collect();
    let context = context.join(".");
    FIELD_KEYS
        .iter()
        .find(|f| f.table == context && f.key == key)
}

/// One field-unit key of the file, to be converted.
#[derive(Debug)]
pub(crate) struct Conversion {
    table: KeyPath,
    field: &'static FieldKey,
    /// The SI value as TOML text.
    text: String,
}

/// A field-unit value as a number in SI, or what is wrong with it.
fn convert(field: &FieldKey, value: &DeValue<'_>) -> Result<f64, String> {
    let v = match value {
        DeValue::Float(f) => f.as_str().parse::<f64>().ok(),
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .ok()
            .map(|i| i as f64),
        other => {
            return Err(format!(
                "invalid type: {}, expected a number (in {})",
                other.type_str(),
                field.unit
            ));
        }
    };
    match v {
        // To 15 significant digits: the product of a decimal value and an exact
        // factor is a decimal too (6 in is 0.1524 m), which the binary product misses by
        // its last bit (0.15239999999999998) and every message and summary.json shows.
        Some(v) if v.is_finite() => Ok(format!("{:.14e}", v * field.factor)
            .parse()
            .unwrap_or(v * field.factor)),
        Some(v) => Err(format!("{v} is not a finite number (in {})", field.unit)),
        None => Err(format!("expected a number (in {})", field.unit)),
    }
}

/// Find every field-unit key of the document: an error for one given with its SI
/// key (or another field-unit key of the same SI key) or not a finite number.
pub(crate) fn scan(source: &SourceText, root: &DeTable<'_>) -> Result<Vec<Conversion>, CaseError> {
    let mut out = Vec::new();
    scan_table(source, &KeyPath::default(), root, &mut out)?;
    Ok(out)
}

fn line_of(source: &SourceText, offset: usize) -> usize {
    match source.location(offset) {
        crate::Location::File { line, .. } => line.unwrap_or(0),
        crate::Location::Override { .. } => 0,
    }
}

fn scan_table(
    source: &SourceText,
    path: &KeyPath,
    table: &DeTable<'_>,
    out: &mut Vec<Conversion>,
) -> Result<(), CaseError> {
    for (k, v) in table.iter() {
        let here = path.join(Segment::Key(k.get_ref().to_string().into()));
        match v.get_ref() {
            DeValue::Table(t) => scan_table(source, &here, t, out)?,
            DeValue::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    if let DeValue::Table(t) = e.get_ref() {
                        scan_table(source, &here.join(Segment::Index(i)), t, out)?;
                    }
                }
            }
            _ => {}
        }
        let Some(field) = field_key(path, k.get_ref()) else {
            continue;
        };
        // The same quantity under another spelling, before this key in the table.
        let twin = table.iter().find(|(k2, _)| {
            k2.get_ref() != k.get_ref()
                && (k2.get_ref() == field.si
                    || field_key(path, k2.get_ref()).is_some_and(|f| f.si == field.si))
        });
        if let Some((k2, _)) = twin {
            let (a, b) = if k2.span().start < k.span().start {
                (k2, k)
            } else {
                (k, k2)
            };
            return Err(CaseError::Schema {
                at: Box::new(source.location(b.span().start).with_column(None)),
                key: path
                    .join(Segment::Key(b.get_ref().to_string().into()))
                    .to_string(),
                message: format!(
                    "`{}` (line {}) and `{}` (line {}) both give {}; keep one",
                    a.get_ref(),
                    line_of(source, a.span().start),
                    b.get_ref(),
                    line_of(source, b.span().start),
                    path.join(Segment::Key(field.si.into())),
                ),
            });
        }
        let si = convert(field, v.get_ref()).map_err(|message| CaseError::Schema {
            at: Box::new(source.location(v.span().start)),
            key: here.to_string(),
            message,
        })?;
        out.push(Conversion {
            table: path.clone(),
            field,
            text: format!("{si:?}"),
        });
    }
    Ok(())
}

/// Replace each field-unit key of `root` by its SI key, with the converted value
/// parsed from the conversion's text; the key's and the value's spans are kept, so
/// that messages about the SI key point at the line the user wrote.
pub(crate) fn apply<'i>(root: &mut DeTable<'i>, conversions: &'i [Conversion]) {
    for c in conversions {
        let Some(table) = table_at(root, c.table.segments()) else {
            continue;
        };
        let Some((key, value)) = table.remove_entry(c.field.key) else {
            continue;
        };
        let Ok(number) = DeValue::parse(&c.text) else {
            continue;
        };
        table.insert(
            Spanned::new(key.span(), Cow::Borrowed(c.field.si)),
            Spanned::new(value.span(), number.into_inner()),
        );
    }
}

fn table_at<'a, 'i>(table: &'a mut DeTable<'i>, path: &[Segment]) -> Option<&'a mut DeTable<'i>> {
    let Some((first, rest)) = path.split_first() else {
        return Some(table);
    };
    let Segment::Key(k) = first else {
        return None;
    };
    let mut value = table.get_mut(k.as_ref())?.get_mut();
    let mut rest = rest;
    while let Some(Segment::Index(i)) = rest.first() {
        value = match value {
            DeValue::Array(a) => a.get_mut(*i)?.get_mut(),
            _ => return None,
        };
        rest = &rest[1..];
    }
    match value {
        DeValue::Table(t) => table_at(t, rest),
        _ => None,
    }
}

/// The overrides with each field-unit key made its SI key and the value converted
/// (`--set string[1].length_ft=700` sets `string[1].length_m` to 213.36).
pub(crate) fn overrides(overrides: &[Override]) -> Result<Vec<Override>, CaseError> {
    overrides
        .iter()
        .map(|o| {
            let segments = o.key.segments();
            let (Some(Segment::Key(last)), parent) = (segments.last(), o.key.parent()) else {
                return Ok(o.clone());
            };
            let Some(field) = field_key(&parent, last.as_ref()) else {
                return Ok(o.clone());
            };
            let bad = |reason: String| CaseError::BadOverride {
                arg: o.arg.clone(),
                reason: format!("{}: {reason}", o.key),
            };
            let value = DeValue::parse(&o.value)
                .map_err(|_| bad(format!("expected a number (in {})", field.unit)))?;
            let si = convert(field, value.get_ref()).map_err(bad)?;
            Ok(Override {
                arg: o.arg.clone(),
                key: parent.join(Segment::Key(field.si.into())),
                value: format!("{si:?}"),
            })
        })
        .collect()
}
