//! The solver: owns the grid and its work arrays, advances a [`State`] one time step
//! at a time. Everything else (running to a time, sampling a trend, stopping on an
//! event) is a loop around [`Simulator::step`].
//!
//! One step (docs/model.md §5): fill the ghost values from the top-drive boundary, the
//! section interfaces and the bit boundary; advance every section with the kernel;
//! take τ(0) = ζ (α₁ − β₁)/2 of the first cell after the update; advance the top drive
//! by explicit Euler, I_TD dω_TD/dt = τ_m − τ(0). When the step ends on a controller
//! sample, the controller is sampled, so a state at a sample time always carries the
//! motor torque commanded at that time.

use crate::error::ModelError;
use crate::grid::Grid;
use crate::kernel::{Field, SectionStep, advance_section, interface, top_inflow};
use crate::model::{Model, Numerics};
use crate::top_drive::{ControllerState, Drive};

/// Everything that evolves: invariants per cell, top drive, controller, clock.
/// Clone it to save a state; [`Simulator::set_state`] restores one.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Steps taken since t = 0.
    pub steps: u64,
    /// Top-drive speed ω_TD [rad/s].
    pub omega_td_rad_s: f64,
    /// Controller memory (includes the motor torque held now).
    pub controller: ControllerState,
    /// Bit torque τ_b at the bit boundary in the last step [N m] (0 off bottom).
    pub bit_torque_nm: f64,
    /// Speed ω_b at the bit boundary in the last step [rad/s]: exactly 0 while an
    /// on-bottom bit sticks (the lowest cell's speed, [`Simulator::bit_speed`], is
    /// half a cell above it).
    pub bit_boundary_speed_rad_s: f64,
    /// α per section with one ghost at each end (see [`Simulator`]).
    pub(crate) alpha: Vec<f64>,
    /// β, same layout.
    pub(crate) beta: Vec<f64>,
    /// Row of the prescribed or tracked speed's schedule read last
    /// ([`Setpoint::at_from`](crate::top_drive::Setpoint::at_from)).
    pub(crate) drive_cursor: usize,
    /// Row of the tracked torque's schedule read last.
    pub(crate) torque_cursor: usize,
}

/// Energy bookkeeping over a run \[J\]: what the motor put in and where it went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyLedger {
    /// ∫ τ_m ω_TD dt.
    pub motor_work_j: f64,
    /// Coulomb dissipation ∫∫ F ω dx dt.
    pub coulomb_j: f64,
    /// Viscous dissipation ∫∫ k_t J ρ ω² dx dt.
    pub viscous_j: f64,
    /// Work of the bit against the rock ∫ τ_b ω_b dt (0 off bottom).
    pub bit_j: f64,
    /// Largest |F| − F_c per unit J ρ [rad/s²] over every cell and step since the
    /// ledger was started (see [`crate::kernel::SourceWork::max_friction_excess`]): at
    /// most 0, the bound of the Coulomb inclusion; −∞ before the first step.
    pub max_friction_excess: f64,
}

impl EnergyLedger {
    /// Work not accounted for \[J\]: the motor's work less the change `stored_j` of
    /// the stored energy ([`Energy::total_j`]) and the Coulomb, viscous and bit
    /// dissipation. Zero for an exact balance.
    pub fn residual_j(&self, stored_j: f64) -> f64 {
        self.motor_work_j - stored_j - self.coulomb_j - self.viscous_j - self.bit_j
    }
}

impl Default for EnergyLedger {
    fn default() -> Self {
        Self {
            motor_work_j: 0.0,
            coulomb_j: 0.0,
            viscous_j: 0.0,
            bit_j: 0.0,
            max_friction_excess: f64::NEG_INFINITY,
        }
    }
}

/// Kinetic and strain energy of a state \[J\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Energy {
    /// ½ I_TD ω_TD².
    pub top_drive_kinetic_j: f64,
    /// Σ ½ J ρ ω² dx.
    pub string_kinetic_j: f64,
    /// Σ ½ τ²/(J G) dx.
    pub strain_j: f64,
}

