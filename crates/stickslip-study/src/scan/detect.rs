//! Finding the rotational start-ups from rest in a rig log, and telling the ones a
//! fit can use (bit off bottom, no axial motion, a steady setpoint held long enough)
//! from the others, each with its reason. One pass over the log, O(n).
//!
//! **Rest and rise.** The top-drive speed's dropouts (rows the log lost, by the rule
//! of [`stickslip_fit::Dropout`]) read their neighbours' median, and the speed is
//! smoothed by a centred moving average ([`DetectSettings::smoothing_s`], so that the
//! log's noise does not make rest flicker). The top drive is at rest where the smoothed speed is at most
//! [`DetectSettings::rest_rpm`] in magnitude. A *rise* is the first row above it
//! after a stretch at rest; the rotation runs until the smoothed speed is at rest
//! again (or the log ends). Every rise is a candidate.
//!
//! **Steady setpoint.** The setpoint is the median of the smoothed speed from the
//! rise over [`DetectSettings::max_ramp_s`] + [`DetectSettings::max_record_s`] (or
//! to the stop). The speed must come within the band (the larger of
//! [`DetectSettings::band_fraction`] of the setpoint and
//! [`DetectSettings::band_floor_rpm`]) within `max_ramp_s` of the rise, and then
//! stay in it for at least [`DetectSettings::min_hold_s`].
//!
//! **The record** cut for a fit starts [`DetectSettings::lead_s`] before the rise
//! (never before the rest began) and ends where the speed leaves the band, or
//! [`DetectSettings::max_record_s`] after its start, whichever comes first.
//!
//! **Off bottom and still.** Over the record, with the channels smoothed as the
//! speed is: where the log has bit and hole depth, the bit must stay more than
//! [`DetectSettings::on_bottom_m`] above the hole bottom; bit depth and block
//! position must not range over more than [`DetectSettings::axial_m`], nor the hook
//! load over more than [`DetectSettings::hook_load_n`]. A candidate failing any
//! check is rejected with every reason that applies.

use stickslip::RPM;
use stickslip_case::log::RigLog;
use stickslip_fit::problem::{DROPOUT_MIN_RPM, Ends, dropouts, moving_average};

/// A row this close to a start-up record's first or last time counts as on it \[s\]:
/// a log's times read from date-times or written with rounding lie a hair off the
/// exact 1 s before the rise and the longest record after it (10 Hz rows at 1e-11 s
/// from their tenths moved the row at the end in or out, and with it the period the
/// fit finds).
const TIME_TOLERANCE_S: f64 = 1e-6;

/// How start-ups are found and checked (module docs).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DetectSettings {
    /// Largest smoothed top-drive speed taken as rest \[rpm\].
    pub rest_rpm: f64,
    /// Shortest rest before a rise for it to count as a start from rest \[s\].
    pub min_rest_s: f64,
    /// The record starts this long before the rise (at most the rest) \[s\].
    pub lead_s: f64,
    /// Width of the centred moving average of the speed and the axial channels \[s\].
    pub smoothing_s: f64,
    /// Half width of the steady band as a fraction of the setpoint.
    pub band_fraction: f64,
    /// Smallest half width of the steady band \[rpm\].
    pub band_floor_rpm: f64,
    /// Longest time from the rise to the steady band \[s\].
    pub max_ramp_s: f64,
    /// Shortest time in the steady band for a fit \[s\].
    pub min_hold_s: f64,
    /// Longest record cut for a fit \[s\].
    pub max_record_s: f64,
    /// Closest the bit may come to the hole bottom (bit depth to hole depth) \[m\].
    pub on_bottom_m: f64,
    /// Largest range of bit depth or block position over a record \[m\].
    pub axial_m: f64,
    /// Largest range of hook load over a record \[N\].
    pub hook_load_n: f64,
}

