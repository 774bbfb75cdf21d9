//! Contact compliance, Eq. (4): δ_h = C_h F^κ (MODEL.md §6).

/// Linear or nonlinear Hertzian contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// δ = C_h F^0.9 with C_h = 1.275/(0.9 E^0.9 W^0.8) (the paper's choice, default).
    #[default]
    Nonlinear,
    /// δ = C_h F with C_h = 2[(1−ν_p²)/E_p + (1−ν_g²)/E_g]/(πW) = 4(1−ν²)/(πEW) for equal materials.
    Linear,
}

/// The contact law δ_h = C_h F^κ of one tooth pair.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactLaw {
    /// C_h (m/N^κ).
    pub c_h: f64,
    /// κ (1 or 0.9).
    pub kappa: f64,
}

impl ContactLaw {
    /// The law for two materials (E_p, ν_p), (E_g, ν_g) and face width W; for the nonlinear law
    /// the equivalent modulus E = 2 E_p E_g/(E_p + E_g) is used.
    pub fn new(model: ContactModel, e_p: f64, nu_p: f64, e_g: f64, nu_g: f64, w: f64) -> Self {
        match model {
            ContactModel::Linear => Self {
                c_h: 2.0 * ((1.0 - nu_p * nu_p) / e_p + (1.0 - nu_g * nu_g) / e_g)
                    / (std::f64::consts::PI * w),
                kappa: 1.0,
            },
            ContactModel::Nonlinear => {
                let e = 2.0 * e_p * e_g / (e_p + e_g);
                Self {
                    c_h: 1.275 / (0.9 * e.powf(0.9) * w.powf(0.8)),
                    kappa: 0.9,
                }
            }
        }
    }

    /// Contact deflection δ_h = C_h F^κ for F ≥ 0 (m).
    #[inline]
    pub fn deflection(&self, force: f64) -> f64 {
        if self.kappa == 1.0 {
            self.c_h * force
        } else {
            self.c_h * force.max(0.0).powf(self.kappa)
        }
    }

    /// Secant compliance δ_h/F = C_h F^(κ−1) (m/N); None for F = 0 with κ < 1 (infinite).
    pub fn secant_compliance(&self, force: f64) -> Option<f64> {
        self.deflection_and_secant(force).1
    }

    /// The deflection C_h F^κ and the secant compliance δ_h/F together, from one power.
    #[inline]
    pub fn deflection_and_secant(&self, force: f64) -> (f64, Option<f64>) {
        let d = self.deflection(force);
        let secant = if self.kappa == 1.0 {
            Some(self.c_h)
        } else {
            (force > 0.0).then(|| d / force)
        };
        (d, secant)
    }
}
