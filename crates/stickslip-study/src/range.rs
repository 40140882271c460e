//! The one parser of value ranges on the command line and in studies:
//! `START:STOP:N` (N evenly spaced numbers from START to STOP, both included) and the
//! values of a sweep key (a range or a comma-separated list of numbers or words).

/// Most values of one range or one varied key.
pub const MAX_VALUES: usize = 10_000;

/// `START:STOP:N` as its N numbers; `spec` must hold exactly two colons. N is a whole
/// number from 1 to [`MAX_VALUES`], and START ≠ STOP unless N = 1.
pub fn parse_range(spec: &str) -> Result<Vec<f64>, String> {
    let spec = spec.trim();
    let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
    let [a, b, n] = parts[..] else {
        return Err(format!(
            "`{spec}`: a range is START:STOP:N, three parts, e.g. 0.2:0.8:13"
        ));
    };
    let number = |s: &str, what: &str| {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or(format!("`{s}`: {what} must be a number"))
    };
    let (a, b) = (number(a, "START")?, number(b, "STOP")?);
    let n: usize = n
        .parse()
        .ok()
        .filter(|&n| (1..=MAX_VALUES).contains(&n))
        .ok_or(format!(
            "`{n}`: N must be a whole number from 1 to {MAX_VALUES}"
        ))?;
    if n > 1 && a == b {
        return Err(format!(
            "`{spec}`: START = STOP gives the same value {n} times; give one value, or a \
             range with STOP ≠ START"
        ));
    }
    Ok(stickslip_fit::linspace(a, b, n))
}

/// The values of a varied key as TOML text: a range `START:STOP:N` (its numbers
/// written by [`number_text`]) or a comma-separated list (`0.5,0.7`, `pi,soft-speed`).
/// Refused: an empty value, more than [`MAX_VALUES`], a value given twice.
pub fn parse_values(spec: &str) -> Result<Vec<String>, String> {
    let spec = spec.trim();
    let values: Vec<String> = if spec.contains(':') {
        parse_range(spec)?.into_iter().map(number_text).collect()
    } else {
        spec.split(',').map(|v| v.trim().to_string()).collect()
    };
    check_values(spec, &values)?;
    Ok(values)
}

/// The checks of [`parse_values`] on values given one by one; `spec` names them.
pub(crate) fn check_values(spec: &str, values: &[String]) -> Result<(), String> {
    if values.is_empty() || values.iter().any(String::is_empty) {
        return Err(format!("`{spec}`: an empty value"));
    }
    if values.len() > MAX_VALUES {
        return Err(format!(
            "{} values; at most {MAX_VALUES} per key",
            values.len()
        ));
    }
    if let Some(v) = values
        .iter()
        .enumerate()
        .find_map(|(i, v)| values[..i].contains(v).then_some(v))
    {
        return Err(format!(
            "`{spec}`: the value {v} is given twice; each run would be done twice"
        ));
    }
    Ok(())
}

/// A number as short as it is exact to 10 decimals: 0.30000000000000004 → 0.3.
pub fn number_text(v: f64) -> String {
    let s = format!("{v:.10}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_lists() {
        assert_eq!(
            parse_values("0.5:1.0:6").unwrap(),
            ["0.5", "0.6", "0.7", "0.8", "0.9", "1"]
        );
        assert_eq!(
            parse_values("upwind, characteristic").unwrap(),
            ["upwind", "characteristic"]
        );
        assert_eq!(parse_range(" 2:4:3 ").unwrap(), [2.0, 3.0, 4.0]);
        assert_eq!(parse_range("-1:1:1").unwrap(), [-1.0]);
        for bad in [
            "1:2",
            "1:2:0",
            "1:2:x",
            "a:2:3",
            "1:1:3",
            "1:2:10001",
            "1:2:3:4",
        ] {
            assert!(parse_range(bad).is_err(), "{bad}");
        }
        assert!(parse_values("1,,2").is_err());
        assert!(parse_values("1,2,1").unwrap_err().contains("given twice"));
        assert_eq!(number_text(0.1 + 0.2), "0.3");
        assert_eq!(number_text(-0.0), "0");
        assert_eq!(number_text(-1e-12), "0");
    }
}
