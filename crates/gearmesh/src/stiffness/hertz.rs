//! Contact laws: the approach δ of the two flanks under a contact force F (docs/model.md §6).
//!
//! The equilibrium solver sees a law only through the [`ContactLaw`] trait (deflection, slope,
//! inverse); the paper's power law δ = C_h F^κ is one implementation ([`PowerLaw`]), and its
//! special cases (κ = 1, κ = 0.9) live inside it, not in the solver.

/// A monotone contact law δ(F) for F ≥ 0 with δ(0) = 0, seen by the solver.
///
/// The solver works in the contact deflection z = δ(F) (so an infinite slope of F^κ at F = 0 never
/// enters its Jacobian) and needs the inverse F(z), odd-extended to z < 0 so that Newton steps may
/// cross zero: F(−z) = −F(z).
pub trait ContactLaw: Copy + PartialEq + Send + Sync + std::fmt::Debug {
    /// δ(F) (m) for F ≥ 0; negative F is treated as 0.
    fn deflection(&self, force: f64) -> f64;
    /// dδ/dF (m/N) at F > 0 (may be infinite at F = 0).
    fn slope(&self, force: f64) -> f64;
    /// The inverse F(z) (N), odd-extended below zero, and its derivative dF/dz (N/m).
    fn force(&self, z: f64) -> (f64, f64);
    /// dδ/dF at F > 0 when δ(F) is already known (a law may save a power here).
    fn slope_with_deflection(&self, force: f64, _deflection: f64) -> f64 {
        self.slope(force)
    }
    /// Secant compliance δ(F)/F (m/N) for a representative share F > 0, used for the start of the
    /// solve (the exact compliance for a linear law).
    fn secant(&self, force: f64) -> f64 {
        self.deflection(force) / force
    }
    /// The secant compliance δ/F (m/N) at F from the deflection δ = δ(F) already evaluated;
    /// None at F = 0 (infinite for a law with an infinite initial slope).
    fn secant_from(&self, force: f64, deflection: f64) -> Option<f64> {
        (force > 0.0).then(|| deflection / force)
    }
}

/// Linear or nonlinear Hertzian contact (setting `model.contact`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactModel {
    /// δ = C_h F^0.9 with C_h = 1.275/(0.9 E^0.9 W^0.8) (the paper's choice, default).
    #[default]
    Nonlinear,
    /// δ = C_h F with C_h = 2[(1−ν_p²)/E_p + (1−ν_g²)/E_g]/(πW) = 4(1−ν²)/(πEW) for equal materials.
    Linear,
    /// The plane-strain line-contact approach of Weber & Banaschek (1953) measured to each tooth's
    /// centre line ([`WeberLaw`], docs/model.md §23): depends on the contact half-width and on the
    /// distances from the contact to the two centre lines; per unit face width.
    Weber,
}

use crate::numerics::power::{pow_09, pow_10_9};

/// How the power is evaluated: the exponents the engine uses have cheaper forms than `powf`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
enum Exponent {
    /// κ = 1.
    One,
    /// κ = 0.9: δ ∝ F^0.9 by [`pow_09`]; F = a^(10/9) by [`pow_10_9`].
    NineTenths,
    /// Any other κ ∈ (0, 1).
    General,
}

/// The power law δ_h = C_h F^κ of Eq. (4) (docs/model.md §6): κ = 0.9 (nonlinear, the paper's
/// default) or κ = 1 (linear).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PowerLaw {
    /// C_h (m/N^κ).
    pub c_h: f64,
    /// κ ∈ (0, 1].
    pub kappa: f64,
    #[serde(skip)]
    exponent: Exponent,
}

impl PowerLaw {
    /// δ = c_h F^κ for any κ ∈ (0, 1].
    pub fn with_exponent(c_h: f64, kappa: f64) -> Self {
        let exponent = if kappa == 1.0 {
            Exponent::One
        } else if kappa == 0.9 {
            Exponent::NineTenths
        } else {
            Exponent::General
        };
        Self {
            c_h,
            kappa,
            exponent,
        }
    }

