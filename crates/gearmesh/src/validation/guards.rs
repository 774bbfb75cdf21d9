//! Physical guards: checks on a validated pair and its prepared compliances that refuse answers
//! no real gear can have (rules, bounds and sources in `docs/model.md §20`).
//!
//! * **Material**: Young's modulus within the range of engineering gear materials
//!   ([`MODULUS_RANGE_MPA`]), which catches GPa or Pa typed into the MPa field.
//! * **Deviations**: every deviation (tip relief, harmonic profile error, tabulated deviation,
//!   of the gear and of every per-tooth override; pitch deviations, runout and the depth of a
//!   spall where they are read) at most [`MAX_DEVIATION_MODULE`]·m.
//! * **Compliances**: every fitted compliance along the path of contact (bending, shear, axial,
//!   fillet-foundation of each tooth; the coupling of adjacent pairs) finite and positive, and
//!   the structural compliance matrix of two adjacent pairs positive definite; outside its fitted
//!   range a fit that fails this is refused with the reason and the alternative.
//! * **Stiffness bound**: the single-pair stiffness at the pitch point within a factor
//!   [`STIFFNESS_FACTOR`] of ISO 6336-1 method B's c′·b.
//! * **Load**: the single-pair deflection F/K₁ at most [`MAX_DEFLECTION_MODULE`]·m (refused) and a
//!   warning above [`WARN_DEFLECTION_MODULE`]·m, which catches N·mm typed as N·m.
//!
//! [`check_analysis`] runs them all and is called by `TryFrom<&InputSpec> for Analysis`, so every
//! accepted analysis passed them; they take the pieces they check (pair, deviations, torque) and use
//! only the public methods of [`PreparedPair`].

use crate::deviations::Deviations;
use crate::geometry::{GearPair, Side};
use crate::model::PreparedPair;
use crate::problems::InputProblem;
use crate::problems::Warning;
use crate::stiffness::fits;
use crate::stiffness::foundation::FilletModel;

/// Young's modulus of engineering gear materials (MPa): from unfilled polymers (UHMWPE 0.69 GPa,
/// HDPE 1.08 GPa, nylon and acetal 2–3.5 GPa: Callister & Rethwisch, *Materials Science and
/// Engineering*, Appendix B, Table B.2) to tungsten carbide (450–650 GPa: Ashby & Jones,
/// *Engineering Materials 1*, Table 3.1), with margin: [500 MPa, 1.2·10⁶ MPa]. Outside it the
/// value is almost surely a unit mistake (206.8 is steel in GPa). Refused below: PTFE
/// (0.40–0.55 GPa) and LDPE, which are not gear materials.
pub const MODULUS_RANGE_MPA: (f64, f64) = (500.0, 1.2e6);

/// Largest deviation of a flank from the involute, as a fraction of the module. Half the module
/// is half the addendum of a standard tooth (h_a = m) and more than ten times the total profile
/// deviation F_α of the coarsest ISO 1328-1:2013 accuracy class for the usual sizes; a tip relief
/// or profile error beyond it no longer describes the involute tooth the model is built on.
pub const MAX_DEVIATION_MODULE: f64 = 0.5;

/// Allowed ratio between the model's single-pair stiffness at the pitch point and ISO 6336-1
/// method B's single stiffness c′·b (solid discs, steel scaled by E/E_st, without the low-load
/// factor): 1/5 … 5. For the paper's and the shipped example designs the ratio is 0.45–0.85 (the
/// model is below ISO's solid-disc value, as the paper's Fig. 12 comparison shows; thin rims
/// lower it further, ISO's C_R ≥ 0.6 at the thinnest rims it covers), so a factor 5 accepts
/// physical designs and refuses fits extrapolated to nonsense (the reported z = 400 gear on a
/// 6 mm bore: 0.03, i.e. 33× below).
pub const STIFFNESS_FACTOR: f64 = 5.0;

