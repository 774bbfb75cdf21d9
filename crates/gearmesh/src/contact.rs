//! The numbers of one contact that the tooth models compute and the position pipeline
//! transforms (docs/model.md §3–§4, §19, §22): kept apart from [`crate::model`] and
//! [`crate::faults`] so that both use them and neither imports the other.

use crate::stiffness::beam::BeamCompliance;

/// Compliances of one tooth at one contact point (m/N): the beam terms of §3 (Eqs. 1–3) and the
/// fillet foundation of §4 (Eq. 5).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct ToothCompliance {
    /// Bending, shear, axial.
    pub beam: BeamCompliance,
    /// Fillet-foundation, Eq. (5).
    pub fillet: f64,
}

impl ToothCompliance {
    /// Beam plus fillet.
    pub fn total(&self) -> f64 {
        self.beam.total() + self.fillet
    }

    /// Every term × `factor` (a face slice of width w is W/w times as compliant as the whole
    /// face, docs/model.md §22.2).
    pub fn scaled(self, factor: f64) -> Self {
        Self {
            beam: BeamCompliance {
                bending: self.beam.bending * factor,
                shear: self.beam.shear * factor,
                axial: self.beam.axial * factor,
            },
            fillet: self.fillet * factor,
        }
    }
}