    /// The law for two materials (E_p, ν_p), (E_g, ν_g) and face width W. Linear:
    /// C_h = 2[(1−ν_p²)/E_p + (1−ν_g²)/E_g]/(πW). Nonlinear: C_h = 1.275/(0.9 E^0.9 W^0.8) with the
    /// equivalent modulus E = 2 E_p E_g/(E_p + E_g) (docs/model.md §6).
    /// [`ContactModel::Weber`] is not a power law: it gets the linear law here (its
    /// small-force limit has no finite C_h); use [`WeberLaw`] for it.
    pub fn new(model: ContactModel, e_p: f64, nu_p: f64, e_g: f64, nu_g: f64, w: f64) -> Self {
        match model {
            ContactModel::Linear | ContactModel::Weber => Self::with_exponent(
                2.0 * ((1.0 - nu_p * nu_p) / e_p + (1.0 - nu_g * nu_g) / e_g)
                    / (std::f64::consts::PI * w),
                1.0,
            ),
            ContactModel::Nonlinear => {
                let e = 2.0 * e_p * e_g / (e_p + e_g);
                Self::with_exponent(1.275 / (0.9 * e.powf(0.9) * w.powf(0.8)), 0.9)
            }
        }
    }

    /// F^κ; κ = 0.9 by [`pow_09`] (tables and a short series, within 3 ulps of `powf`).
    #[inline]
    fn pow_kappa(&self, f: f64) -> f64 {
        match self.exponent {
            Exponent::One => f,
            Exponent::NineTenths => pow_09(f),
            Exponent::General => f.powf(self.kappa),
        }
    }

    /// The law λ δ(λ F): a contact whose force is λ times its share F of the transmitted force
    /// and whose approach is seen λ times smaller (docs/model.md §23.2): c_h λ^(1+κ).
    pub fn scaled(&self, lambda: f64) -> Self {
        Self::with_exponent(self.c_h * lambda.powf(1.0 + self.kappa), self.kappa)
    }

    /// Secant compliance δ_h/F = C_h F^(κ−1) (m/N); None for F = 0 with κ < 1 (infinite).
    pub fn secant_compliance(&self, force: f64) -> Option<f64> {
        self.deflection_and_secant(force).1
    }

    /// The deflection C_h F^κ and the secant compliance δ_h/F together, from one power.
    #[inline]
    pub fn deflection_and_secant(&self, force: f64) -> (f64, Option<f64>) {
        let d = self.deflection(force);
        let secant = match self.exponent {
            Exponent::One => Some(self.c_h),
            _ => (force > 0.0).then(|| d / force),
        };
        (d, secant)
    }
}

impl ContactLaw for PowerLaw {
    #[inline]
    fn deflection(&self, force: f64) -> f64 {
        self.c_h * self.pow_kappa(force.max(0.0))
    }

    #[inline]
    fn slope(&self, force: f64) -> f64 {
        match self.exponent {
            Exponent::One => self.c_h,
            Exponent::NineTenths => 0.9 * self.c_h * pow_09(force) / force,
            Exponent::General => self.kappa * self.c_h * force.powf(self.kappa - 1.0),
        }
    }

    #[inline]
    fn force(&self, z: f64) -> (f64, f64) {
        let a = z.abs() / self.c_h;
        match self.exponent {
            Exponent::One => (z / self.c_h, 1.0 / self.c_h),
            _ if a == 0.0 => (0.0, 0.0),
            Exponent::NineTenths => {
                let f = pow_10_9(a);
                (f.copysign(z), 10.0 / 9.0 * f / a / self.c_h)
            }
            Exponent::General => {
                let p = 1.0 / self.kappa;
                let f = a.powf(p);
                (f.copysign(z), p * f / a / self.c_h)
            }
        }
    }

    #[inline]
    fn slope_with_deflection(&self, force: f64, deflection: f64) -> f64 {
        match self.exponent {
            Exponent::One => self.c_h,
            _ => self.kappa * deflection / force,
        }
    }

    #[inline]
    fn secant(&self, force: f64) -> f64 {
        match self.exponent {
            Exponent::One => self.c_h,
            Exponent::NineTenths => self.c_h * pow_09(force) / force,
            Exponent::General => self.c_h * force.powf(self.kappa - 1.0),
        }
    }

    #[inline]
    fn secant_from(&self, force: f64, deflection: f64) -> Option<f64> {
        match self.exponent {
            Exponent::One => Some(self.c_h),
            _ => (force > 0.0).then(|| deflection / force),
        }
    }
}

/// One body of a Weber contact: c = 2(1 − ν²)/(π E W) and the constant ln(2h) − ν/(2(1 − ν)).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
struct WeberBody {
    c: f64,
    log_term: f64,
}