/// Largest single-pair deflection F/K₁ at the pitch point, as a fraction of the module (refused
/// above). At the root-bending endurance limit of case-hardened steel (σ_F,lim ≈ 500 MPa, ISO
/// 6336-5) with Y_F·Y_S ≈ 4.4 a tooth carries F_t/b ≈ 114·m N/mm (m in mm), which a steel mesh of
/// c_γα ≈ 20 N/(mm·µm) deflects by ≈ 0.006·m: 0.2·m is ≈ 35 times that, beyond any load the
/// teeth survive, and is what N·mm typed as N·m gives (1000× the load).
pub const MAX_DEFLECTION_MODULE: f64 = 0.2;

/// Single-pair deflection above which a warning is raised (≈ 3.5× the endurance-limit
/// deflection of steel; polymer gears reach it at their normal loads).
pub const WARN_DEFLECTION_MODULE: f64 = 0.02;

/// Points along the path of contact at which the compliances are checked (the fits are smooth
/// polynomials in tan α and u/S_f; 65 points resolve any sign change far better than needed).
const SAMPLES: usize = 65;

fn problem(key: String, value: impl std::fmt::Display, message: String) -> InputProblem {
    InputProblem {
        key,
        value: value.to_string(),
        message,
        location: None,
    }
}

fn side_name(side: Side) -> &'static str {
    match side {
        Side::Pinion => "pinion",
        Side::Gear => "gear",
    }
}

/// The modulus rule for one gear (E in Pa).
pub fn check_modulus(out: &mut Vec<InputProblem>, name: &str, youngs_modulus: f64) {
    // Back to the input's MPa, rounded to 9 significant digits (undoes the ×1e6 of parsing).
    let round = |v: f64| {
        let scale = 10f64.powi(8 - v.abs().log10().floor() as i32);
        (v * scale).round() / scale
    };
    let mpa = round(youngs_modulus * 1e-6);
    let (lo, hi) = MODULUS_RANGE_MPA;
    if !(lo..=hi).contains(&mpa) {
        let hint = if mpa < lo && (lo..=hi).contains(&(mpa * 1e3)) {
            format!(" (typed in GPa? {mpa} GPa is {} MPa)", round(mpa * 1e3))
        } else if mpa > hi && (lo..=hi).contains(&(mpa * 1e-6)) {
            format!(" (typed in Pa? that is {} MPa)", round(mpa * 1e-6))
        } else {
            String::new()
        };
        out.push(problem(
            format!("{name}.youngs_modulus_mpa"),
            mpa,
            format!(
                "is outside the range of engineering gear materials [{lo}, {hi}] MPa (polymers ≈ 1 000–3 500, steel 206 000){hint}"
            ),
        ));
    }
}

/// How a message names the module the guards scale with: m for a spur pair, the transverse
/// module m_t = m_n/cos β of a helical pair (the engine's `pair.module`), said as such.
fn module_words(pair: &GearPair) -> String {
    let m_mm = pair.module * 1e3;
    if pair.helix.is_spur() {
        format!("m = {m_mm} mm")
    } else {
        format!("m_t = {m_mm:.4} mm, the transverse module m_n/cos β")
    }
}