impl Default for DetectSettings {
    fn default() -> Self {
        Self {
            rest_rpm: 2.0,
            min_rest_s: 2.0,
            lead_s: 1.0,
            smoothing_s: 0.5,
            band_fraction: 0.15,
            band_floor_rpm: 3.0,
            max_ramp_s: 20.0,
            min_hold_s: 15.0,
            max_record_s: 60.0,
            on_bottom_m: 0.5,
            axial_m: 0.5,
            hook_load_n: 50e3,
        }
    }
}

impl DetectSettings {
    /// Check that every setting is a finite number in its range; the error names the
    /// setting (as the field is called) and what is allowed.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("rest_rpm", self.rest_rpm),
            ("smoothing_s", self.smoothing_s),
            ("max_ramp_s", self.max_ramp_s),
            ("min_hold_s", self.min_hold_s),
            ("max_record_s", self.max_record_s),
            ("on_bottom_m", self.on_bottom_m),
            ("axial_m", self.axial_m),
            ("hook_load_n", self.hook_load_n),
        ];
        let non_negative = [
            ("min_rest_s", self.min_rest_s),
            ("lead_s", self.lead_s),
            ("band_fraction", self.band_fraction),
            ("band_floor_rpm", self.band_floor_rpm),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: must be a number greater than 0"));
            }
        }
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v}: must be a number of 0 or more"));
            }
        }
        if self.max_record_s < stickslip_fit::problem::MIN_DURATION_S {
            return Err(format!(
                "max_record_s = {}: a fit needs at least {} s",
                self.max_record_s,
                stickslip_fit::problem::MIN_DURATION_S
            ));
        }
        // The record starts lead_s before the rise and lasts max_record_s at most.
        let most_lead_s = self.max_record_s - stickslip_fit::problem::MIN_DURATION_S;
        if self.lead_s > most_lead_s {
            return Err(format!(
                "lead_s = {}: a start-up's record lasts {} s at most (the longest record), \
                 and at least {} s of it must follow the rise: at most {most_lead_s} s",
                self.lead_s,
                self.max_record_s,
                stickslip_fit::problem::MIN_DURATION_S
            ));
        }
        Ok(())
    }
}

/// Why a candidate start-up is not fitted. Each has a short code (`on-bottom`, ...,
/// [`Reason::code`]) and says the figures in its text.
#[derive(Debug, Clone, PartialEq)]
pub enum Reason {
    /// The top drive was turning at the start of the log, or at rest too briefly.
    NotFromRest {
        /// Rest before the rise \[s\]; `None` when the log starts turning.
        rest_s: Option<f64>,
        /// Rest needed \[s\].
        min_s: f64,
    },
    /// The speed never reached a steady setpoint within the ramp time, or stopped
    /// first.
    NeverSteady {
        /// The setpoint taken (median speed) \[rpm\].
        setpoint_rpm: f64,
        /// Half width of the band \[rpm\].
        band_rpm: f64,
        /// Ramp time allowed \[s\].
        max_ramp_s: f64,
        /// The rotation's length \[s\].
        turning_s: f64,
    },
    /// Steady for less time than a fit needs.
    TooShort {
        /// The setpoint \[rpm\].
        setpoint_rpm: f64,
        /// Time held in the band \[s\].
        held_s: f64,
        /// Time needed \[s\].
        min_s: f64,
    },
    /// The bit within the tolerance of the hole bottom.
    OnBottom {
        /// Bit depth where it came closest \[m\].
        bit_m: f64,
        /// Hole depth there \[m\].
        hole_m: f64,
        /// Tolerance \[m\].
        tolerance_m: f64,
    },
    /// The bit deeper than the hole by more than the on-bottom tolerance, which no bit
    /// can be: the two depth channels disagree (one of them in other units than the
    /// log says, or not the same datum).
    DepthsDisagree {
        /// Bit depth where it lies deepest below the hole depth \[m\].
        bit_m: f64,
        /// Hole depth there \[m\].
        hole_m: f64,
    },
    /// Bit depth or block position ranged over more than the tolerance.
    AxialMotion {
        /// `bit depth` or `block position`.
        channel: &'static str,
        /// Smallest value \[m\].
        from_m: f64,
        /// Largest value \[m\].
        to_m: f64,
        /// Tolerance \[m\].
        tolerance_m: f64,
    },
    /// Hook load ranged over more than the tolerance.
    HookLoad {
        /// Smallest \[N\].
        min_n: f64,
        /// Largest \[N\].
        max_n: f64,
        /// Tolerance \[N\].
        tolerance_n: f64,
    },
}