/// The Weber–Banaschek approach of two elastic cylinders in plane-strain line contact, each
/// measured from the contact to its tooth's centre line (Weber & Banaschek 1953; in English in
/// Cornell 1981, Eq. 12; docs/model.md §23):
///
/// δ = Σ_i 2 q (1 − ν_i²)/(π E_i) · [ln(2 h_i / b) − ν_i / (2(1 − ν_i))],
/// q = F/W, b = sqrt(4 q R / (π E*)) (Hertz half-width), 1/R = 1/ρ_p + 1/ρ_g,
/// 1/E* = (1 − ν_p²)/E_p + (1 − ν_g²)/E_g,
///
/// with h_i the distance from the contact point to the centre line of tooth i along the line of
/// action. Written as δ(F) = F (A − B ln F): B = ½ Σ c_i, A = Σ c_i [ln(2 h_i) − ν_i/(2(1 − ν_i))
/// − ½ ln β], β = 4R/(π E* W), c_i = 2(1 − ν_i²)/(π E_i W). Per unit length: the same line load q
/// on any width gives the same δ, so the law is consistent under face slicing. The formula needs
/// b < h_i (a slope dδ/dF > 0 requires ln(2h/b) > ½ + ν/(2(1−ν))); above the force where
/// b = h_min/2 the law continues with its tangent there (C¹, monotone) and
/// [`WeberLaw::half_width`] lets the caller warn.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WeberLaw {
    a: f64,
    b: f64,
    /// β = b²/F (m²/N).
    beta: f64,
    /// Above this force the tangent continuation holds (N).
    f_cap: f64,
    /// δ and dδ/dF at f_cap.
    d_cap: f64,
    k_cap: f64,
}

impl WeberLaw {
    /// The law at one contact: moduli and Poisson ratios of pinion and gear, face width `w`
    /// (of this contact), radii of curvature ρ_p, ρ_g of the two flanks at the contact (ρ < 0 for
    /// a concave flank: the ring of an internal pair, 1/ρ = 1/ρ_p + 1/ρ_g) and the
    /// distances h_p, h_g from the contact to the two tooth centre lines along the line of
    /// action (all SI).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        (e_p, nu_p): (f64, f64),
        (e_g, nu_g): (f64, f64),
        w: f64,
        (rho_p, rho_g): (f64, f64),
        (h_p, h_g): (f64, f64),
    ) -> Self {
        let r = rho_p * rho_g / (rho_p + rho_g);
        let e_star = 1.0 / ((1.0 - nu_p * nu_p) / e_p + (1.0 - nu_g * nu_g) / e_g);
        let beta = 4.0 * r / (std::f64::consts::PI * e_star * w);
        let body = |e: f64, nu: f64, h: f64| WeberBody {
            c: 2.0 * (1.0 - nu * nu) / (std::f64::consts::PI * e * w),
            log_term: (2.0 * h).ln() - nu / (2.0 * (1.0 - nu)),
        };
        let (p, g) = (body(e_p, nu_p, h_p), body(e_g, nu_g, h_g));
        let half_ln_beta = 0.5 * beta.ln();
        let a = p.c * (p.log_term - half_ln_beta) + g.c * (g.log_term - half_ln_beta);
        let b = 0.5 * (p.c + g.c);
        // b_hertz = h_min/2 ⇔ β F = h_min²/4.
        let h_min = h_p.min(h_g);
        let f_cap = h_min * h_min / (4.0 * beta);
        let mut law = Self {
            a,
            b,
            beta,
            f_cap,
            d_cap: 0.0,
            k_cap: 0.0,
        };
        law.d_cap = law.raw_deflection(f_cap);
        law.k_cap = law.raw_slope(f_cap);
        law
    }

    #[inline]
    fn raw_deflection(&self, f: f64) -> f64 {
        f * (self.a - self.b * f.ln())
    }

    #[inline]
    fn raw_slope(&self, f: f64) -> f64 {
        self.a - self.b * (1.0 + f.ln())
    }

    /// The law λ δ(λ F) (see [`PowerLaw::scaled`]): again of the form F (A′ − B′ ln F) with
    /// A′ = λ²(A − B ln λ), B′ = λ² B, β′ = λ β, and the continuation at f_cap/λ.
    pub fn scaled(&self, lambda: f64) -> Self {
        let l2 = lambda * lambda;
        Self {
            a: l2 * (self.a - self.b * lambda.ln()),
            b: l2 * self.b,
            beta: lambda * self.beta,
            f_cap: self.f_cap / lambda,
            d_cap: lambda * self.d_cap,
            k_cap: l2 * self.k_cap,
        }
    }

    /// Hertz half-width b = sqrt(β F) of the contact at force F (m).
    pub fn half_width(&self, force: f64) -> f64 {
        (self.beta * force.max(0.0)).sqrt()
    }

    /// The force above which the tangent continuation is used (b = h_min/2) (N).
    pub fn validity_force(&self) -> f64 {
        self.f_cap
    }

    /// F(z) for z ≥ 0 by Newton's method on δ(F) = z (δ is concave and increasing: from a start
    /// above the root the iterates decrease monotonically to it).
    fn inverse(&self, z: f64) -> f64 {
        if z >= self.d_cap {
            return self.f_cap + (z - self.d_cap) / self.k_cap;
        }
        // Start from the fixed point F = z/(A − B ln F) after two steps from F = f_cap: above the
        // root because δ is concave.
        let mut f = self.f_cap;
        for _ in 0..2 {
            f = (z / (self.a - self.b * f.ln())).min(self.f_cap);
        }
        for _ in 0..60 {
            let step = (self.raw_deflection(f) - z) / self.raw_slope(f);
            let next = f - step;
            let next = if next <= 0.0 { 0.5 * f } else { next };
            if (next - f).abs() <= 4.0 * f64::EPSILON * next {
                return next;
            }
            f = next;
        }
        f
    }
}