/// The deviation rule: every deviation of `d` at most [`MAX_DEVIATION_MODULE`]·m of `pair`.
pub fn check_deviations(out: &mut Vec<InputProblem>, pair: &GearPair, d: &Deviations) {
    let m = pair.module;
    let max = MAX_DEVIATION_MODULE * m;
    let msg = |what: &str| {
        format!(
            "{what} must be at most {MAX_DEVIATION_MODULE}·m = {:.1} µm for {} (half the addendum; a larger deviation no longer describes an involute tooth)",
            max * 1e6,
            module_words(pair)
        )
    };
    for (name, r) in [("pinion", &d.pinion_relief), ("gear", &d.gear_relief)] {
        if let Some(r) = r {
            if !within(r.amplitude, max) {
                out.push(problem(
                    format!("{name}.tip_relief.amplitude_um"),
                    r.amplitude * 1e6,
                    msg("the relief amplitude"),
                ));
            }
        }
    }
    for (name, t) in [("pinion", &d.pinion_table), ("gear", &d.gear_table)] {
        if let Some(t) = t {
            if let Some((i, v)) = t
                .deviation
                .iter()
                .enumerate()
                .find(|(_, v)| !within(**v, max))
            {
                out.push(problem(
                    format!("{name}.profile_deviation.deviation_um[{i}]"),
                    v * 1e6,
                    msg("every tabulated deviation"),
                ));
            }
        }
    }
    // Per-tooth flank overrides (validated in list order, so index k is the k-th table).
    for (name, teeth) in [("pinion", &d.pinion_teeth), ("gear", &d.gear_teeth)] {
        for (k, o) in teeth.overrides.iter().enumerate() {
            if let Some(r) = &o.relief {
                if !within(r.amplitude, max) {
                    out.push(problem(
                        format!("{name}.tooth[{k}].tip_relief.amplitude_um"),
                        r.amplitude * 1e6,
                        msg(&format!("the relief amplitude of tooth {}", o.tooth)),
                    ));
                }
            }
            if let Some(t) = &o.table {
                if let Some((i, v)) = t
                    .deviation
                    .iter()
                    .enumerate()
                    .find(|(_, v)| !within(**v, max))
                {
                    out.push(problem(
                        format!("{name}.tooth[{k}].profile_deviation.deviation_um[{i}]"),
                        v * 1e6,
                        msg(&format!("every tabulated deviation of tooth {}", o.tooth)),
                    ));
                }
            }
        }
    }
    for (i, h) in d.profile_error.iter().enumerate() {
        if !within(h.amplitude, max) {
            out.push(problem(
                format!("profile_error.harmonics[{i}].amplitude_um"),
                h.amplitude * 1e6,
                msg("the harmonic amplitude"),
            ));
        }
    }
}

/// The fitted domain of the fillet fit in use: (hf range, θf range, name).
fn fillet_domain(model: FilletModel) -> ((f64, f64), (f64, f64), &'static str) {
    match model {
        FilletModel::Xie2018 => (fits::XIE_HF, fits::XIE_THETA_F, "xie2018"),
        FilletModel::Sainsot2004 => (fits::SAINSOT_HF, fits::SAINSOT_THETA_F, "sainsot2004"),
    }
}

/// |v| ≤ max, false for NaN.
fn within(v: f64, max: f64) -> bool {
    v.abs() <= max
}

fn in_range(v: f64, r: (f64, f64)) -> bool {
    (r.0..=r.1).contains(&v)
}

/// Single-pair stiffness K₁ = 1/(Σ tooth compliances + δ_h(F)/F) at LOA position `s` under the
/// whole force `force` (N/m): the stiffness of one pair carrying the load alone.
pub fn single_pair_stiffness(prepared: &PreparedPair, s: f64, force: f64) -> f64 {
    let c = prepared.tooth_compliance(Side::Pinion, s).total()
        + prepared.tooth_compliance(Side::Gear, s).total()
        + prepared
            .law_at(s, prepared.pair().face_width)
            .deflection_and_secant(force)
            .1
            .unwrap_or(f64::INFINITY);
    1.0 / c
}

/// LOA position of the pitch point, clamped to the path of contact (m).
fn pitch_point(prepared: &PreparedPair) -> f64 {
    let p = prepared.pair();
    let s = p.pinion.base_radius * p.working_pressure_angle.tan();
    s.clamp(p.s_a, p.s_e)
}

