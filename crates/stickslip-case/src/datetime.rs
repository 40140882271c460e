//! Date-times of rig logs: `YYYY-MM-DD hh:mm:ss(.fff)` and ISO 8601
//! (`2024-03-01T12:00:00.250Z`, `2024-03-01T13:00:00+01:00`), a date alone
//! (`2024-03-01`, for a DATE column) and a clock time alone (`12:00:00.25`, for a
//! TIME column beside it). A log's time index is turned into seconds since its first
//! row; a date-time without an offset is taken as it stands (the rig's clock), one
//! with an offset is taken to UTC.
//!
//! A small parser of our own rather than a dependency: the forms above are all a log
//! needs, and the day count is the proleptic Gregorian one of Howard Hinnant's
//! `days_from_civil`.

/// Seconds since 1970-01-01 00:00:00 of `text`, a date and a time of day separated by
/// `T` or blanks, with an optional `Z` or `±hh:mm` / `±hhmm` offset; `None` if it is
/// not one.
pub fn parse_date_time(text: &str) -> Option<f64> {
    parse_date_time_parts(text).map(|(day, clock)| day + clock)
}

/// [`parse_date_time`] as its two parts: the seconds from 1970-01-01 to the date's
/// midnight (a whole number) and the seconds since then (the offset taken off).
/// Their sum, some 1.7e9 s, holds its fraction only to about 2e-7 s; a log's times
/// are the differences of each part from the first row's, exact to the digits given.
pub fn parse_date_time_parts(text: &str) -> Option<(f64, f64)> {
    let text = text.trim();
    let split = text.find(['T', 't', ' '])?;
    let (date, time) = (&text[..split], text[split + 1..].trim_start());
    Some((parse_date(date)?, parse_clock_with_offset(time)?))
}

/// Seconds since 1970-01-01 of the date `YYYY-MM-DD` or `YYYY/MM/DD`.
pub fn parse_date(text: &str) -> Option<f64> {
    let text = text.trim();
    let sep = if text.contains('-') { '-' } else { '/' };
    let mut parts = text.split(sep);
    let (y, m, d) = (parts.next()?, parts.next()?, parts.next()?);
    if parts.next().is_some() || y.len() != 4 || m.len() != 2 || d.len() != 2 {
        return None;
    }
    let (y, m, d): (i64, u32, u32) = (digits(y)?, digits(m)?, digits(d)?);
    if !(1..=12).contains(&m) || d < 1 || d > days_in_month(y, m) {
        return None;
    }
    Some(days_from_civil(y, m, d) as f64 * 86_400.0)
}

/// Seconds since midnight of the clock time `hh:mm`, `hh:mm:ss` or `hh:mm:ss.fff`
/// (hours 0-23, minutes and seconds 0-59; a leap second 60 is allowed).
pub fn parse_clock(text: &str) -> Option<f64> {
    let text = text.trim();
    let mut parts = text.split(':');
    let (h, m) = (parts.next()?, parts.next()?);
    let s = parts.next();
    if parts.next().is_some() || h.is_empty() || h.len() > 2 || m.len() != 2 {
        return None;
    }
    let (h, m): (u32, u32) = (digits(h)?, digits(m)?);
    let s = match s {
        None => 0.0,
        Some(s) => {
            let (whole, frac) = s.split_once(['.', ',']).unwrap_or((s, ""));
            if whole.len() != 2 || !frac.chars().all(|c| c.is_ascii_digit()) {
                return None;
            }
            let whole: u32 = digits(whole)?;
            if whole > 60 {
                return None;
            }
            let frac = if frac.is_empty() {
                0.0
            } else {
                format!("0.{frac}").parse::<f64>().ok()?
            };
            f64::from(whole) + frac
        }
    };
    if h > 23 || m > 59 {
        return None;
    }
    Some(f64::from(h * 3600 + m * 60) + s)
}

/// Seconds since midnight of a WITS numeric clock time `hhmmss` or `hhmmss.fff`
/// (`143015` is 14:30:15, `93000` is 09:30:00): up to six digits before the point.
pub fn parse_hhmmss(text: &str) -> Option<f64> {
    let text = text.trim();
    let (whole, frac) = text.split_once('.').unwrap_or((text, ""));
    if whole.is_empty() || whole.len() > 6 || !frac.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    let n: u32 = digits(whole)?;
    let (h, m, sec) = (n / 10_000, n / 100 % 100, n % 100);
    if h > 23 || m > 59 || sec > 60 {
        return None;
    }
    let frac = if frac.is_empty() {
        0.0
    } else {
        format!("0.{frac}").parse::<f64>().ok()?
    };
    Some(f64::from(h * 3600 + m * 60 + sec) + frac)
}

/// Seconds since 1970-01-01 of a WITS numeric date `yymmdd` (`241231` is
/// 2024-12-31; years 70-99 are 1970-1999, 00-69 are 2000-2069).
pub fn parse_yymmdd(text: &str) -> Option<f64> {
    let text = text.trim();
    let text = text.strip_suffix(".0").unwrap_or(text);
    if text.is_empty() || text.len() > 6 {
        return None;
    }
    let n: u32 = digits(text)?;
    let (yy, m, d) = (i64::from(n / 10_000), n / 100 % 100, n % 100);
    let y = if yy >= 70 { 1900 + yy } else { 2000 + yy };
    if !(1..=12).contains(&m) || d < 1 || d > days_in_month(y, m) {
        return None;
    }
    Some(days_from_civil(y, m, d) as f64 * 86_400.0)
}