impl ContactLaw for WeberLaw {
    #[inline]
    fn deflection(&self, force: f64) -> f64 {
        if force <= 0.0 {
            0.0
        } else if force >= self.f_cap {
            self.d_cap + self.k_cap * (force - self.f_cap)
        } else {
            self.raw_deflection(force)
        }
    }

    #[inline]
    fn slope(&self, force: f64) -> f64 {
        if force <= 0.0 {
            f64::INFINITY
        } else if force >= self.f_cap {
            self.k_cap
        } else {
            self.raw_slope(force)
        }
    }

    #[inline]
    fn force(&self, z: f64) -> (f64, f64) {
        if z == 0.0 {
            return (0.0, 0.0);
        }
        let f = self.inverse(z.abs());
        (f.copysign(z), 1.0 / self.slope(f))
    }
}

/// The contact law of one contact: the paper's power law or the Weber–Banaschek law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Law {
    /// δ = C_h F^κ (docs/model.md §6).
    Power(PowerLaw),
    /// Weber–Banaschek plane-strain line contact (docs/model.md §23).
    Weber(WeberLaw),
}

impl Law {
    /// The law λ δ(λ F) of a contact outside the path (docs/model.md §23.2).
    pub fn scaled(&self, lambda: f64) -> Self {
        if lambda == 1.0 {
            return *self;
        }
        match self {
            Law::Power(p) => Law::Power(p.scaled(lambda)),
            Law::Weber(w) => Law::Weber(w.scaled(lambda)),
        }
    }

    /// The deflection δ(F) and the secant compliance δ/F (None at F = 0 when it is infinite).
    #[inline]
    pub fn deflection_and_secant(&self, force: f64) -> (f64, Option<f64>) {
        match self {
            Law::Power(p) => p.deflection_and_secant(force),
            Law::Weber(w) => {
                let d = w.deflection(force);
                (d, (force > 0.0).then(|| d / force))
            }
        }
    }
}