/// The compliance rules on a prepared pair: positive, finite compliances along the path of
/// contact, a positive definite structural matrix of adjacent pairs, and the stiffness bound
/// against ISO 6336-1 method B; then the load rule (deflection vs module) under the pinion
/// torque `torque` (N·m).
pub fn check_prepared(out: &mut Vec<InputProblem>, torque: f64, prepared: &PreparedPair) {
    let pair = prepared.pair();
    let settings = prepared.settings();
    let (s_a, s_e) = (pair.s_a, pair.s_e);
    let at = |i: usize| s_a + (s_e - s_a) * i as f64 / (SAMPLES - 1) as f64;
    let (hf_r, tf_r, fillet_name) = fillet_domain(settings.fillet);
    let other_fillet = match settings.fillet {
        FilletModel::Xie2018 => FilletModel::Sainsot2004,
        FilletModel::Sainsot2004 => FilletModel::Xie2018,
    };
    let (ohf, otf, other_name) = fillet_domain(other_fillet);
    let mut compliances_ok = true;
    for side in [Side::Pinion, Side::Gear] {
        let g = pair.gear_on(side);
        let name = side_name(side);
        let worst = (0..SAMPLES)
            .map(|i| (at(i), prepared.tooth_compliance(side, at(i))))
            .flat_map(|(s, c)| {
                [
                    ("bending", c.beam.bending, s),
                    ("shear", c.beam.shear, s),
                    ("axial", c.beam.axial, s),
                    ("fillet-foundation", c.fillet, s),
                ]
            })
            .find(|(_, v, _)| !(v.is_finite() && *v > 0.0));
        if let Some((what, v, s)) = worst {
            compliances_ok = false;
            let fitted = in_range(g.hf(), hf_r) && in_range(g.theta_f, tf_r);
            let alternative = if what == "fillet-foundation" {
                if in_range(g.hf(), ohf) && in_range(g.theta_f, otf) {
                    format!("use model.fillet = \"{other_name}\" (fitted for {} ≤ hf ≤ {}, {} ≤ θf ≤ {}, which covers this gear)", ohf.0, ohf.1, otf.0, otf.1)
                } else {
                    format!("bring hf = R_f/r_int into [{}, {}] with the bore radius (r_int between {:.3} and {:.3} mm)", hf_r.0, hf_r.1, g.root_radius / hf_r.1 * 1e3, g.root_radius / hf_r.0 * 1e3)
                }
            } else {
                "check the tooth geometry".to_string()
            };
            out.push(problem(
                format!("{name}.bore_radius_mm"),
                g.bore_radius * 1e3,
                format!(
                    "gives a non-physical {what} compliance {v:.4e} m/N at s = {:.4} mm (hf = {:.4}, θf = {:.5} rad{}): {alternative}",
                    s * 1e3,
                    g.hf(),
                    g.theta_f,
                    if fitted {
                        String::new()
                    } else {
                        format!(", outside the fitted range of {fillet_name}: {} ≤ hf ≤ {}, {} ≤ θf ≤ {}", hf_r.0, hf_r.1, tf_r.0, tf_r.1)
                    }
                ),
            ));
        }
    }
    if settings.coupling && s_e - pair.base_pitch > s_a {
        // Adjacent pairs k (at s) and k+1 (at s + p_b): the structural compliance matrix
        // [[a, c_e], [c_l, b]] of the two pairs must be positive definite (Maxwell–Betti: the
        // strain energy of any load on the two teeth is positive), and every coupling finite.
        let pb = pair.base_pitch;
        let span = s_e - pb - s_a;
        let bad = (0..SAMPLES).find_map(|i| {
            let s = s_a + span * i as f64 / (SAMPLES - 1) as f64;
            let c = prepared.adjacent_coupling(s, s + pb);
            let a = prepared.tooth_compliance(Side::Pinion, s).total()
                + prepared.tooth_compliance(Side::Gear, s).total();
            let b = prepared.tooth_compliance(Side::Pinion, s + pb).total()
                + prepared.tooth_compliance(Side::Gear, s + pb).total();
            let ce = c.pinion_at_earlier + c.gear_at_earlier;
            let cl = c.pinion_at_later + c.gear_at_later;
            let off = 0.5 * (ce + cl);
            let det = a * b - off * off;
            // Coupling through the body only adds deflection (it softens the mesh): every
            // coupling compliance ≥ 0, besides finite.
            let terms = [
                c.pinion_at_earlier,
                c.pinion_at_later,
                c.gear_at_earlier,
                c.gear_at_later,
            ];
            let physical = terms.iter().all(|v| v.is_finite() && *v >= 0.0);
            (!(physical && a > 0.0 && b > 0.0 && det > 0.0)).then(|| {
                let negative = terms
                    .iter()
                    .zip(["pinion", "pinion", "gear", "gear"])
                    .find(|(v, _)| **v < 0.0)
                    .map(|(v, side)| (side, *v));
                (s, ce, cl, a, b, negative)
            })
        });
        if let Some((s, ce, cl, a, b, negative)) = bad {
            compliances_ok = false;
            let out_of_range: Vec<String> = [Side::Pinion, Side::Gear]
                .iter()
                .filter(|&&side| !prepared.coupling_coefficients(side).in_fitted_range)
                .map(|&side| {
                    let g = pair.gear_on(side);
                    format!(
                        "{} hf = {:.4}, θf = {:.5}",
                        side_name(side),
                        g.hf(),
                        g.theta_f
                    )
                })
                .collect();
            out.push(problem(
                "model.coupling".into(),
                "true",
                format!(
                    "the coupling fit of Xie et al. (2018){} gives a non-physical coupling of adjacent pairs at s = {:.4} mm (coupling {ce:.4e} and {cl:.4e} m/N against pair compliances {a:.4e} and {b:.4e} m/N: {}): set model.coupling = false, or bring hf = R_f/r_int and θf into 2 ≤ hf ≤ 5, 0.04 ≤ θf ≤ 0.08",
                    if out_of_range.is_empty() {
                        String::new()
                    } else {
                        format!(", extrapolated outside its fitted range ({})", out_of_range.join("; "))
                    },
                    s * 1e3,
                    match negative {
                        Some((side, v)) => format!("the {side} body coupling {v:.4e} m/N is negative, which would stiffen the mesh; coupling through the body can only soften it"),
                        None => "the compliance matrix is not positive definite".to_string(),
                    }
                ),
            ));
        }
    }
    if !compliances_ok {
        return;
    }
    let force = pair.mesh_force(torque);
    let sp = pitch_point(prepared);
    let k1 = single_pair_stiffness(prepared, sp, force);
    let iso = crate::iso6336::method_b(pair, torque);
    // c′ without the low-load correction: the stiffness of the teeth, not of their bedding-in.
    let c_iso = iso.c_single_n_per_m / iso.low_load_factor;
    let ratio = k1 / c_iso;
    if !(ratio.is_finite() && (1.0 / STIFFNESS_FACTOR..=STIFFNESS_FACTOR).contains(&ratio)) {
        let fits_out: Vec<&str> = [Side::Pinion, Side::Gear]
            .iter()
            .filter(|&&side| !prepared.fillet_coefficients(side).in_fitted_range)
            .map(|&side| side_name(side))
            .collect();
        out.push(problem(
            "pair".into(),
            format!("K₁ = {k1:.4e} N/m"),
            format!(
                "the single-pair stiffness at the pitch point is {ratio:.3} × ISO 6336-1 method B's c′·b = {c_iso:.4e} N/m, outside the physical bound [1/{STIFFNESS_FACTOR}, {STIFFNESS_FACTOR}]{}: the fitted compliances do not describe this design; change the bore radius, the number of teeth or model.fillet",
                if fits_out.is_empty() {
                    String::new()
                } else {
                    format!(" (the fillet fit {fillet_name} is extrapolated for the {})", fits_out.join(" and "))
                }
            ),
        ));
        return;
    }
    let deflection = force / k1;
    let m = pair.module;
    if !within(deflection, MAX_DEFLECTION_MODULE * m) {
        out.push(problem(
            "load.torque_nm".into(),
            torque,
            format!(
                "deflects one tooth pair by F/K₁ = {:.1} µm = {:.3}·m, more than {MAX_DEFLECTION_MODULE}·m = {:.1} µm ({}; ≈ 35× the deflection at the bending endurance limit of steel teeth): the static elastic model does not hold; was the torque typed in N·mm? ({} N·mm = {} N·m)",
                deflection * 1e6,
                deflection / m,
                MAX_DEFLECTION_MODULE * m * 1e6,
                module_words(pair),
                torque,
                torque * 1e-3
            ),
        ));
    }
}

