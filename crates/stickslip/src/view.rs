//! A run as its viewers show it (the Python package's `Run`, the web page): the trend's
//! columns in the units of `trend.csv` (speeds in rpm), the setpoint at the trend
//! times, the depth profiles, the break-off torque τ̄(x) (paper eq. 27) along them and
//! the metrics of the trend. No I/O; the bindings only convert these to their arrays.

use crate::analysis::{Analysis, break_off_torques_nm};
use crate::metrics::Metrics;
use crate::model::{Model, RunSettings};
use crate::output::{RunOutput, Trend};
use crate::units::RPM;

/// Speeds [rad/s] in rpm.
pub fn rpm(rad_s: &[f64]) -> Vec<f64> {
    rad_s.iter().map(|w| w / RPM).collect()
}

/// The columns of `trend`, named and in the units of `trend.csv`: time \[s\], top-drive
/// speed \[rpm\], motor torque \[N m\], surface torque \[N m\], bit speed \[rpm\].
pub fn trend_columns(trend: &Trend) -> [(&'static str, Vec<f64>); 5] {
    [
        ("time_s", trend.time_s.clone()),
        ("top_drive_speed_rpm", rpm(&trend.top_drive_speed_rad_s)),
        ("motor_torque_nm", trend.motor_torque_nm.clone()),
        ("surface_torque_nm", trend.surface_torque_nm.clone()),
        ("bit_speed_rpm", rpm(&trend.bit_speed_rad_s)),
    ]
}

/// The axial columns of a coupled run (`[hoist]`), named and in the units of
/// `trend.csv`: bit axial speed \[m/s\], hook load \[N\], weight on bit \[N\], torque on
/// bit \[N m\], depth of cut \[m\], block speed \[m/s\].
pub fn axial_columns(axial: &crate::output::AxialTrend) -> [(&'static str, Vec<f64>); 6] {
    [
        ("bit_axial_speed_m_s", axial.bit_axial_speed_m_s.clone()),
        ("hook_load_n", axial.hook_load_n.clone()),
        ("weight_on_bit_n", axial.weight_on_bit_n.clone()),
        ("torque_on_bit_nm", axial.torque_on_bit_nm.clone()),
        ("depth_of_cut_m", axial.depth_of_cut_m.clone()),
        ("block_speed_m_s", axial.block_speed_m_s.clone()),
    ]
}

/// One run with what its viewers show besides the output.
#[derive(Debug, Clone)]
pub struct RunView {
    /// The run.
    pub output: RunOutput,
    /// Trend sample period of the run \[s\].
    pub output_period_s: f64,
    /// The setpoint at the trend times \[rpm\].
    pub setpoint_rpm: Vec<f64>,
    /// Cell-centre measured depths of the profiles \[m\] (empty without profiles).
    pub profile_md_m: Vec<f64>,
    /// Break-off torque τ̄(x) at [`RunView::profile_md_m`] \[N m\].
    pub break_off_nm: Vec<f64>,
    /// The limit-cycle metrics of the trend (`None` when it is too short).
    pub metrics: Option<Metrics>,
}

impl RunView {
    /// The view of `output`, a run of `model` with `settings`.
    pub fn new(model: &Model, settings: &RunSettings, output: RunOutput) -> Self {
        let metrics = Metrics::new(&output.trend).ok();
        let setpoint = model.top_drive().setpoint();
        let setpoint_rpm = output
            .trend
            .time_s
            .iter()
            .map(|&t| setpoint.at(t) / RPM)
            .collect();
        let profile_md_m: Vec<f64> = output
            .profiles
            .first()
            .map(|p| p.md_m.clone())
            .unwrap_or_default();
        let break_off_nm = break_off_torques_nm(model, &profile_md_m);
        Self {
            output,
            output_period_s: settings.output_period_s(),
            setpoint_rpm,
            profile_md_m,
            break_off_nm,
            metrics,
        }
    }

    /// Run `model` with `numerics` and `settings` with the default snapshots
    /// ([`RunSettings::with_default_snapshots`]) and view it; `progress` as for
    /// [`crate::run`].
    pub fn simulate(
        model: &Model,
        numerics: &crate::Numerics,
        settings: &RunSettings,
        progress: impl FnMut(f64),
    ) -> Result<Self, crate::ModelError> {
        let settings = settings.with_default_snapshots();
        let output = crate::run(model, numerics, &settings, progress)?;
        Ok(Self::new(model, &settings, output))
    }

    /// Times of the profiles \[s\].
    pub fn profile_times_s(&self) -> Vec<f64> {
        self.output.profiles.iter().map(|p| p.time_s).collect()
    }
    /// Torque of each profile \[N m\], one row per profile.
    pub fn profile_torques_nm(&self) -> Vec<Vec<f64>> {
        self.output
            .profiles
            .iter()
            .map(|p| p.torque_nm.clone())
            .collect()
    }
    /// Speed of each profile \[rpm\], one row per profile.
    pub fn profile_speeds_rpm(&self) -> Vec<Vec<f64>> {
        self.output
            .profiles
            .iter()
            .map(|p| rpm(&p.speed_rad_s))
            .collect()
    }

    /// The break-off profile from top to bit for a plot: depths \[m\] (top, the
    /// profiles' cell centres, bit) and τ̄ there \[N m\] (the `analysis`'s break-off
    /// torque at the top, 0 drawn at the bit).
    pub fn break_off_profile(&self, model: &Model, analysis: &Analysis) -> (Vec<f64>, Vec<f64>) {
        let mut md = Vec::with_capacity(self.profile_md_m.len() + 2);
        md.push(0.0);
        md.extend_from_slice(&self.profile_md_m);
        md.push(model.string().length_m());
        let mut nm = Vec::with_capacity(md.len());
        nm.push(analysis.break_off_torque_nm);
        nm.extend_from_slice(&self.break_off_nm);
        nm.push(0.0);
        (md, nm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Case, samples};

    #[test]
    fn the_view_lines_up_with_the_run() {
        let mut spec = samples::well_b_reference();
        spec.simulation.cells = 50;
        spec.simulation.duration_s = 2.0;
        let case = Case::new(&spec).unwrap();
        let view = RunView::simulate(&case.model, &case.numerics, &case.run, |_| {}).unwrap();
        let trend = &view.output.trend;
        assert_eq!(view.setpoint_rpm.len(), trend.len());
        assert_eq!(view.output.profiles.len(), crate::model::DEFAULT_SNAPSHOTS);
        let cells = view.output.stats.cells;
        assert_eq!(view.profile_md_m.len(), cells);
        assert_eq!(view.break_off_nm.len(), view.profile_md_m.len());
        let columns = trend_columns(trend);
        assert!(columns.iter().all(|(_, c)| c.len() == trend.len()));
        let analysis = Analysis::new(&case.model);
        let (md, nm) = view.break_off_profile(&case.model, &analysis);
        assert_eq!((md.len(), nm.len()), (cells + 2, cells + 2));
        assert_eq!((md[0], nm[0]), (0.0, analysis.break_off_torque_nm));
        assert_eq!(md[cells + 1], case.model.string().length_m());
        // τ̄ falls from the top to the bit (to rounding: the top's is the analysis's).
        assert!(nm.windows(2).all(|w| w[0] >= w[1] - 1e-9 * nm[0]), "{nm:?}");
    }
}
