//! The computational grid: cells per section, cell size, time step, Courant numbers,
//! and the friction bound sampled per cell: F_c / (J ρ) and f_rat F_c / (J ρ) at the
//! cell centre, with μ and f_rat of the friction interval holding it.
//!
//! **Upwind** (paper §3, docs/model.md §5): the requested cells are shared among sections
//! in proportion to length (each gets at least one), dx_i = L_i / n_i, and the time
//! step is the largest that divides the controller period T_s and keeps the Courant
//! number c_i dt / dx_i ≤ ν in every section: dt = T_s / ⌈T_s / (ν min_i dx_i/c_i)⌉,
//! as the reference code does.
//!
//! **Characteristic**: the Courant number is exactly 1 in every section, so each
//! invariant moves one cell per step and the transport has no numerical diffusion.
//! With T = Σ L_i / c_i the one-way travel time of the string, the step is
//! dt = T_s / m with m = round(N T_s / T) (at least one step per sample), and section
//! i gets n_i = round(L_i / (c_i dt)) cells. A section whose travel time is not a
//! whole number of steps has its wave speed fitted to c_i' = L_i / (n_i dt): its
//! length, inertia per metre J ρ and friction stay exact, its stiffness becomes
//! J ρ c_i'² (impedance J ρ c_i'). The change, |c_i'/c_i − 1| ≤ 1/(2 n_i), is reported
//! as [`Grid::max_speed_fit`]; it shifts travel times by at most dt/2 per section.

use crate::model::{Model, Numerics, Scheme};

/// One section on the grid, built by [`Grid::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct SectionGrid {
    pub(crate) cells: usize,
    pub(crate) first_cell: usize,
    pub(crate) top_md_m: f64,
    pub(crate) dx_m: f64,
    pub(crate) courant: f64,
    pub(crate) wave_speed_m_s: f64,
    pub(crate) impedance: f64,
    pub(crate) inertia_per_m: f64,
}

impl SectionGrid {
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.cells
    }
    /// Global index of the first cell.
    pub fn first_cell(&self) -> usize {
        self.first_cell
    }
    /// Measured depth of the top of the section \[m\].
    pub fn top_md_m(&self) -> f64 {
        self.top_md_m
    }
    /// Cell size \[m\].
    pub fn dx_m(&self) -> f64 {
        self.dx_m
    }
    /// Courant number c dt / dx.
    pub fn courant(&self) -> f64 {
        self.courant
    }
    /// Wave speed used on the grid [m/s] (fitted for `characteristic`).
    pub fn wave_speed_m_s(&self) -> f64 {
        self.wave_speed_m_s
    }
    /// Impedance used on the grid, J ρ c [N m s/rad].
    pub fn impedance(&self) -> f64 {
        self.impedance
    }
    /// Inertia per metre J ρ [kg m²/m].
    pub fn inertia_per_m(&self) -> f64 {
        self.inertia_per_m
    }
}

/// The grid of one model under one set of numerics, built by [`Grid::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub(crate) dt_s: f64,
    pub(crate) substeps: usize,
    pub(crate) sections: Vec<SectionGrid>,
    pub(crate) cell_md_m: Vec<f64>,
    pub(crate) static_accel: Vec<f64>,
    pub(crate) dynamic_accel: Vec<f64>,
    pub(crate) max_speed_fit: f64,
}

impl Grid {
    /// Time step \[s\].
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }
    /// Time steps per controller sample.
    pub fn substeps(&self) -> usize {
        self.substeps
    }
    /// Sections, top to bit.
    pub fn sections(&self) -> &[SectionGrid] {
        &self.sections
    }
    /// Cell-centre measured depth \[m\], per cell.
    pub fn cell_md_m(&self) -> &[f64] {
        &self.cell_md_m
    }
    /// Static Coulomb bound per unit inertia F_c / (J ρ) [rad/s²], per cell.
    pub fn static_accel(&self) -> &[f64] {
        &self.static_accel
    }
    /// Dynamic Coulomb level per unit inertia f_rat F_c / (J ρ) [rad/s²], per cell.
    pub fn dynamic_accel(&self) -> &[f64] {
        &self.dynamic_accel
    }
    /// Largest relative wave-speed change made to fit whole cells (0 for upwind).
    pub fn max_speed_fit(&self) -> f64 {
        self.max_speed_fit
    }

    /// Build the grid of `model` for `numerics`.
    pub fn new(model: &Model, numerics: &Numerics) -> Self {
        let sections = model.string.sections();
        let ts = model.top_drive.controller_period_s;
        let Layout {
            dt_s: dt,
            cells,
            wave_speeds_m_s: speeds,
        } = Layout::of(model, numerics);
        let profile = model.friction_profile();
        let mut grid = Grid {
            dt_s: dt,
            substeps: (ts / dt).round() as usize,
            sections: Vec::with_capacity(sections.len()),
            cell_md_m: Vec::new(),
            static_accel: Vec::new(),
            dynamic_accel: Vec::new(),
            max_speed_fit: 0.0,
        };
        let mut first = 0;
        for ((s, &n), &c) in sections.iter().zip(&cells).zip(&speeds) {
            let dx = s.length_m / n as f64;
            let inertia = s.inertia_per_m();
            grid.max_speed_fit = grid.max_speed_fit.max((c / s.wave_speed_m_s() - 1.0).abs());
            grid.sections.push(SectionGrid {
                cells: n,
                first_cell: first,
                top_md_m: s.top_md_m,
                dx_m: dx,
                courant: c * dt / dx,
                wave_speed_m_s: c,
                impedance: match numerics.scheme {
                    Scheme::Upwind { .. } => s.impedance(),
                    Scheme::Characteristic => inertia * c,
                },
                inertia_per_m: inertia,
            });
            for j in 0..n {
                let md = s.top_md_m + (j as f64 + 0.5) * dx;
                let a = profile.static_torque_per_m(md) / inertia;
                grid.cell_md_m.push(md);
                grid.static_accel.push(a);
                grid.dynamic_accel
                    .push(model.friction.coefficients_at(md).1 * a);
            }
            first += n;
        }
        grid
    }

    /// Total number of cells.
    pub fn cells(&self) -> usize {
        self.cell_md_m.len()
    }

    /// Largest Courant number over the sections.
    pub fn max_courant(&self) -> f64 {
        self.sections.iter().map(|s| s.courant).fold(0.0, f64::max)
    }

    /// The section holding global cell `cell`.
    pub fn section_of(&self, cell: usize) -> &SectionGrid {
        let i = self
            .sections
            .partition_point(|s| s.first_cell + s.cells <= cell);
        &self.sections[i.min(self.sections.len() - 1)]
    }
}

