//! Observed stick-slip metrics of a trend, simulated or recorded.
//!
//! The metrics look at a window at the end of the trend (by default its second half),
//! where a start-up transient has died out. With ω̄_TD the mean top-drive speed in the
//! window:
//!
//! * the bit is **at rest** when |ω_bit| ≤ r ω̄_TD (r = 5 %, 2 rpm at 40 rpm), and
//!   **slips** when |ω_bit| > s ω̄_TD (s = 50 %);
//! * a **stick phase** is a stretch at rest of at least 0.3 s, extended over any blips
//!   that do not reach a slip (chatter of a stuck bit); shorter rests between slips
//!   are chatter of a moving bit and are ignored. The stick phases seen in the
//!   validation sweep last 0.9 s or more, the chatter rests about 0.1 s;
//! * a **stick event** is the start of a stick phase that follows a slip, a
//!   **release** the end of one that precedes a slip;
//! * the string is **in stick-slip** when the window holds at least two stick events
//!   (one whole cycle with a stick phase) and the last one is less than two periods
//!   from the end of the window (it is still going on).
//!
//! Two estimates of the limit-cycle period; the one reported is the autocorrelation's,
//! because it counts every torque cycle, also those in which the bit barely stops
//! (on the shipped 3-D example the bit rests for 0.1 s in some cycles and 1 s in
//! others: the bit events see every other cycle, 7.09 s, the torque 4.66 s). The
//! events are the cross-check; when the two differ by more than 10 %
//! ([`Metrics::periods_disagree`]) the reports say so:
//!
//! * from bit events: the median interval between stick events, robust to a cycle
//!   now and then that slips through without sticking. Stick events are used rather
//!   than releases because the chatter of a stuck bit delays releases unevenly,
//!   while the arrival at rest follows the slip phase closely;
//! * from the autocorrelation of the surface torque in the window: at lag k, the
//!   correlation coefficient R(k) of the overlapping stretches x_0..x_{N−k} and
//!   x_k..x_N (each with its own mean and energy, so R(k) = 1 exactly at the period
//!   of a periodic signal; dividing a plain sum by N − k overshoots 1 near the peak
//!   and biases it early by up to 1 %). The period is the first local maximum after
//!   R first goes negative that reaches at least half the highest value there,
//!   refined by a parabola through its neighbours. This needs no speed threshold and
//!   also finds the period of oscillations that never stick.
//!
//! Amplitudes are max − min over the window (Δτ_m of paper eq. 39 is max − min). The
//! industry's stick-slip severity is (max ω_bit − min ω_bit) / (2 mean ω_bit).

use crate::output::Trend;
use serde::Serialize;
use thiserror::Error;

/// Relative difference above which the period from bit events and the one from
/// the torque autocorrelation are said to disagree (10 %).
pub const PERIOD_AGREEMENT: f64 = 0.1;

/// Thresholds and window of the observed metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsSettings {
    /// Fraction of the trend, at its end, that is analysed, in (0, 1].
    pub window_fraction: f64,
    /// The bit is at rest when |ω_bit| ≤ this fraction of the mean top-drive speed.
    pub rest_fraction: f64,
    /// The bit slips when |ω_bit| > this fraction of the mean top-drive speed.
    pub slip_fraction: f64,
    /// Floor of the rest threshold \[rad/s\], for trends with the top drive stopped.
    pub min_rest_speed_rad_s: f64,
    /// Shortest rest that counts as a stick phase \[s\]; shorter rests during a slip are
    /// chatter.
    pub min_rest_s: f64,
}

impl Default for MetricsSettings {
    fn default() -> Self {
        Self {
            window_fraction: 0.5,
            rest_fraction: 0.05,
            slip_fraction: 0.5,
            min_rest_speed_rad_s: 0.01,
            min_rest_s: 0.3,
        }
    }
}

