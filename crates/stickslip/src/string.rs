//! The drill string: sections from the top drive (x = 0) down to the bit (x = L).
//!
//! Each section carries its own polar moment J, steel area A, contact radius r_o,
//! shear modulus G and density ρ, and so its own wave speed c = √(G/ρ) and
//! characteristic impedance ζ = J G / c = J √(G ρ) (docs/model.md §1). The weight
//! uses a mass per metre m' that defaults to ρ A and may be given apart (tool joints);
//! the torsional inertia stays J ρ.

use crate::error::{ModelError, non_negative, positive};
use crate::key::Path;
use crate::spec::SectionSpec;
use std::f64::consts::PI;

/// A validated string section, built by [`DrillString::new`] from a case.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    pub(crate) name: String,
    pub(crate) top_md_m: f64,
    pub(crate) length_m: f64,
    pub(crate) od_m: f64,
    pub(crate) polar_moment_m4: f64,
    pub(crate) area_m2: f64,
    pub(crate) outer_radius_m: f64,
    pub(crate) shear_modulus_pa: f64,
    pub(crate) density_kg_m3: f64,
    pub(crate) linear_mass_kg_per_m: f64,
}

impl Section {
    /// Name from the case (or `section i`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Measured depth of the top of the section \[m\].
    pub fn top_md_m(&self) -> f64 {
        self.top_md_m
    }
    /// Length \[m\].
    pub fn length_m(&self) -> f64 {
        self.length_m
    }
    /// Outer diameter \[m\].
    pub fn od_m(&self) -> f64 {
        self.od_m
    }
    /// Polar moment J \[m⁴\].
    pub fn polar_moment_m4(&self) -> f64 {
        self.polar_moment_m4
    }
    /// Steel area A \[m²\].
    pub fn area_m2(&self) -> f64 {
        self.area_m2
    }
    /// Contact radius r_o \[m\].
    pub fn outer_radius_m(&self) -> f64 {
        self.outer_radius_m
    }
    /// Shear modulus G \[Pa\].
    pub fn shear_modulus_pa(&self) -> f64 {
        self.shear_modulus_pa
    }
    /// Density ρ [kg/m³].
    pub fn density_kg_m3(&self) -> f64 {
        self.density_kg_m3
    }
    /// Mass per metre for the weight m' [kg/m]: `linear_mass_kg_per_m` of the case,
    /// or ρ A.
    pub fn linear_mass_kg_per_m(&self) -> f64 {
        self.linear_mass_kg_per_m
    }
    /// Measured depth of the bottom of the section \[m\].
    pub fn bottom_md_m(&self) -> f64 {
        self.top_md_m + self.length_m
    }
    /// Torsional wave speed c = √(G/ρ) [m/s].
    pub fn wave_speed_m_s(&self) -> f64 {
        (self.shear_modulus_pa / self.density_kg_m3).sqrt()
    }
    /// Characteristic impedance ζ = J √(G ρ) [N m s/rad].
    pub fn impedance(&self) -> f64 {
        self.polar_moment_m4 * (self.shear_modulus_pa * self.density_kg_m3).sqrt()
    }
    /// Rotational inertia per metre J ρ [kg m²/m].
    pub fn inertia_per_m(&self) -> f64 {
        self.polar_moment_m4 * self.density_kg_m3
    }
    /// Torsional stiffness J G [N m²/rad].
    pub fn torsional_stiffness(&self) -> f64 {
        self.polar_moment_m4 * self.shear_modulus_pa
    }
    /// Mass per metre for the weight m' [kg/m] (ρ A unless the case gives it).
    pub fn mass_per_m(&self) -> f64 {
        self.linear_mass_kg_per_m
    }
    /// Buoyed weight per metre in fluid of density `mud_density_kg_m3`,
    /// W_b = g m' (1 − ρ_mud/ρ) [N/m]: g A (ρ − ρ_mud) for m' = ρ A (docs/model.md §3).
    pub fn buoyed_weight_per_m(&self, mud_density_kg_m3: f64) -> f64 {
        crate::friction::GRAVITY_M_S2
            * self.linear_mass_kg_per_m
            * (1.0 - mud_density_kg_m3 / self.density_kg_m3)
    }
    /// One-way travel time of a torsional wave through the section \[s\].
    pub fn travel_time_s(&self) -> f64 {
        self.length_m / self.wave_speed_m_s()
    }
}

/// The whole string, top to bit. Sections are contiguous: each starts where the one
/// above ends, the first at 0, the last ends at the bit.
#[derive(Debug, Clone, PartialEq)]
pub struct DrillString {
    sections: Vec<Section>,
}

