//! The validated analysis: an input that passed the checks of its keys ([`crate::spec`]), the
//! physical guards ([`crate::validation::guards`]) and, when it has one, the validation of its
//! tolerance study ([`crate::tolerance`]). Its fields are private: the only ways to get one are
//! [`Analysis::try_from`] an [`InputSpec`], [`Analysis::from_toml`] and the few derivations below
//! that keep every invariant.
//!
//! Module order (each uses only those before it): [`crate::problems`] → [`crate::keys`] →
//! [`crate::validation`], [`crate::tolerance`] → [`crate::spec`] → this module → [`crate::driver`].

use crate::deviations::Deviations;
use crate::faults::Faults;
use crate::geometry::GearPair;
use crate::lead::LeadModifications;
use crate::mesh_cycle::Sweep;
use crate::model::{ModelSettings, PreparedPair, Warning};
use crate::problems::InputError;
use crate::spec::{parse_toml, CheckedInput, InputSpec};
use crate::tolerance::ToleranceStudy;

/// A validated analysis: the gear pair, settings, deviations, load and sweep, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pair: GearPair,
    settings: ModelSettings,
    deviations: Deviations,
    torque: f64,
    sweep: Sweep,
    tolerance: Option<ToleranceStudy>,
    faults: Faults,
    lead: LeadModifications,
}

impl TryFrom<&InputSpec> for Analysis {
    type Error = InputError;

    /// Validates everything, reporting every problem at once.
    fn try_from(spec: &InputSpec) -> Result<Self, InputError> {
        let CheckedInput {
            pair,
            settings,
            deviations,
            torque,
            sweep,
            faults,
            lead,
        } = spec.check()?;
        let mut analysis = Analysis {
            pair,
            settings,
            deviations,
            torque,
            sweep,
            tolerance: None,
            faults,
            lead,
        };
        // Physical guards on the validated pair and its prepared compliances.
        let problems = crate::validation::guards::check_analysis(
            &analysis.pair,
            &analysis.deviations,
            analysis.torque,
            || analysis.prepare(),
        );
        if !problems.is_empty() {
            return Err(InputError { problems });
        }
        if let Some(t) = &spec.tolerance {
            analysis.tolerance = Some(
                ToleranceStudy::new(t, &analysis.pair, &analysis.deviations, &analysis.sweep)
                    .map_err(|problems| InputError { problems })?,
            );
        }
        Ok(analysis)
    }
}

impl Analysis {
    /// Parses and validates TOML text.
    pub fn from_toml(text: &str) -> Result<Self, InputError> {
        Self::try_from(&parse_toml(text)?)
    }

    /// The gear pair and its kinematics.
    pub fn pair(&self) -> &GearPair {
        &self.pair
    }

    /// The model settings.
    pub fn settings(&self) -> &ModelSettings {
        &self.settings
    }

    /// The deviations (profile, per tooth, runout).
    pub fn deviations(&self) -> &Deviations {
        &self.deviations
    }

    /// Torque on the pinion T0 (N·m).
    pub fn torque(&self) -> f64 {
        self.torque
    }

    /// The positions.
    pub fn sweep(&self) -> &Sweep {
        &self.sweep
    }

    /// The Monte Carlo tolerance study over the deviations, when `[tolerance]` is given.
    pub fn tolerance(&self) -> Option<&ToleranceStudy> {
        self.tolerance.as_ref()
    }

    /// Faults on individual teeth (docs/model.md §19); empty for healthy gears.
    pub fn faults(&self) -> &Faults {
        &self.faults
    }

    /// Lead modifications and misalignment (docs/model.md §22.5); empty by default.
    pub fn lead(&self) -> &LeadModifications {
        &self.lead
    }

    /// ISO 6336-1:2019 method C K_Hβ of this pair ([`crate::iso6336::face_load_factor_c`]): the
    /// misalignment as f_ma, B2 from the lead modifications of either gear.
    pub fn iso_face_load_factor(&self) -> crate::iso6336::FaceLoadFactorC {
        let (p, g) = (self.lead.pinion(), self.lead.gear());
        crate::iso6336::face_load_factor_c(
            &self.pair,
            self.torque,
            self.lead.misalignment(),
            p.crowning > 0.0 || g.crowning > 0.0,
            p.end_relief > 0.0 || g.end_relief > 0.0,
        )
    }

    /// The healthy twin: the same analysis with every tooth fault removed. Still valid: the
    /// faults only add to what the checks accepted (the input without its `crack`, `spall` and
    /// `broken_tooth` tables validates to the same analysis, tested).
    pub fn without_faults(&self) -> Analysis {
        Analysis {
            faults: Faults::default(),
            ..self.clone()
        }
    }

    /// Prepares the pair (geometry-only work, done once).
    pub fn prepare(&self) -> PreparedPair {
        PreparedPair::new(self.pair.clone(), self.settings)
            .with_faults(&self.faults)
            .with_lead(&self.lead)
    }

    /// Transmitted force F = T0/R_bp (N).
    pub fn force(&self) -> f64 {
        self.pair.mesh_force(self.torque)
    }

    /// Warnings about the accepted input that the caller should surface (backlash, a relief
    /// longer than the active profile: [`crate::validation::input_warnings`]). The single-pair
    /// deflection warning needs the prepared pair: [`Analysis::check_warnings`] adds it.
    pub fn input_warnings(&self) -> Vec<Warning> {
        crate::validation::input_warnings(&self.pair, &self.deviations)
    }

    /// Every warning known before solving (the prepared pair's, the input's and the guards'
    /// load and contact-law warnings): what `gearmesh check` reports and every run starts from.
    pub fn check_warnings(&self, prepared: &PreparedPair) -> Vec<Warning> {
        let mut w = prepared.warnings().to_vec();
        w.extend(self.input_warnings());
        w.extend(crate::validation::guards::deflection_warning(
            self.torque,
            prepared,
        ));
        w.extend(crate::validation::guards::weber_warning(
            self.torque,
            prepared,
        ));
        w
    }
}