/// Why metrics could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MetricsError {
    /// Too few rows in the window.
    #[error(
        "the metrics window from {start_s} s holds {rows} trend rows; at least {min} are needed"
    )]
    TooShort {
        /// Start of the window \[s\].
        start_s: f64,
        /// Rows in it.
        rows: usize,
        /// Rows needed.
        min: usize,
    },
    /// A column of the trend has another length than `time_s`.
    #[error("trend column {column} has {len} rows, time_s has {expected}")]
    ColumnLength {
        /// Column name.
        column: &'static str,
        /// Its length.
        len: usize,
        /// Length of `time_s`.
        expected: usize,
    },
    /// A setting outside its range.
    #[error("metrics setting {name} = {value}: must lie in {allowed}")]
    BadSetting {
        /// Setting name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

/// Observed metrics of one trend.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Start of the analysed window \[s\].
    pub window_start_s: f64,
    /// End of the analysed window \[s\].
    pub window_end_s: f64,
    /// Mean top-drive speed in the window \[rad/s\].
    pub mean_top_drive_speed_rad_s: f64,
    /// |ω_bit| at or below this is "at rest" \[rad/s\].
    pub rest_speed_rad_s: f64,
    /// Whether the string is in stick-slip (module docs).
    pub stick_slip: bool,
    /// Times the bit came to rest after a slip \[s\].
    pub stick_times_s: Vec<f64>,
    /// Times the bit last left rest before a slip \[s\].
    pub release_times_s: Vec<f64>,
    /// Period from the stick events, the median interval between them \[s\]; `None`
    /// with fewer than two.
    pub period_events_s: Option<f64>,
    /// Longest minus shortest interval between stick events \[s\]: near 0 for a clean
    /// limit cycle, about one period when the bit now and then slips through a cycle
    /// without sticking.
    pub period_events_spread_s: Option<f64>,
    /// Period from the autocorrelation of surface torque \[s\]; `None` if no peak.
    pub period_autocorrelation_s: Option<f64>,
    /// The period reported: from the torque autocorrelation (every cycle counts),
    /// else from bit events while in stick-slip.
    pub period_s: Option<f64>,
    /// In stick-slip, the two estimates differ by more than [`PERIOD_AGREEMENT`]:
    /// usually cycles in which the bit barely stops (shorter than the shortest stick
    /// phase), which the bit events do not count.
    pub periods_disagree: bool,
    /// Largest motor torque in the window \[N m\].
    pub motor_torque_max_nm: f64,
    /// Smallest motor torque in the window \[N m\].
    pub motor_torque_min_nm: f64,
    /// Motor torque max − min \[N m\].
    pub motor_torque_amplitude_nm: f64,
    /// Largest surface (string) torque in the window \[N m\].
    pub surface_torque_max_nm: f64,
    /// Smallest surface torque in the window \[N m\].
    pub surface_torque_min_nm: f64,
    /// Surface torque max − min \[N m\].
    pub surface_torque_amplitude_nm: f64,
    /// Peak bit speed in the direction of rotation (the sign of the mean top-drive
    /// speed; the same figures for a string turned backwards) \[rad/s\].
    pub bit_speed_max_rad_s: f64,
    /// Lowest bit speed in the direction of rotation (negative: the bit turns
    /// against it) \[rad/s\].
    pub bit_speed_min_rad_s: f64,
    /// Mean bit speed in the direction of rotation \[rad/s\].
    pub bit_speed_mean_rad_s: f64,
    /// Fraction of the window with the bit at rest.
    pub stuck_fraction: f64,
    /// Stick-slip severity (max − min)/(2 mean) of bit speed; `None` while the bit is
    /// not turning (its mean speed no more than `rest_speed_rad_s`).
    pub severity: Option<f64>,
}

/// Min and max of a slice.
fn extremes(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Median of a sorted slice; `None` if empty.
pub fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(sorted[n / 2]),
        _ => Some(0.5 * (sorted[n / 2 - 1] + sorted[n / 2])),
    }
}

/// Speed and time thresholds of the bit events, resolved for one trend.
struct Thresholds {
    rest_rad_s: f64,
    slip_rad_s: f64,
    min_rest_s: f64,
}

/// A stick phase: from the bit's arrival at rest to its last departure.
struct StickPhase {
    start_s: f64,
    end_s: f64,
    after_slip: bool,
}

/// Stick and release times of a bit-speed series (module docs): the start of each
/// stick phase that follows a slip, and the end of each one that precedes a slip.
fn bit_events(t: &[f64], w: &[f64], th: &Thresholds) -> (Vec<f64>, Vec<f64>) {
    let mut phases: Vec<StickPhase> = vec![];
    // Whether the bit slipped since the last stick phase ended.
    let mut slipped = false;
    let mut run_start: Option<usize> = None;
    for i in 0..=t.len() {
        let at_rest = i < t.len() && w[i].abs() <= th.rest_rad_s;
        if at_rest {
            run_start.get_or_insert(i);
            continue;
        }
        if let Some(a) = run_start.take() {
            let (start_s, end_s) = (t[a], t[i - 1]);
            match phases.last_mut() {
                // No slip since the last stick phase: a blip, the same phase goes on.
                Some(last) if !slipped => last.end_s = end_s,
                // Long enough to be a stick phase.
                _ if end_s - start_s >= th.min_rest_s => {
                    phases.push(StickPhase {
                        start_s,
                        end_s,
                        after_slip: slipped,
                    });
                    slipped = false;
                }
                // A short rest inside a slip: chatter, ignored.
                _ => {}
            }
        }
        if i < t.len() && w[i].abs() > th.slip_rad_s {
            slipped = true;
        }
    }
    let sticks = phases
        .iter()
        .filter(|p| p.after_slip)
        .map(|p| p.start_s)
        .collect();
    let mut releases: Vec<f64> = phases
        .windows(2)
        .filter(|w| w[1].after_slip)
        .map(|w| w[0].end_s)
        .collect();
    if let Some(last) = phases.last().filter(|_| slipped) {
        releases.push(last.end_s);
    }
    (sticks, releases)
}

