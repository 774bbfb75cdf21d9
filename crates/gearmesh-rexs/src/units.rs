//! The units of REXS attributes as files state them (the unit names of the REXS database model,
//! 1.0 to 1.5: `mm`, `mum`, `deg`, `°`, `N / mm^2`, `MPa`, `N m`, `1 / min`, `none`, …),
//! converted to gearmesh's input units (mm, µm, degrees, MPa, N·m, rpm).

/// What an attribute measures, with gearmesh's unit for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A length, in mm.
    Length,
    /// An angle, in degrees.
    Angle,
    /// A modulus of elasticity, in MPa (N/mm²).
    Stress,
    /// A torque, in N·m.
    Torque,
    /// A rotational speed, in rpm.
    Speed,
    /// A dimensionless number (`none`, empty).
    Ratio,
    /// A percentage (%).
    Percent,
}

impl Quantity {
    /// gearmesh's unit, for messages.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Length => "mm",
            Self::Angle => "deg",
            Self::Stress => "MPa",
            Self::Torque => "N m",
            Self::Speed => "1 / min",
            Self::Ratio => "none",
            Self::Percent => "%",
        }
    }
}

/// The factor that turns a value in `unit` into gearmesh's unit of `q`, or `None` when the unit
/// is not one of `q`. An empty unit is taken as gearmesh's (the REXS model unit of every
/// attribute read here); the caller notes it for lengths and angles.
pub fn factor(unit: &str, q: Quantity) -> Option<f64> {
    let u: String = unit.chars().filter(|c| !c.is_whitespace()).collect();
    let u = u.as_str();
    if u.is_empty() {
        return Some(1.0);
    }
    match q {
        Quantity::Length => match u {
            "mm" => Some(1.0),
            "m" => Some(1e3),
            "cm" => Some(10.0),
            "mum" | "µm" | "um" | "μm" => Some(1e-3),
            _ => None,
        },
        Quantity::Angle => match u {
            "deg" | "°" => Some(1.0),
            "rad" => Some(180.0 / std::f64::consts::PI),
            _ => None,
        },
        Quantity::Stress => match u {
            "N/mm^2" | "MPa" | "N/mm2" => Some(1.0),
            "GPa" | "kN/mm^2" => Some(1e3),
            "Pa" | "N/m^2" => Some(1e-6),
            _ => None,
        },
        Quantity::Torque => match u {
            "Nm" => Some(1.0),
            "Nmm" => Some(1e-3),
            "kNm" => Some(1e3),
            _ => None,
        },
        Quantity::Speed => match u {
            "1/min" | "rpm" | "min^-1" => Some(1.0),
            "1/s" | "Hz" => Some(60.0),
            "rad/s" => Some(60.0 / (2.0 * std::f64::consts::PI)),
            _ => None,
        },
        Quantity::Ratio => match u {
            "none" | "-" | "1" => Some(1.0),
            _ => None,
        },
        Quantity::Percent => (u == "%").then_some(1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_of_the_rexs_model_convert() {
        assert_eq!(factor("mm", Quantity::Length), Some(1.0));
        assert_eq!(factor("mum", Quantity::Length), Some(1e-3));
        assert_eq!(factor("°", Quantity::Angle), Some(1.0));
        assert_eq!(factor("N / mm^2", Quantity::Stress), Some(1.0));
        assert_eq!(factor("N m", Quantity::Torque), Some(1.0));
        assert_eq!(factor("1 / min", Quantity::Speed), Some(1.0));
        assert!(
            (factor("rad", Quantity::Angle).unwrap() * std::f64::consts::PI - 180.0).abs() < 1e-12
        );
        assert_eq!(factor("none", Quantity::Ratio), Some(1.0));
        assert_eq!(factor("mm", Quantity::Angle), None);
        assert_eq!(factor("inch", Quantity::Length), None);
    }
}