impl Reason {
    /// The short code: `not-from-rest`, `not-steady`, `too-short`, `on-bottom`,
    /// `depths-disagree`, `axial-motion`, `hook-load`.
    pub fn code(&self) -> &'static str {
        match self {
            Reason::NotFromRest { .. } => "not-from-rest",
            Reason::NeverSteady { .. } => "not-steady",
            Reason::TooShort { .. } => "too-short",
            Reason::OnBottom { .. } => "on-bottom",
            Reason::DepthsDisagree { .. } => "depths-disagree",
            Reason::AxialMotion { .. } => "axial-motion",
            Reason::HookLoad { .. } => "hook-load",
        }
    }
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Reason::NotFromRest { rest_s: None, .. } => write!(
                f,
                "not-from-rest: the log starts with the top drive turning; a fit starts from rest"
            ),
            Reason::NotFromRest {
                rest_s: Some(r),
                min_s,
            } => write!(
                f,
                "not-from-rest: the top drive was at rest for {r:.1} s before it turned, less \
                 than the {min_s} s a start from rest needs"
            ),
            Reason::NeverSteady {
                setpoint_rpm,
                band_rpm,
                max_ramp_s,
                turning_s,
            } => write!(
                f,
                "not-steady: the speed did not settle within ±{band_rpm:.1} rpm of a setpoint \
                 (median {setpoint_rpm:.1} rpm) within {max_ramp_s} s of the rise (it turned \
                 for {turning_s:.1} s)"
            ),
            Reason::TooShort {
                setpoint_rpm,
                held_s,
                min_s,
            } => write!(
                f,
                "too-short: {setpoint_rpm:.1} rpm held for {held_s:.1} s, less than the {min_s} \
                 s a fit needs (the break-off and about a cycle and a half more)"
            ),
            Reason::OnBottom {
                bit_m,
                hole_m,
                tolerance_m,
            } => write!(
                f,
                "on-bottom: the bit came within {tolerance_m} m of the hole bottom (at its \
                 closest, bit depth {bit_m:.2} m and hole depth {hole_m:.2} m): a fit needs \
                 the bit off bottom"
            ),
            Reason::DepthsDisagree { bit_m, hole_m } => write!(
                f,
                "depths-disagree: the bit depth ({bit_m:.2} m) lies {:.2} m below the hole \
                 depth ({hole_m:.2} m), which no bit can: is one of the two depth columns in \
                 other units than the log says?",
                bit_m - hole_m
            ),
            Reason::AxialMotion {
                channel,
                from_m,
                to_m,
                tolerance_m,
            } => write!(
                f,
                "axial-motion: the {channel} moved {:.2} m ({from_m:.2} to {to_m:.2} m) during \
                 the start-up, more than {tolerance_m} m",
                to_m - from_m
            ),
            Reason::HookLoad {
                min_n,
                max_n,
                tolerance_n,
            } => write!(
                f,
                "hook-load: the hook load swung {:.1} kN ({:.1} to {:.1} kN) during the \
                 start-up, more than {:.1} kN",
                (max_n - min_n) / 1e3,
                min_n / 1e3,
                max_n / 1e3,
                tolerance_n / 1e3
            ),
        }
    }
}

/// A rotation from rest found in the log: where it is, the record a fit would take,
/// and whether it is accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Its place among the candidates, from 0, in log order.
    pub index: usize,
    /// Row of the rise (first row above rest).
    pub rise_row: usize,
    /// Time of the rise \[s, log time\].
    pub rise_time_s: f64,
    /// First row of the record.
    pub start_row: usize,
    /// One past the last row of the record.
    pub end_row: usize,
    /// Time of the record's first row \[s\].
    pub start_time_s: f64,
    /// Time of the record's last row \[s\].
    pub end_time_s: f64,
    /// The setpoint (median smoothed speed) \[rpm\].
    pub setpoint_rpm: f64,
    /// Median bit depth over the record \[m\], if the log has it.
    pub bit_depth_m: Option<f64>,
    /// Why it is not fitted; empty when it is accepted.
    pub reasons: Vec<Reason>,
}