/// The grid's sizes without its per-cell arrays: cells per section and the time
/// step, cheap to compute for any size (for estimating a run before it is built).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Time step \[s\].
    pub dt_s: f64,
    /// Cells per section, top to bit.
    pub cells: Vec<usize>,
    /// Wave speed used on the grid per section [m/s] (fitted for `characteristic`).
    pub wave_speeds_m_s: Vec<f64>,
}

impl Layout {
    /// The layout of `model` for `numerics` (module docs).
    pub fn of(model: &Model, numerics: &Numerics) -> Self {
        let sections = model.string.sections();
        let ts = model.top_drive.controller_period_s;
        let length: f64 = model.string.length_m();
        let (dt_s, cells, wave_speeds_m_s) = match numerics.scheme {
            Scheme::Upwind { courant } => {
                let cells = share_cells(
                    numerics.cells,
                    &sections
                        .iter()
                        .map(|s| s.length_m / length)
                        .collect::<Vec<_>>(),
                );
                let limit = sections
                    .iter()
                    .zip(&cells)
                    .map(|(s, &n)| courant * s.length_m / n as f64 / s.wave_speed_m_s())
                    .fold(f64::INFINITY, f64::min);
                let m = (ts / limit * (1.0 - 1e-12)).ceil().max(1.0);
                let speeds = sections.iter().map(|s| s.wave_speed_m_s()).collect();
                (ts / m, cells, speeds)
            }
            Scheme::Characteristic => {
                let travel: f64 = sections.iter().map(|s| s.travel_time_s()).sum();
                let m = (numerics.cells as f64 * ts / travel).round().max(1.0);
                let dt = ts / m;
                let cells: Vec<usize> = sections
                    .iter()
                    .map(|s| ((s.travel_time_s() / dt).round() as usize).max(1))
                    .collect();
                let speeds = sections
                    .iter()
                    .zip(&cells)
                    .map(|(s, &n)| s.length_m / (n as f64 * dt))
                    .collect();
                (dt, cells, speeds)
            }
        };
        Self {
            dt_s,
            cells,
            wave_speeds_m_s,
        }
    }

    /// Total number of cells.
    pub fn total_cells(&self) -> usize {
        self.cells.iter().sum()
    }
}

/// Share `total` cells among parts with the given fractions: each at least one,
/// the rest by largest remainder.
fn share_cells(total: usize, fractions: &[f64]) -> Vec<usize> {
    let k = fractions.len();
    let spare = total.saturating_sub(k) as f64;
    let exact: Vec<f64> = fractions.iter().map(|f| f * total as f64).collect();
    let mut cells: Vec<usize> = exact.iter().map(|&e| (e.floor() as usize).max(1)).collect();
    let mut assigned: usize = cells.iter().sum();
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&a, &b| (exact[b] - exact[b].floor()).total_cmp(&(exact[a] - exact[a].floor())));
    let mut i = 0;
    while assigned < total && spare > 0.0 {
        cells[order[i % k]] += 1;
        assigned += 1;
        i += 1;
    }
    while assigned > total {
        // Only when the minimum of one per section pushed us over: take from the largest.
        let (imax, _) = cells
            .iter()
            .enumerate()
            .max_by_key(|(_, n)| **n)
            .unwrap_or((0, &1));
        if cells[imax] <= 1 {
            break;
        }
        cells[imax] -= 1;
        assigned -= 1;
    }
    cells
}

#[cfg(test)]
mod tests {
    use super::share_cells;

    #[test]
    fn shares_like_the_reference() {
        assert_eq!(
            share_cells(1000, &[2270.0 / 2500.0, 230.0 / 2500.0]),
            vec![908, 92]
        );
        assert_eq!(share_cells(10, &[0.999, 0.001]), vec![9, 1]);
        assert_eq!(share_cells(7, &[0.5, 0.25, 0.25]).iter().sum::<usize>(), 7);
    }
}