/// The load warning: the single-pair deflection above [`WARN_DEFLECTION_MODULE`]·m (code
/// `large_deflection`) under the pinion torque `torque` (N·m). None for a pair that the guards
/// refuse.
pub fn deflection_warning(torque: f64, prepared: &PreparedPair) -> Option<Warning> {
    let pair = prepared.pair();
    let m = pair.module;
    let force = pair.mesh_force(torque);
    let k1 = single_pair_stiffness(prepared, pitch_point(prepared), force);
    let d = force / k1;
    (d.is_finite() && d > WARN_DEFLECTION_MODULE * m).then(|| Warning {
        code: "large_deflection",
        message: format!(
            "one tooth pair deflects by F/K₁ = {:.2} µm = {:.3}·m under T0 = {} N·m, above {WARN_DEFLECTION_MODULE}·m ({}; ≈ 3.5× the deflection at the bending endurance limit of steel teeth): check the torque and its unit (N·m)",
            d * 1e6,
            d / m,
            torque,
            module_words(pair)
        ),
    })
}

/// The Weber–Banaschek law (docs/model.md §23.1) needs a contact half-width well below the
/// distance to the tooth centre lines: a warning (code `weber_beyond_validity`) when the whole
/// force F on one contact, at either end of the path or at the pitch point, exceeds the force at
/// which b = h_min/2 (where the law continues with its tangent), under the pinion torque `torque`
/// (N·m). None otherwise or for another law.
pub fn weber_warning(torque: f64, prepared: &PreparedPair) -> Option<Warning> {
    if prepared.settings().contact != crate::stiffness::hertz::ContactModel::Weber {
        return None;
    }
    let p = prepared.pair();
    let f = p.mesh_force(torque);
    let cap = [p.s_a, pitch_point(prepared), p.s_e]
        .into_iter()
        .filter_map(|s| match prepared.law_at(s, p.face_width) {
            crate::stiffness::hertz::Law::Weber(w) => Some(w.validity_force()),
            crate::stiffness::hertz::Law::Power(_) => None,
        })
        .fold(f64::INFINITY, f64::min);
    (f > cap).then(|| Warning {
        code: "weber_beyond_validity",
        message: format!(
            "the Weber contact law is used beyond its validity: under F = {f:.1} N the Hertz half-width of one contact exceeds half its distance to a tooth centre line (from {cap:.1} N on); the law is continued linearly there (docs/model.md §23.1)"
        ),
    })
}

/// Every guard of this module on a checked input (problems, each naming key, value and the
/// rule): the material and deviation rules on `pair` and `deviations`, then, when they pass, the
/// compliance and load rules on the pair `prepare` gives (called once) under `torque` (N·m).
pub fn check_analysis(
    pair: &GearPair,
    deviations: &Deviations,
    torque: f64,
    prepare: impl FnOnce() -> PreparedPair,
) -> Vec<InputProblem> {
    let mut out = Vec::new();
    check_modulus(&mut out, "pinion", pair.pinion.youngs_modulus);
    check_modulus(&mut out, "gear", pair.gear.youngs_modulus);
    check_deviations(&mut out, pair, deviations);
    if out.is_empty() {
        check_prepared(&mut out, torque, &prepare());
    }
    out
}