impl Candidate {
    /// True when no check refuses it.
    pub fn accepted(&self) -> bool {
        self.reasons.is_empty()
    }

    /// The reasons as one line, `; `-separated.
    pub fn reason_text(&self) -> String {
        self.reasons
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; ")
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

/// Smallest and largest of `v`.
fn extent(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// Every rotation from rest in `log`, in order, each accepted or with its reasons
/// (module docs). `settings` must be [valid](DetectSettings::validate).
pub fn detect(log: &RigLog, settings: &DetectSettings) -> Vec<Candidate> {
    let s = settings;
    let t = &log.time_s;
    let n = t.len();
    if n == 0 {
        return vec![];
    }
    let mut raw_rpm: Vec<f64> = log.top_drive_speed_rad_s.iter().map(|w| w / RPM).collect();
    // A row the log lost would end a start-up: it reads its neighbours' median here
    // (the fit repairs and reports it in the record, `stickslip_fit::problem`).
    for (row, m) in dropouts(&raw_rpm, DROPOUT_MIN_RPM) {
        raw_rpm[row] = m;
    }
    let speed = moving_average(t, &raw_rpm, s.smoothing_s, Ends::Truncate);
    let at_rest = |i: usize| speed[i].abs() <= s.rest_rpm;
    let mut out = Vec::new();
    // Start of the current stretch at rest (None: the log starts turning).
    let mut rest_from: Option<usize> = if at_rest(0) { Some(0) } else { None };
    let mut i = 0;
    while i < n {
        if at_rest(i) {
            if rest_from.is_none() {
                rest_from = Some(i);
            }
            i += 1;
            continue;
        }
        let rise = i;
        let mut stop = rise;
        while stop < n && !at_rest(stop) {
            stop += 1;
        }
        let mut reasons = Vec::new();
        let rest_s = rest_from.map(|r| if rise > r { t[rise - 1] - t[r] } else { 0.0 });
        match rest_s {
            Some(r) if r >= s.min_rest_s => {}
            _ => reasons.push(Reason::NotFromRest {
                rest_s,
                min_s: s.min_rest_s,
            }),
        }
        let first = match rest_from {
            Some(r) => {
                let want = t[rise] - s.lead_s - TIME_TOLERANCE_S;
                let k = r + t[r..rise].partition_point(|&x| x < want);
                k.min(rise)
            }
            None => rise,
        };
        // The setpoint: the median over the ramp and the longest record.
        let horizon = t[rise] + s.max_ramp_s + s.max_record_s;
        let look_end = rise + t[rise..stop].partition_point(|&x| x <= horizon);
        let setpoint = median(speed[rise..look_end.max(rise + 1)].to_vec());
        let band = (s.band_fraction * setpoint.abs()).max(s.band_floor_rpm);
        let inside = |k: usize| (speed[k] - setpoint).abs() <= band;
        let reach_limit = t[rise] + s.max_ramp_s;
        let reach = (rise..stop)
            .take_while(|&k| t[k] <= reach_limit)
            .find(|&k| inside(k));
        let record_cap = t[first] + s.max_record_s + TIME_TOLERANCE_S;
        let end = match reach {
            None => {
                reasons.push(Reason::NeverSteady {
                    setpoint_rpm: setpoint,
                    band_rpm: band,
                    max_ramp_s: s.max_ramp_s,
                    turning_s: t[stop - 1] - t[rise],
                });
                first + t[first..stop].partition_point(|&x| x <= record_cap)
            }
            Some(a) => {
                let leave = (a..stop).find(|&k| !inside(k)).unwrap_or(stop);
                let held_s = t[leave - 1] - t[a];
                if held_s < s.min_hold_s {
                    reasons.push(Reason::TooShort {
                        setpoint_rpm: setpoint,
                        held_s,
                        min_s: s.min_hold_s,
                    });
                }
                first + t[first..leave].partition_point(|&x| x <= record_cap)
            }
        }
        .max(first + 1);
        let rows = first..end;
        let smooth = |v: &[f64]| {
            moving_average(
                &t[rows.clone()],
                &v[rows.clone()],
                s.smoothing_s,
                Ends::Truncate,
            )
        };
        let bit = log.bit_depth_m.as_deref().map(smooth);
        if let (Some(bit), Some(hole)) = (&bit, log.hole_depth_m.as_deref().map(smooth)) {
            let closest =
                (0..bit.len()).min_by(|&a, &b| (hole[a] - bit[a]).total_cmp(&(hole[b] - bit[b])));
            match closest {
                Some(k) if bit[k] - hole[k] > s.on_bottom_m => {
                    reasons.push(Reason::DepthsDisagree {
                        bit_m: bit[k],
                        hole_m: hole[k],
                    })
                }
                Some(k) if hole[k] - bit[k] < s.on_bottom_m => reasons.push(Reason::OnBottom {
                    bit_m: bit[k],
                    hole_m: hole[k],
                    tolerance_m: s.on_bottom_m,
                }),
                _ => {}
            }
        }
        let block = log.block_position_m.as_deref().map(smooth);
        for (channel, v) in [("bit depth", &bit), ("block position", &block)] {
            if let Some(v) = v {
                let (lo, hi) = extent(v);
                if hi - lo > s.axial_m {
                    reasons.push(Reason::AxialMotion {
                        channel,
                        from_m: lo,
                        to_m: hi,
                        tolerance_m: s.axial_m,
                    });
                }
            }
        }
        if let Some(hook) = log.hook_load_n.as_deref().map(smooth) {
            let (lo, hi) = extent(&hook);
            if hi - lo > s.hook_load_n {
                reasons.push(Reason::HookLoad {
                    min_n: lo,
                    max_n: hi,
                    tolerance_n: s.hook_load_n,
                });
            }
        }
        let bit_depth_m = log
            .bit_depth_m
            .as_deref()
            .map(|b| median(b[rows.clone()].to_vec()));
        out.push(Candidate {
            index: out.len(),
            rise_row: rise,
            rise_time_s: t[rise],
            start_row: first,
            end_row: end,
            start_time_s: t[first],
            end_time_s: t[end - 1],
            setpoint_rpm: setpoint,
            bit_depth_m,
            reasons,
        });
        rest_from = None;
        i = stop;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use stickslip_fit::synthetic::Noise;

    /// A 10 Hz log built piece by piece: rest, start-ups (a first-order rise to the
    /// setpoint with a 1 s filter), with the depth channels given per row.
    struct Log {
        log: RigLog,
        noise: Noise,
        rpm_noise: f64,
    }

    impl Log {
        fn new(rpm_noise: f64) -> Self {
            Self {
                log: RigLog {
                    bit_depth_m: Some(vec![]),
                    hole_depth_m: Some(vec![]),
                    block_position_m: Some(vec![]),
                    hook_load_n: Some(vec![]),
                    ..RigLog::default()
                },
                noise: Noise::new(7),
                rpm_noise,
            }
        }

        fn now(&self) -> f64 {
            self.log.time_s.len() as f64 * 0.1
        }

        /// `secs` of speed `rpm(t since piece start)`, bit at `bit(t)` with the hole
        /// at `hole`, block and hook load as given.
        fn piece(
            &mut self,
            secs: f64,
            rpm: impl Fn(f64) -> f64,
            bit: impl Fn(f64) -> f64,
            hole: impl Fn(f64) -> f64,
            hook_n: impl Fn(f64) -> f64,
        ) {
            let rows = (secs * 10.0).round() as usize;
            for k in 0..rows {
                let tau = k as f64 * 0.1;
                let l = &mut self.log;
                l.time_s.push(l.time_s.len() as f64 * 0.1);
                let w = (rpm(tau) + self.rpm_noise * self.noise.normal()) * RPM;
                l.top_drive_speed_rad_s.push(w);
                l.torque_nm.push(1e4 + 300.0 * self.noise.normal());
                let b = bit(tau);
                l.bit_depth_m.as_mut().unwrap().push(b);
                l.hole_depth_m.as_mut().unwrap().push(hole(tau));
                // The block moves up as the bit goes down.
                l.block_position_m
                    .as_mut()
                    .unwrap()
                    .push(30.0 - (b - bit(0.0)));
                l.hook_load_n.as_mut().unwrap().push(hook_n(tau));
            }
        }

        fn rest(&mut self, secs: f64, bit: f64, hole: f64) {
            self.piece(secs, |_| 0.0, |_| bit, |_| hole, |_| 1.2e6);
        }

        fn start_up(&mut self, secs: f64, rpm: f64, bit: f64, hole: f64) -> f64 {
            let t0 = self.now();
            let stop = secs - 3.0;
            self.piece(
                secs,
                move |t| {
                    if t < stop {
                        rpm * (1.0 - (-t).exp())
                    } else {
                        rpm * (1.0 - (-stop).exp()) * (-(t - stop) * 3.0).exp()
                    }
                },
                |_| bit,
                |_| hole,
                |_| 1.2e6,
            );
            t0
        }
    }

    fn codes(c: &Candidate) -> Vec<&'static str> {
        c.reasons.iter().map(Reason::code).collect()
    }

    #[test]
    fn finds_each_start_up_at_its_rise_and_cuts_the_record() {
        let mut l = Log::new(0.0);
        l.rest(10.0, 1500.0, 1505.0);
        let a = l.start_up(50.0, 40.0, 1500.0, 1505.0);
        l.rest(30.0, 1800.0, 1805.0);
        let b = l.start_up(80.0, 60.0, 1800.0, 1805.0);
        l.rest(5.0, 1800.0, 1805.0);
        let found = detect(&l.log, &DetectSettings::default());
        assert_eq!(found.len(), 2, "{found:?}");
        for (c, t0, sp, depth, stop) in [
            (&found[0], a, 40.0, 1500.0, 47.0),
            (&found[1], b, 60.0, 1800.0, 77.0),
        ] {
            assert!(c.accepted(), "{}", c.reason_text());
            // The first sample above 2 rpm of a 1 s first-order rise is 0.1 s after
            // its start (40 rpm: 3.8 rpm at 0.1 s); the 0.5 s average moves it by at
            // most a sample.
            assert!(
                (c.rise_time_s - t0).abs() <= 0.1 + 1e-9,
                "rise at {} for a start at {t0}",
                c.rise_time_s
            );
            assert!((c.start_time_s - (c.rise_time_s - 1.0)).abs() < 1e-9);
            // The speed leaves the band when it is stopped (47 s after the start of
            // the first, 77 s of the second), or the 60 s cap from the record's start.
            let end = (t0 + stop).min(c.start_time_s + 60.0);
            assert!(
                (c.end_time_s - end).abs() <= 0.35,
                "{} vs {end}",
                c.end_time_s
            );
            assert!((c.setpoint_rpm - sp).abs() < 0.5, "{}", c.setpoint_rpm);
            assert_eq!(c.bit_depth_m, Some(depth));
        }
        assert_eq!((found[0].index, found[1].index), (0, 1));
    }

    #[test]
    fn noise_of_half_an_rpm_and_300_n_m_neither_adds_nor_moves_start_ups() {
        let mut l = Log::new(0.5);
        let mut starts = vec![];
        for k in 0..4 {
            l.rest(20.0, 1500.0 + 100.0 * k as f64, 1510.0 + 100.0 * k as f64);
            starts.push(l.start_up(
                40.0,
                30.0 + 10.0 * k as f64,
                1500.0 + 100.0 * k as f64,
                1510.0 + 100.0 * k as f64,
            ));
        }
        l.rest(20.0, 2000.0, 2010.0);
        let found = detect(&l.log, &DetectSettings::default());
        assert_eq!(found.len(), 4, "{found:?}");
        for (c, t0) in found.iter().zip(&starts) {
            assert!(c.accepted(), "{}", c.reason_text());
            assert!(
                (c.rise_time_s - t0).abs() <= 0.2 + 1e-9,
                "{} vs {t0}",
                c.rise_time_s
            );
        }
    }

    #[test]
    fn on_bottom_and_axial_motion_are_rejected_with_their_figures() {
        let mut l = Log::new(0.3);
        l.rest(10.0, 2500.0, 2500.0);
        // Drilling: rotating with the bit on bottom, 60 m/h down.
        let drill = l.now();
        let bit = |t: f64| 2500.0 + t * 60.0 / 3600.0;
        l.piece(120.0, |t| 60.0 * (1.0 - (-t).exp()), bit, bit, |_| 1.1e6);
        // Off bottom but the string lowered 2 m while it starts turning.
        l.rest(10.0, 2490.0, 2502.0);
        let lowered = l.now();
        l.piece(
            40.0,
            |t| 40.0 * (1.0 - (-t).exp()),
            |t| 2490.0 + (t / 20.0).min(1.0) * 2.0,
            |_| 2502.0,
            |_| 1.2e6,
        );
        l.rest(10.0, 2492.0, 2502.0);
        // Off bottom, still, but the hook load rises by 100 kN.
        l.piece(
            40.0,
            |t| 40.0 * (1.0 - (-t).exp()),
            |_| 2492.0,
            |_| 2502.0,
            |t| 1.2e6 + 1e5 * (t / 40.0),
        );
        l.rest(5.0, 2492.0, 2502.0);
        let found = detect(&l.log, &DetectSettings::default());
        assert_eq!(found.len(), 3, "{found:?}");
        let d = &found[0];
        assert!((d.rise_time_s - drill).abs() <= 0.2);
        assert_eq!(
            codes(d),
            ["on-bottom", "axial-motion", "axial-motion", "hook-load"],
            "{}",
            d.reason_text()
        );
        let text = d.reason_text();
        assert!(
            text.contains(
                "came within 0.5 m of the hole bottom (at its closest, bit depth 2500.00 m and \
                 hole depth 2500.00 m)"
            ),
            "{text}"
        );
        // 59 s of drilling in the 60 s record (it starts 1 s before the rise) at
        // 60 m/h: 0.98 m; and the 100 kN weight on bit set down at the rise.
        assert!(
            text.contains("the bit depth moved 0.98 m (2500.00 to 2500.98 m)")
                && text.contains("block position moved 0.98")
                && text.contains("swung 100.0 kN"),
            "{text}"
        );
        let m = &found[1];
        assert!((m.rise_time_s - lowered).abs() <= 0.2);
        assert_eq!(
            codes(m),
            ["axial-motion", "axial-motion"],
            "{}",
            m.reason_text()
        );
        let text = m.reason_text();
        assert!(
            text.contains("bit depth moved 2.00 m (2490.00 to 2492.00 m)")
                && text.contains("block position moved 2.00"),
            "{text}"
        );
        assert_eq!(codes(&found[2]), ["hook-load"]);
        assert!(
            found[2].reason_text().contains("swung 9"),
            "{}",
            found[2].reason_text()
        );
    }

    #[test]
    fn a_bit_below_the_hole_bottom_is_depths_that_disagree_not_on_bottom() {
        // The bit depth logged in feet and read as metres: 1.5 km below the hole.
        let mut l = Log::new(0.3);
        l.rest(10.0, 2000.0 / 0.3048, 3000.0);
        l.start_up(40.0, 40.0, 2000.0 / 0.3048, 3000.0);
        l.rest(5.0, 2000.0 / 0.3048, 3000.0);
        let found = detect(&l.log, &DetectSettings::default());
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(codes(&found[0]), ["depths-disagree"]);
        let text = found[0].reason_text();
        assert!(
            text.contains(
                "the bit depth (6561.68 m) lies 3561.68 m below the hole depth (3000.00 m)"
            ) && text.contains("other units"),
            "{text}"
        );
    }
}