impl Energy {
    /// All stored energy.
    pub fn total_j(&self) -> f64 {
        self.top_drive_kinetic_j + self.string_kinetic_j + self.strain_j
    }
}

/// Every value of `v` is finite. x · 0 is ±0 for a finite x and NaN otherwise:
/// OR-ing its bits without the sign is zero exactly when every value is finite.
/// Integer ORs reassociate, so the loop vectorises (a sum of floats would not, and an
/// early exit would not either).
#[inline]
pub(crate) fn all_finite(v: &[f64]) -> bool {
    v.iter()
        .fold(0u64, |acc, x| acc | ((x * 0.0).to_bits() << 1))
        == 0
}

/// The time stepper of one model.
#[derive(Debug, Clone)]
pub struct Simulator<'m> {
    model: &'m Model,
    pub(crate) grid: Grid,
    /// Storage offset of each section in `alpha` / `beta` (n_s + 2 values each).
    pub(crate) offsets: Vec<usize>,
    pub(crate) steps: Vec<SectionStep>,
    /// Impedance ratios ζ_{s+1}/ζ_s at each interface.
    z_ratios: Vec<f64>,
    pub(crate) state: State,
    ledger: Option<EnergyLedger>,
}

impl<'m> Simulator<'m> {
    /// A simulator at t = 0, at rest, with the model's locked-in torque.
    pub fn new(model: &'m Model, numerics: &Numerics) -> Self {
        let grid = Grid::new(model, numerics);
        let mut offsets = Vec::with_capacity(grid.sections.len());
        let mut total = 0;
        for s in &grid.sections {
            offsets.push(total);
            total += s.cells + 2;
        }
        let steps = grid
            .sections
            .iter()
            .map(|s| SectionStep {
                courant: s.courant,
                dt_s: grid.dt_s,
                damping_per_s: model.friction.viscous_damping_per_s(),
                threshold_rad_s: model.friction.threshold_speed_rad_s(),
            })
            .collect();
        let z_ratios = grid
            .sections
            .windows(2)
            .map(|w| w[1].impedance / w[0].impedance)
            .collect();
        let state = State {
            steps: 0,
            omega_td_rad_s: 0.0,
            controller: ControllerState::default(),
            bit_torque_nm: 0.0,
            bit_boundary_speed_rad_s: 0.0,
            drive_cursor: 0,
            torque_cursor: 0,
            alpha: vec![0.0; total],
            beta: vec![0.0; total],
        };
        let mut sim = Self {
            model,
            grid,
            offsets,
            steps,
            z_ratios,
            state,
            ledger: None,
        };
        sim.set_locked_torque(model.locked_torque_fraction);
        sim
    }

    /// Put the string at rest with torque `fraction` × the break-off profile
    /// τ̄(x) = ∫_x^L F_c dξ (paper eq. 26, exact integral at cell centres), the top
    /// drive at rest holding it, and the controller sampled at t = 0.
    pub fn set_locked_torque(&mut self, fraction: f64) {
        let n = self.grid.cells();
        let torque: Vec<f64> = if fraction == 0.0 {
            vec![0.0; n]
        } else {
            crate::analysis::break_off_torques_nm(self.model, &self.grid.cell_md_m)
                .iter()
                .map(|t| t * fraction)
                .collect()
        };
        let omega = vec![0.0; n];
        self.set_profiles(&omega, &torque);
        self.state.steps = 0;
        self.state.omega_td_rad_s = match &self.model.top_drive.drive {
            Drive::Controller => 0.0,
            Drive::PrescribedSpeed(speed) => speed.at(0.0),
            Drive::TrackedSpeed(tracking) => tracking.speed.at(0.0),
        };
        let tau0 = self.surface_torque_nm();
        self.state.controller = self.model.top_drive.initial_controller(tau0);
        self.sample_controller();
        self.ledger = self.ledger.map(|_| EnergyLedger::default());
    }