impl DrillString {
    /// Validate the sections of a case against the bit depth.
    pub fn new(specs: &[SectionSpec], bit_depth_m: f64) -> Result<Self, ModelError> {
        if specs.is_empty() {
            return Err(ModelError::NoSections {
                key: Path::of("string"),
            });
        }
        let mut open: Option<usize> = None;
        let mut fixed = 0.0;
        for (i, s) in specs.iter().enumerate() {
            match s.length_m {
                Some(l) => fixed += positive(section(i).key("length_m"), l)?,
                None => {
                    if let Some(first) = open {
                        return Err(ModelError::SeveralOpenLengths {
                            key: section(i).key("length_m"),
                            name: s.name.clone(),
                            first: format!("{} ({})", section(first), specs[first].name),
                        });
                    }
                    open = Some(i);
                }
            }
        }
        let lengths: Vec<f64> = match open {
            Some(k) => {
                let rest = bit_depth_m - fixed;
                if rest <= 1e-9 * bit_depth_m.max(1.0) {
                    return Err(ModelError::StringLongerThanHole {
                        key: Path::of("string"),
                        open: specs[k].name.clone(),
                        fixed_m: fixed,
                        bit_depth_m,
                    });
                }
                specs.iter().map(|s| s.length_m.unwrap_or(rest)).collect()
            }
            None => {
                if (fixed - bit_depth_m).abs() > 1e-6 * bit_depth_m.max(1.0) {
                    return Err(ModelError::LengthMismatch {
                        key: Path::of("string"),
                        total_m: fixed,
                        bit_depth_m,
                    });
                }
                specs.iter().map(|s| s.length_m.unwrap_or(0.0)).collect()
            }
        };
        let mut top = 0.0;
        let mut sections = Vec::with_capacity(specs.len());
        for (i, (s, &length_m)) in specs.iter().zip(&lengths).enumerate() {
            let section = validate_section(i, s, top, length_m)?;
            top += length_m;
            sections.push(section);
        }
        Ok(Self { sections })
    }

    /// The sections, top to bit.
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }
    /// Total length L \[m\] (= bit depth).
    pub fn length_m(&self) -> f64 {
        self.sections.iter().map(|s| s.length_m).sum()
    }
    /// The section that holds measured depth `md_m` (the lower one at a boundary
    /// belongs to the section below; the bit to the last section).
    pub fn section_index_at(&self, md_m: f64) -> usize {
        self.sections
            .iter()
            .position(|s| md_m < s.bottom_md_m())
            .unwrap_or(self.sections.len() - 1)
    }
    /// The section that holds measured depth `md_m`.
    pub fn section_at(&self, md_m: f64) -> &Section {
        &self.sections[self.section_index_at(md_m)]
    }
}

/// The key of section `i`: `string[i]`.
fn section(i: usize) -> Path {
    Path::of("string").index(i)
}

fn validate_section(
    i: usize,
    s: &SectionSpec,
    top_md_m: f64,
    length_m: f64,
) -> Result<Section, ModelError> {
    let key = |k: &'static str| section(i).key(k);
    let od = positive(key("od_m"), s.od_m)?;
    let g = positive(key("shear_modulus_pa"), s.shear_modulus_pa)?;
    let rho = positive(key("density_kg_m3"), s.density_kg_m3)?;
    let id = match s.id_m {
        Some(id) => {
            let id = non_negative(key("id_m"), id)?;
            if id >= od {
                return Err(ModelError::IdNotBelowOd {
                    key: key("id_m"),
                    name: s.name.clone(),
                    id_m: id,
                    od_m: od,
                });
            }
            Some(id)
        }
        None => None,
    };
    let derived =
        |explicit: Option<f64>, name: &'static str, formula: fn(f64, f64) -> f64| match explicit {
            Some(v) => positive(key(name), v),
            None => match id {
                Some(id) => Ok(formula(od, id)),
                None => Err(ModelError::MissingInnerDiameter {
                    key: key("id_m"),
                    name: s.name.clone(),
                }),
            },
        };
    let polar_moment_m4 = derived(s.polar_moment_m4, "polar_moment_m4", |od, id| {
        PI / 32.0 * (od.powi(4) - id.powi(4))
    })?;
    let area_m2 = derived(s.area_m2, "area_m2", |od, id| {
        PI / 4.0 * (od * od - id * id)
    })?;
    let outer_radius_m = match s.outer_radius_m {
        Some(r) => positive(key("outer_radius_m"), r)?,
        None => od / 2.0,
    };
    let linear_mass_kg_per_m = match s.linear_mass_kg_per_m {
        Some(m) => positive(key("linear_mass_kg_per_m"), m)?,
        None => rho * area_m2,
    };
    Ok(Section {
        name: if s.name.is_empty() {
            format!("section {}", i + 1)
        } else {
            s.name.clone()
        },
        top_md_m,
        length_m,
        od_m: od,
        polar_moment_m4,
        area_m2,
        outer_radius_m,
        shear_modulus_pa: g,
        density_kg_m3: rho,
        linear_mass_kg_per_m,
    })
}