/// Period \[in samples\] from the autocorrelation of `x` (module docs).
fn autocorrelation_period(x: &[f64]) -> Option<f64> {
    let r = autocorrelation(x);
    let max_lag = r.len().checked_sub(1)?;
    let first_negative = r.iter().position(|&v| v < 0.0)?;
    let top = r[first_negative..]
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if top <= 0.0 {
        return None;
    }
    let k = (first_negative.max(1)..max_lag)
        .find(|&k| r[k] >= r[k - 1] && r[k] > r[k + 1] && r[k] >= 0.5 * top)?;
    let (a, b, c) = (r[k - 1], r[k], r[k + 1]);
    let curvature = a - 2.0 * b + c;
    let shift = if curvature < 0.0 {
        0.5 * (a - c) / curvature
    } else {
        0.0
    };
    Some(k as f64 + shift)
}

/// The correlation coefficients R(k), k = 0..=n/2, of the overlapping stretches
/// x_0..x_{n−k} and x_k..x_n of `x` (module docs), in O(n log n): the lagged sums
/// Σ x_i x_{i+k} for all k at once by FFT (zero-padded, so that no lag wraps around),
/// each stretch's mean and energy from prefix sums. `x` is centred on its mean
/// first, which leaves every R(k) as it is and keeps the sums well conditioned.
pub fn autocorrelation(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![1.0; n];
    }
    let max_lag = n / 2;
    let centre = x.iter().sum::<f64>() / n as f64;
    let len = (n + max_lag + 1).next_power_of_two();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let forward = planner.plan_fft_forward(len);
    let inverse = planner.plan_fft_inverse(len);
    let mut buffer = forward.make_input_vec();
    for (b, v) in buffer.iter_mut().zip(x) {
        *b = v - centre;
    }
    let mut spectrum = forward.make_output_vec();
    forward
        .process(&mut buffer, &mut spectrum)
        .expect("buffers of the planned length");
    for c in &mut spectrum {
        *c = realfft::num_complex::Complex::new(c.norm_sqr(), 0.0);
    }
    let mut lagged = inverse.make_output_vec();
    inverse
        .process(&mut spectrum, &mut lagged)
        .expect("buffers of the planned length");
    // Prefix sums of x and x² give each overlap's means and energies in O(1).
    let mut sum = vec![0.0; n + 1];
    let mut sq = vec![0.0; n + 1];
    for (i, v) in x.iter().enumerate() {
        let v = v - centre;
        sum[i + 1] = sum[i] + v;
        sq[i + 1] = sq[i] + v * v;
    }
    (0..=max_lag)
        .map(|k| {
            let m = (n - k) as f64;
            let (sa, sb) = (sum[n - k], sum[n] - sum[k]);
            let (qa, qb) = (sq[n - k] - sa * sa / m, sq[n] - sq[k] - sb * sb / m);
            // The inverse transform is unnormalised: divide by its length.
            let cross = lagged[k] / len as f64 - sa * sb / m;
            if qa > 0.0 && qb > 0.0 {
                (cross / (qa * qb).sqrt()).clamp(-1.0, 1.0)
            } else {
                0.0
            }
        })
        .collect()
}

impl Metrics {
    /// Metrics of `trend` with the default settings.
    pub fn new(trend: &Trend) -> Result<Self, MetricsError> {
        Self::with_settings(trend, &MetricsSettings::default())
    }