    /// Set the string's speed and torque per cell (length [`Grid::cells`]).
    pub fn set_profiles(&mut self, omega_rad_s: &[f64], torque_nm: &[f64]) {
        for (s, sec) in self.grid.sections.iter().enumerate() {
            let off = self.offsets[s];
            for j in 0..sec.cells {
                let g = sec.first_cell + j;
                let q = torque_nm[g] / sec.impedance;
                self.state.alpha[off + 1 + j] = omega_rad_s[g] + q;
                self.state.beta[off + 1 + j] = omega_rad_s[g] - q;
            }
        }
    }

    /// Start keeping an [`EnergyLedger`] from now on (a diagnostic: the sums make the
    /// time loop about three times slower).
    pub fn track_energy(&mut self) {
        self.ledger = Some(EnergyLedger::default());
    }

    /// The ledger, if kept.
    pub fn ledger(&self) -> Option<EnergyLedger> {
        self.ledger
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }
    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }
    /// Replace the current state (one from [`Simulator::state`] of a simulator of the
    /// same model and numerics).
    pub fn set_state(&mut self, state: State) {
        assert_eq!(
            state.alpha.len(),
            self.state.alpha.len(),
            "state of another grid"
        );
        self.state = state;
    }

    /// Current time \[s\].
    pub fn time_s(&self) -> f64 {
        self.state.steps as f64 * self.grid.dt_s
    }
    /// Top-drive speed [rad/s].
    pub fn top_drive_speed(&self) -> f64 {
        self.state.omega_td_rad_s
    }
    /// Motor torque commanded at the last controller sample [N m].
    pub fn motor_torque_nm(&self) -> f64 {
        self.state.controller.motor_torque_nm
    }
    /// String torque at the surface, of the first cell [N m].
    pub fn surface_torque_nm(&self) -> f64 {
        let z = self.grid.sections[0].impedance;
        0.5 * z * (self.state.alpha[1] - self.state.beta[1])
    }
    /// Speed of the lowest cell [rad/s] (what the reference code reports as bit speed).
    pub fn bit_speed(&self) -> f64 {
        let i = self.state.alpha.len() - 2;
        0.5 * (self.state.alpha[i] + self.state.beta[i])
    }

    /// Speed per cell [rad/s], top to bit.
    pub fn speed_profile(&self) -> Vec<f64> {
        self.cells().map(|(_, a, b)| 0.5 * (a + b)).collect()
    }
    /// Torque per cell [N m], top to bit.
    pub fn torque_profile(&self) -> Vec<f64> {
        self.cells().map(|(z, a, b)| 0.5 * z * (a - b)).collect()
    }

    fn cells(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.grid
            .sections
            .iter()
            .enumerate()
            .flat_map(move |(s, sec)| {
                let off = self.offsets[s] + 1;
                (off..off + sec.cells)
                    .map(move |i| (sec.impedance, self.state.alpha[i], self.state.beta[i]))
            })
    }

    /// Stored energy of the current state.
    pub fn energy(&self) -> Energy {
        let (mut kinetic, mut strain) = (0.0, 0.0);
        for (s, sec) in self.grid.sections.iter().enumerate() {
            let off = self.offsets[s] + 1;
            let m = sec.inertia_per_m * sec.dx_m;
            for i in off..off + sec.cells {
                let (a, b) = (self.state.alpha[i], self.state.beta[i]);
                kinetic += 0.125 * m * (a + b) * (a + b);
                strain += 0.125 * m * (a - b) * (a - b);
            }
        }
        let w = self.state.omega_td_rad_s;
        Energy {
            top_drive_kinetic_j: 0.5 * self.model.top_drive.inertia_kg_m2 * w * w,
            string_kinetic_j: kinetic,
            strain_j: strain,
        }
    }

    pub(crate) fn sample_controller(&mut self) {
        let t = self.time_s();
        let w = self.state.omega_td_rad_s;
        match &self.model.top_drive.drive {
            Drive::Controller => {
                self.model
                    .top_drive
                    .sample(&mut self.state.controller, t, w);
            }
            Drive::PrescribedSpeed(speed) => {
                // The torque the prescribed motion takes over the coming sample,
                // with the string torque of now.
                let ts = self.model.top_drive.controller_period_s;
                let cursor = &mut self.state.drive_cursor;
                let now = speed.at_from(t, cursor);
                let accel = (speed.at_from(t + ts, cursor) - now) / ts;
                self.state.controller.setpoint_rad_s = now;
                self.state.controller.motor_torque_nm =
                    self.surface_torque_nm() + self.model.top_drive.inertia_kg_m2 * accel;
            }
            Drive::TrackedSpeed(tracking) => {
                let st = &mut self.state;
                let target = tracking.speed.at_from(t, &mut st.drive_cursor);
                st.controller.setpoint_rad_s = target;
                st.controller.motor_torque_nm = st.controller.hold_torque_nm
                    + tracking.torque.at_from(t, &mut st.torque_cursor)
                    + self.model.top_drive.inertia_kg_m2 * tracking.bandwidth_rad_s * (target - w);
            }
        }
    }

    /// Advance one time step.
    pub fn step(&mut self) {
        self.fill_ghosts();
        self.advance_sections();
        self.advance_top_drive();
    }

    /// The first part of [`Simulator::step`]: the ghost values of the top drive, the
    /// interfaces and the bit, from the state at the start of the step (the coupled
    /// solver, [`crate::coupled`], calls it too).
    #[inline]
    pub(crate) fn fill_ghosts(&mut self) {
        let n_sec = self.grid.sections.len();
        let st = &mut self.state;
        // Ghost values: top drive, interfaces, bit.
        st.alpha[0] = top_inflow(st.omega_td_rad_s, st.beta[1]);
        for s in 0..n_sec - 1 {
            let last_above = self.offsets[s] + self.grid.sections[s].cells;
            let first_below = self.offsets[s + 1] + 1;
            let (a_in, b_in) =
                interface(st.alpha[last_above], st.beta[first_below], self.z_ratios[s]);
            st.alpha[first_below - 1] = a_in;
            st.beta[last_above + 1] = b_in;
        }
        let last = st.alpha.len() - 2;
        let z_bit = self.grid.sections[n_sec - 1].impedance;
        let (beta_in, bit_torque, bit_speed) = self.model.bit.boundary(st.alpha[last], z_bit);
        st.beta[last + 1] = beta_in;
        st.bit_torque_nm = bit_torque;
        st.bit_boundary_speed_rad_s = bit_speed;
        if let Some(ledger) = self.ledger.as_mut() {
            ledger.bit_j += bit_torque * bit_speed * self.grid.dt_s;
        }
    }

    /// Transport and source, section by section, in place.
    #[inline]
    fn advance_sections(&mut self) {
        let st = &mut self.state;
        for (s, sec) in self.grid.sections.iter().enumerate() {
            let off = self.offsets[s];
            let n = sec.cells;
            let cells = sec.first_cell..sec.first_cell + n;
            let field = Field {
                alpha: &mut st.alpha[off..off + n + 2],
                beta: &mut st.beta[off..off + n + 2],
            };
            let fs = &self.grid.static_accel[cells.clone()];
            let fd = &self.grid.dynamic_accel[cells];
            if let Some(ledger) = self.ledger.as_mut() {
                let w = advance_section::<true>(field, fs, fd, self.steps[s]);
                let m = sec.inertia_per_m * sec.dx_m;
                ledger.coulomb_j += m * w.coulomb;
                ledger.viscous_j += m * w.viscous;
                ledger.max_friction_excess = ledger.max_friction_excess.max(w.max_friction_excess);
            } else {
                advance_section::<false>(field, fs, fd, self.steps[s]);
            }
        }
    }

    /// The last part of [`Simulator::step`]: the top drive, explicit Euler with the
    /// torque of the first cell after the update, the clock, and the controller on a
    /// sample.
    #[inline]
    pub(crate) fn advance_top_drive(&mut self) {
        let st = &mut self.state;
        let dt = self.grid.dt_s;
        let tau0 = 0.5 * self.grid.sections[0].impedance * (st.alpha[1] - st.beta[1]);
        let tau_m = st.controller.motor_torque_nm;
        if let Some(ledger) = self.ledger.as_mut() {
            ledger.motor_work_j += tau_m * st.omega_td_rad_s * dt;
        }
        match &self.model.top_drive.drive {
            Drive::Controller | Drive::TrackedSpeed(_) => {
                st.omega_td_rad_s += dt / self.model.top_drive.inertia_kg_m2 * (tau_m - tau0);
            }
            Drive::PrescribedSpeed(speed) => {
                st.omega_td_rad_s = speed.at_from((st.steps + 1) as f64 * dt, &mut st.drive_cursor);
            }
        }
        st.steps += 1;
        if st.steps.is_multiple_of(self.grid.substeps as u64) {
            self.sample_controller();
        }
    }

    /// Advance one controller sample period (`substeps` steps), then check that the
    /// top drive and the surface torque are finite.
    pub fn advance_sample(&mut self) -> Result<(), ModelError> {
        for _ in 0..self.grid.substeps {
            self.step();
        }
        if self.top_drive_speed().is_finite() && self.surface_torque_nm().is_finite() {
            Ok(())
        } else {
            Err(self.non_finite_error())
        }
    }

    /// Check every cell; the error names the time and the shallowest bad depth.
    pub fn check_finite(&self) -> Result<(), ModelError> {
        if all_finite(&self.state.alpha)
            && all_finite(&self.state.beta)
            && self.state.omega_td_rad_s.is_finite()
        {
            Ok(())
        } else {
            Err(self.non_finite_error())
        }
    }

    fn non_finite_error(&self) -> ModelError {
        let depth_m = if !self.state.omega_td_rad_s.is_finite() {
            0.0
        } else {
            self.cells()
                .zip(&self.grid.cell_md_m)
                .find(|((_, a, b), _)| !(a.is_finite() && b.is_finite()))
                .map_or(0.0, |(_, md)| *md)
        };
        ModelError::NonFiniteState {
            time_s: self.time_s(),
            depth_m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Case, samples};

    /// One bad value in one cell of either invariant is found, with its depth; large
    /// finite values and signed zeros are not mistaken for it.
    #[test]
    fn check_finite_finds_one_bad_value_anywhere() {
        let case = Case::new(&samples::well_b_reference()).unwrap();
        let mut sim = Simulator::new(&case.model, &case.numerics);
        for _ in 0..100 {
            sim.step();
        }
        let good = sim.state().clone();
        let mut large = good.clone();
        large.alpha[7] = f64::MAX;
        large.beta[900] = -f64::MAX;
        large.beta[901] = -0.0;
        sim.set_state(large);
        assert!(sim.check_finite().is_ok());
        // Index i of the state is cell i − 1 of the first section's ghosted layout;
        // take cells well inside the string and at its end.
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            for (in_alpha, i) in [(true, 600), (false, 600), (false, good.beta.len() - 2)] {
                let mut s = good.clone();
                if in_alpha {
                    s.alpha[i] = bad;
                } else {
                    s.beta[i] = bad;
                }
                sim.set_state(s);
                match sim.check_finite() {
                    Err(ModelError::NonFiniteState { depth_m, .. }) => {
                        assert!(depth_m > 0.0, "{bad} at {i}: depth {depth_m}")
                    }
                    other => panic!("{bad} at index {i} not found: {other:?}"),
                }
            }
        }
    }
}