impl ContactLaw for Law {
    #[inline]
    fn deflection(&self, force: f64) -> f64 {
        match self {
            Law::Power(p) => p.deflection(force),
            Law::Weber(w) => w.deflection(force),
        }
    }
    #[inline]
    fn slope(&self, force: f64) -> f64 {
        match self {
            Law::Power(p) => p.slope(force),
            Law::Weber(w) => w.slope(force),
        }
    }
    #[inline]
    fn force(&self, z: f64) -> (f64, f64) {
        match self {
            Law::Power(p) => p.force(z),
            Law::Weber(w) => w.force(z),
        }
    }
    #[inline]
    fn slope_with_deflection(&self, force: f64, deflection: f64) -> f64 {
        match self {
            Law::Power(p) => p.slope_with_deflection(force, deflection),
            Law::Weber(w) => w.slope(force),
        }
    }
    #[inline]
    fn secant(&self, force: f64) -> f64 {
        match self {
            Law::Power(p) => p.secant(force),
            Law::Weber(w) => w.secant(force),
        }
    }
    #[inline]
    fn secant_from(&self, force: f64, deflection: f64) -> Option<f64> {
        match self {
            Law::Power(p) => p.secant_from(force, deflection),
            Law::Weber(w) => w.secant_from(force, deflection),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand calculation at the pitch point of the Table 1 pair (m = 1 mm, z = 40/40, α = 20°,
    /// W = 20 mm, E = 206.8 GPa, ν = 0.3) under F = 2128.36 N (T0 = 40 N·m):
    /// ρ_p = ρ_g = R_b tan α = 6.840403 mm, R = 3.420201 mm, q = 106418 N/m,
    /// E* = E/(2(1−ν²)) = 113.626 GPa, b = sqrt(4qR/(πE*)) = 6.3863e-5 m (0.064 mm, as the FE
    /// README says); h = 0.824443 mm on both teeth (r sin ψ = 20 sin(π/80) = 0.785196 mm over cos α1,
    /// α1 = α − ψ = 0.309796 rad);
    /// 2q(1−ν²)/(πE) = 2.98117e-7 m, ln(2h/b) = 3.25112, ν/(2(1−ν)) = 0.214286,
    /// δ = 2 × 2.98117e-7 × (3.25112 − 0.214286) = 1.81066e-6 m.
    #[test]
    fn weber_at_the_pitch_point_against_a_hand_calculation() {
        let (e, nu, w) = (206.8e9, 0.3, 0.02);
        let rho = 6.840403e-3;
        let h = 0.824_443e-3;
        let law = WeberLaw::new((e, nu), (e, nu), w, (rho, rho), (h, h));
        let f = 2128.36;
        assert!((law.half_width(f) - 6.3863e-5).abs() < 1e-4 * 6.3863e-5);
        let d = law.deflection(f);
        assert!((d - 1.81066e-6).abs() < 1e-5 * 1.81066e-6, "{d}");
        // Per unit length: half the force on half the width gives the same approach.
        let half = WeberLaw::new((e, nu), (e, nu), w / 2.0, (rho, rho), (h, h));
        assert!((half.deflection(f / 2.0) - d).abs() < 1e-14 * d);
    }

    #[test]
    fn weber_inverse_slope_and_continuation() {
        let (e, nu) = (206.8e9, 0.3);
        let law = WeberLaw::new((e, nu), (2.0e11, 0.28), 0.02, (6e-3, 9e-3), (8e-4, 9e-4));
        let cap = law.validity_force();
        for f in [1e-6, 0.3, 35.0, 2.1e3, 0.999 * cap, cap, 3.0 * cap] {
            let z = law.deflection(f);
            let (back, dfdz) = law.force(z);
            assert!((back - f).abs() <= 1e-12 * f, "{back} vs {f}");
            assert!((dfdz * law.slope(f) - 1.0).abs() < 1e-12);
            assert_eq!(law.force(-z).0, -back);
        }
        // C¹ at the cap and increasing.
        let (lo, hi) = (law.slope(cap * (1.0 - 1e-9)), law.slope(cap * (1.0 + 1e-9)));
        assert!((lo - hi).abs() < 1e-6 * hi && hi > 0.0);
        // b = h_min/2 at the cap.
        assert!((law.half_width(cap) - 4e-4).abs() < 1e-12);
        // Scaling: λ δ(λ F) for both kinds of law.
        let lambda = 1.013;
        let ws = law.scaled(lambda);
        let p = PowerLaw::with_exponent(2.3e-9, 0.9);
        let ps = p.scaled(lambda);
        for f in [0.3, 35.0, 2.1e3, 2.0 * cap] {
            let want = lambda * law.deflection(lambda * f);
            assert!((ws.deflection(f) - want).abs() <= 1e-12 * want);
            let want = lambda * p.deflection(lambda * f);
            assert!((ps.deflection(f) - want).abs() <= 1e-12 * want);
        }
    }

    #[test]
    fn inverse_and_slopes_agree_with_the_law() {
        for kappa in [1.0, 0.9, 0.75] {
            let law = PowerLaw::with_exponent(2.3e-9, kappa);
            for f in [1e-3, 0.7, 35.0, 2.1e3] {
                let z = law.deflection(f);
                let (back, dfdz) = law.force(z);
                assert!((back - f).abs() <= 1e-13 * f, "κ = {kappa}: {back} vs {f}");
                // dF/dz is the reciprocal of dδ/dF.
                assert!((dfdz * law.slope(f) - 1.0).abs() < 1e-12);
                let (neg, _) = law.force(-z);
                assert_eq!(neg, -back);
                assert!((law.secant(f) - z / f).abs() <= 1e-13 * z / f);
            }
        }
    }
}
