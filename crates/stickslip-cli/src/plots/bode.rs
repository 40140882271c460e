//! `bode.png`, laid out like the paper's Fig. 8: the magnitude of the driving-point
//! impedance Z_in in dB re 1 N m s/rad above its phase in degrees, against frequency
//! in Hz, with the first resonance marked; below them the reflection coefficient |R|
//! of a wave arriving at the top drive under the case's controller.

use super::{Axes, DrawResult, Figure, Stroke, legend_row, padded_range, panel, series};
use plotters::coord::Shift;
use plotters::prelude::*;
use stickslip::frequency::Sweep;

const IMPEDANCE: RGBColor = RGBColor(31, 119, 180);
const RESONANCE: RGBColor = RGBColor(214, 39, 40);
const REFLECTION: RGBColor = RGBColor(44, 160, 44);

/// What `bode.png` shows.
pub struct BodePlot<'a> {
    /// Case title.
    pub title: &'a str,
    /// The sweep.
    pub sweep: &'a Sweep,
    /// Right end of the frequency axis \[Hz\].
    pub max_frequency_hz: f64,
    /// The controller's name.
    pub controller: &'a str,
    /// The least reflection (frequency Hz, |R|).
    pub least_reflection: (f64, f64),
}

impl Figure for BodePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB::ErrorType> {
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!(
                "Bode diagram of the free torsional dynamics: {}",
                self.title
            ),
            super::text(26),
        )?;
        let h = super::SIZE.1 as i32;
        let (upper, rest) = root.split_vertically(h / 3 - 10);
        let (lower, bottom) = rest.split_vertically(h / 3 - 10);
        let finite = |v: f64| v.is_finite();
        let magnitude: Vec<(f64, f64)> = self
            .sweep
            .points
            .iter()
            .map(|p| (p.frequency_hz, p.impedance.db()))
            .filter(|p| finite(p.1))
            .collect();
        let phase: Vec<(f64, f64)> = self
            .sweep
            .points
            .iter()
            .map(|p| (p.frequency_hz, p.impedance.phase_deg()))
            .filter(|p| finite(p.1))
            .collect();
        let first = self.sweep.resonances.first();
        let marker = first.map(|e| {
            format!(
                "first resonance {:.3} Hz: t_fp = {:.2} s",
                e.frequency_hz, e.period_s
            )
        });
        let x = 0.0..self.max_frequency_hz;
        for (area, caption, values, y_desc, always) in [
            (
                &upper,
                "Magnitude of Z_in = τ(0)/ω(0)",
                &magnitude,
                "magnitude (dB re 1 N m s/rad)",
                &[][..],
            ),
            (
                &lower,
                "Phase of Z_in",
                &phase,
                "phase (deg)",
                &[-90.0, 90.0][..],
            ),
        ] {
            let y = padded_range(values.iter().map(|p| p.1), always);
            let mut chart = panel(
                area,
                Axes {
                    caption,
                    x: x.clone(),
                    y: y.clone(),
                    x_desc: "frequency (Hz)",
                    y_desc,
                    y_is_depth: false,
                },
            )?;
            series(
                &mut chart,
                values.iter().copied(),
                IMPEDANCE,
                Stroke::Solid,
                "Z_in",
            )?;
            if let (Some(e), Some(label)) = (first, &marker) {
                series(
                    &mut chart,
                    [(e.frequency_hz, y.start), (e.frequency_hz, y.end)],
                    RESONANCE,
                    Stroke::Dashed,
                    label.as_str(),
                )?;
            }
        }
        let reflection: Vec<(f64, f64)> = self
            .sweep
            .points
            .iter()
            .map(|p| (p.frequency_hz, p.reflection))
            .filter(|p| finite(p.1))
            .collect();
        let (f_min, r_min) = self.least_reflection;
        let caption = format!(
            "Reflection |R| at the top drive, controller {}: least {r_min:.3} at {f_min:.3} Hz",
            self.controller
        );
        let mut chart = panel(
            &bottom,
            Axes {
                caption: &caption,
                x: x.clone(),
                y: 0.0..1.05,
                x_desc: "frequency (Hz)",
                y_desc: "|R| (1: reflects all)",
                y_is_depth: false,
            },
        )?;
        series(
            &mut chart,
            reflection.iter().copied(),
            REFLECTION,
            Stroke::Solid,
            "|R|",
        )?;
        if let Some(e) = first {
            series(
                &mut chart,
                [(e.frequency_hz, 0.0), (e.frequency_hz, 1.05)],
                RESONANCE,
                Stroke::Dashed,
                "first resonance",
            )?;
        }
        let mut entries = vec![("Z_in", IMPEDANCE, Stroke::Solid)];
        if let Some(label) = &marker {
            entries.push((label.as_str(), RESONANCE, Stroke::Dashed));
        }
        legend_row(&upper, &entries)?;
        Ok(())
    }
}

/// Write `bode.png` and its SVG twin.
pub fn write_bode(
    plot: &BodePlot<'_>,
    png: &std::path::Path,
    svg: &std::path::Path,
) -> anyhow::Result<()> {
    super::write_figure(plot, png, svg)
}
