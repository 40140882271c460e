//! The one CSV line reader of stickslip: cells split at the commas outside double
//! quotes, a quoted cell's quotes doubled inside it (`"a ""b"", c"`). Used for the
//! survey and record files and the sweep tables (`stickslip-study`).

/// One cell of a line as written: quotes and blanks kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field<'a> {
    /// Byte offset of the cell in its line.
    pub offset: usize,
    /// The cell's text as written.
    pub raw: &'a str,
}

/// The cells of `line`, split at the commas outside double quotes. A line always has
/// at least one cell (an empty line: one empty cell).
pub fn fields(line: &str) -> Vec<Field<'_>> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut quoted = false;
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => {
                out.push(Field {
                    offset: start,
                    raw: &line[start..i],
                });
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(Field {
        offset: start,
        raw: &line[start..],
    });
    out
}

/// The cells of `line` as written (see [`fields`]).
pub fn split(line: &str) -> Vec<&str> {
    fields(line).into_iter().map(|f| f.raw).collect()
}

/// A cell's value: blanks around it removed, and if it is in double quotes, the
/// quotes removed and doubled quotes inside made single.
pub fn unquote(raw: &str) -> String {
    let t = raw.trim();
    match t
        .strip_prefix('"')
        .and_then(|s| s.strip_suffix('"'))
        .filter(|_| t.len() >= 2)
    {
        Some(inner) => inner.replace("\"\"", "\"").trim().to_string(),
        None => t.to_string(),
    }
}

/// A cell for free text: in double quotes, quotes inside doubled, line breaks made
/// blanks (a row is one line). [`unquote`] gives the text back.
pub fn quote(text: &str) -> String {
    format!(
        "\"{}\"",
        text.replace('"', "\"\"").replace(['\n', '\r'], " ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_outside_quotes_and_unquotes() {
        let line = r#"1, "a, ""b""",,x"#;
        let f = fields(line);
        assert_eq!(
            f.iter().map(|f| f.raw).collect::<Vec<_>>(),
            ["1", r#" "a, ""b""""#, "", "x"]
        );
        assert_eq!(
            f.iter().map(|f| f.offset).collect::<Vec<_>>(),
            [0, 2, 14, 15]
        );
        assert_eq!(unquote(f[1].raw), r#"a, "b""#);
        assert_eq!(unquote(" 7 "), "7");
        assert_eq!(unquote("\""), "\"");
        assert_eq!(split(""), [""]);
        let text = "boom, it \"failed\"\nthen";
        assert_eq!(quote(text), "\"boom, it \"\"failed\"\" then\"");
        assert_eq!(unquote(&quote(text)), "boom, it \"failed\" then");
    }
}