    /// Metrics of `trend` with `settings`. The trend is taken as evenly sampled. A
    /// trend without surface torque (an empty column, as a recording may have) uses
    /// the motor torque for the autocorrelation.
    pub fn with_settings(trend: &Trend, settings: &MetricsSettings) -> Result<Self, MetricsError> {
        let s = settings;
        if !(s.window_fraction > 0.0 && s.window_fraction <= 1.0) {
            return Err(MetricsError::BadSetting {
                name: "window_fraction",
                value: s.window_fraction,
                allowed: "(0, 1]",
            });
        }
        if !(s.rest_fraction >= 0.0 && s.rest_fraction < s.slip_fraction) {
            return Err(MetricsError::BadSetting {
                name: "rest_fraction",
                value: s.rest_fraction,
                allowed: "[0, slip_fraction)",
            });
        }
        let n_all = trend.time_s.len();
        let columns: [(&'static str, &Vec<f64>); 3] = [
            ("top_drive_speed_rad_s", &trend.top_drive_speed_rad_s),
            ("motor_torque_nm", &trend.motor_torque_nm),
            ("bit_speed_rad_s", &trend.bit_speed_rad_s),
        ];
        for (column, v) in columns {
            if v.len() != n_all {
                return Err(MetricsError::ColumnLength {
                    column,
                    len: v.len(),
                    expected: n_all,
                });
            }
        }
        let surface = if trend.surface_torque_nm.is_empty() {
            &trend.motor_torque_nm
        } else if trend.surface_torque_nm.len() == n_all {
            &trend.surface_torque_nm
        } else {
            return Err(MetricsError::ColumnLength {
                column: "surface_torque_nm",
                len: trend.surface_torque_nm.len(),
                expected: n_all,
            });
        };
        let (t_first, t_last) = match (trend.time_s.first(), trend.time_s.last()) {
            (Some(&a), Some(&b)) => (a, b),
            _ => {
                return Err(MetricsError::TooShort {
                    start_s: 0.0,
                    rows: 0,
                    min: 8,
                });
            }
        };
        let start_s = t_last - s.window_fraction * (t_last - t_first);
        let i0 = trend.time_s.partition_point(|&t| t < start_s);
        let rows = n_all - i0;
        if rows < 8 {
            return Err(MetricsError::TooShort {
                start_s,
                rows,
                min: 8,
            });
        }
        let t = &trend.time_s[i0..];
        let w_bit = &trend.bit_speed_rad_s[i0..];
        let motor = &trend.motor_torque_nm[i0..];
        let surface = &surface[i0..];
        let dt = (t[rows - 1] - t[0]) / (rows - 1) as f64;

        let mean_td = mean(&trend.top_drive_speed_rad_s[i0..]);
        let rest = (s.rest_fraction * mean_td.abs()).max(s.min_rest_speed_rad_s);
        let slip = (s.slip_fraction * mean_td.abs()).max(rest);
        let thresholds = Thresholds {
            rest_rad_s: rest,
            slip_rad_s: slip,
            min_rest_s: s.min_rest_s,
        };
        let (stick_times_s, release_times_s) = bit_events(t, w_bit, &thresholds);
        let mut intervals: Vec<f64> = stick_times_s.windows(2).map(|w| w[1] - w[0]).collect();
        intervals.sort_by(f64::total_cmp);
        let period_events_s = median(&intervals);
        let period_events_spread_s = intervals.first().zip(intervals.last()).map(|(a, b)| b - a);
        let stick_slip = match (period_events_s, stick_times_s.last()) {
            (Some(p), Some(&last)) => t[rows - 1] - last < 2.0 * p,
            _ => false,
        };
        let period_autocorrelation_s = autocorrelation_period(surface).map(|k| k * dt);
        // The torque cycles count every cycle, also those in which the bit barely
        // stops; the bit events are the cross-check (module docs).
        let period_s = period_autocorrelation_s.or(period_events_s.filter(|_| stick_slip));
        let periods_disagree = match (period_events_s, period_autocorrelation_s) {
            (Some(e), Some(a)) if stick_slip => (e / a - 1.0).abs() > PERIOD_AGREEMENT,
            _ => false,
        };

        let (motor_min, motor_max) = extremes(motor);
        let (surface_min, surface_max) = extremes(surface);
        // Bit speeds in the direction of rotation, so that a string turned backwards
        // (a negative setpoint) has the same peak, mean and severity as forwards.
        let sign = if mean_td < 0.0 { -1.0 } else { 1.0 };
        let (bit_min, bit_max) = w_bit
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &w| {
                (lo.min(sign * w), hi.max(sign * w))
            });
        let bit_mean = sign * mean(w_bit);
        let stuck = w_bit.iter().filter(|w| w.abs() <= rest).count();
        Ok(Self {
            window_start_s: t[0],
            window_end_s: t[rows - 1],
            mean_top_drive_speed_rad_s: mean_td,
            rest_speed_rad_s: rest,
            stick_slip,
            stick_times_s,
            release_times_s,
            period_events_s,
            period_events_spread_s,
            period_autocorrelation_s,
            period_s,
            periods_disagree,
            motor_torque_max_nm: motor_max,
            motor_torque_min_nm: motor_min,
            motor_torque_amplitude_nm: motor_max - motor_min,
            surface_torque_max_nm: surface_max,
            surface_torque_min_nm: surface_min,
            surface_torque_amplitude_nm: surface_max - surface_min,
            bit_speed_max_rad_s: bit_max,
            bit_speed_min_rad_s: bit_min,
            bit_speed_mean_rad_s: bit_mean,
            stuck_fraction: stuck as f64 / rows as f64,
            // Undefined while the bit has not broken free (its mean speed at rest level).
            severity: (bit_mean > rest).then(|| (bit_max - bit_min) / (2.0 * bit_mean)),
        })
    }
}