/// A clock time with an optional `Z` or `±hh:mm` / `±hhmm` offset, as seconds since
/// midnight UTC (the offset subtracted).
fn parse_clock_with_offset(text: &str) -> Option<f64> {
    if let Some(clock) = text.strip_suffix(['Z', 'z']) {
        return parse_clock(clock);
    }
    // An offset starts at the last sign after the hours (a clock has no sign).
    match text.rfind(['+', '-']) {
        Some(i) if i > 0 => {
            let sign = if text.as_bytes()[i] == b'+' {
                1.0
            } else {
                -1.0
            };
            let offset = &text[i + 1..];
            let (oh, om) = match offset.split_once(':') {
                Some((h, m)) => (h, m),
                None if offset.len() == 4 => offset.split_at(2),
                None if offset.len() == 2 => (offset, "00"),
                None => return None,
            };
            if oh.len() != 2 || om.len() != 2 {
                return None;
            }
            let (oh, om): (u32, u32) = (digits(oh)?, digits(om)?);
            if oh > 23 || om > 59 {
                return None;
            }
            Some(parse_clock(&text[..i])? - sign * f64::from(oh * 3600 + om * 60))
        }
        _ => parse_clock(text),
    }
}

fn digits<T: std::str::FromStr>(s: &str) -> Option<T> {
    if s.is_empty() || !s.chars().all(|c| c.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

fn days_in_month(y: i64, m: u32) -> u32 {
    match m {
        2 if is_leap(y) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Days from 1970-01-01 to the civil date `y-m-d` (proleptic Gregorian; H. Hinnant,
/// "chrono-Compatible Low-Level Date Algorithms").
fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let m = i64::from(m);
    let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(d) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wits_numeric_clock_and_date() {
        assert_eq!(
            parse_hhmmss("143015"),
            Some(14.0 * 3600.0 + 30.0 * 60.0 + 15.0)
        );
        assert_eq!(parse_hhmmss("93000"), Some(9.5 * 3600.0));
        assert_eq!(parse_hhmmss("0"), Some(0.0));
        assert_eq!(parse_hhmmss("235959.25"), Some(86_399.25));
        for bad in ["246000", "126100", "1200000", "12:00:00", "", "-1", "1.2.3"] {
            assert_eq!(parse_hhmmss(bad), None, "{bad}");
        }
        assert_eq!(parse_yymmdd("241231"), parse_date("2024-12-31"));
        assert_eq!(parse_yymmdd("991231"), parse_date("1999-12-31"));
        assert_eq!(parse_yymmdd("240229"), parse_date("2024-02-29"));
        for bad in ["230229", "241301", "240100", "20241231"] {
            assert_eq!(parse_yymmdd(bad), None, "{bad}");
        }
    }

    #[test]
    fn dates_count_days_from_1970() {
        assert_eq!(parse_date("1970-01-01"), Some(0.0));
        assert_eq!(parse_date("1970-01-02"), Some(86_400.0));
        // 2000-03-01 is day 11 017 (2000 is a leap year: Feb 29 counts).
        assert_eq!(parse_date("2000-03-01"), Some(11_017.0 * 86_400.0));
        assert_eq!(parse_date("2000/02/29"), Some(11_016.0 * 86_400.0));
        // 2024-03-01T00:00:00Z is the Unix time 1 709 251 200.
        assert_eq!(parse_date("2024-03-01"), Some(1_709_251_200.0));
        assert_eq!(parse_date("1969-12-31"), Some(-86_400.0));
        for bad in [
            "2023-02-29",
            "2024-13-01",
            "2024-04-31",
            "24-03-01",
            "2024-3-1",
            "01/03/2024",
            "2024-03-01-02",
            "",
        ] {
            assert_eq!(parse_date(bad), None, "{bad}");
        }
    }

    #[test]
    fn clock_times_count_seconds_from_midnight() {
        assert_eq!(parse_clock("00:00:00"), Some(0.0));
        assert_eq!(parse_clock("12:30"), Some(45_000.0));
        assert_eq!(parse_clock("23:59:59.5"), Some(86_399.5));
        assert_eq!(parse_clock("7:05:03,25"), Some(25_503.25));
        for bad in [
            "24:00:00", "12:60:00", "12:00:61", "12", "1:2:3", "12:00:0a", "",
        ] {
            assert_eq!(parse_clock(bad), None, "{bad}");
        }
    }

    #[test]
    fn date_times_with_and_without_offsets() {
        let t0 = 1_709_251_200.0;
        assert_eq!(parse_date_time("2024-03-01 00:00:00"), Some(t0));
        assert_eq!(
            parse_date_time("2024-03-01T12:00:00.250"),
            Some(t0 + 43_200.25)
        );
        assert_eq!(
            parse_date_time("2024-03-01T12:00:00.250Z"),
            Some(t0 + 43_200.25)
        );
        assert_eq!(
            parse_date_time("2024-03-01T13:00:00+01:00"),
            Some(t0 + 43_200.0)
        );
        assert_eq!(
            parse_date_time("2024-03-01T07:00:00-0500"),
            Some(t0 + 43_200.0)
        );
        assert_eq!(parse_date_time("2024-03-01   06:00"), Some(t0 + 21_600.0));
        for bad in ["2024-03-01", "12:00:00", "2024-03-01T25:00", "1.5", "TIME"] {
            assert_eq!(parse_date_time(bad), None, "{bad}");
        }
    }
}
