//! Design checks on a gear pair that the ranges of [`crate::spec`] cannot express: undercut,
//! pointed tips, involute interference with the mating fillet, negative backlash, and the
//! input-level warnings (backlash note, relief longer than the active profile).
//!
//! Every rule here is listed, with its formula and tolerance, in `docs/input.md`. The checks
//! push [`InputProblem`]s (every problem at once, each naming key, value and what is allowed);
//! [`crate::spec`] calls them while it checks an input, [`crate::analysis`] for the guards.

pub mod guards;
pub mod internal;

use crate::deviations::{gear_relief_start, pinion_relief_start, Deviations, TipRelief};
use crate::geometry::{inv, Gear, GearPair, Side};
use crate::problems::InputProblem;
use crate::problems::Warning;
use crate::stiffness::foundation::{fillet_compliance, FilletCoefficients, FilletModel};

/// Undercut is ignored when the shift falls short of the undercut-free minimum by less than this
/// (an undercut depth below 0.01·m, finer than any profile-form tolerance). It admits z = 17 at
/// x = 0 for α0 = 20°, ha* = 1 (the textbook minimum; the exact limit is 2/sin²20° = 17.10).
pub const UNDERCUT_SHIFT_TOLERANCE: f64 = 0.01;

/// Smallest tip thickness allowed, as a fraction of the module: s_a ≥ 0.2·m (a common design
/// floor; thinner tips are pointed for practical purposes and outside what the beam model of
/// docs/model.md §3 represents).
pub const MIN_TIP_THICKNESS_MODULE: f64 = 0.2;

/// Relative tolerance on the zero-backlash centre distance (a rounded input equal to a0 to ten
/// digits is a0).
pub const CENTER_DISTANCE_TOLERANCE: f64 = 1e-10;

/// Tolerance on roll lengths in the interference checks, as a fraction of the module.
const ROLL_TOLERANCE_MODULE: f64 = 1e-9;

/// Undercut-free minimum profile shift for generation by a rack whose straight flank reaches
/// h_F*·m below the reference line (h_F* = ha* for the paper's full-depth form):
/// x_min = h_F* − z sin²α0 / 2 (the classical non-undercut condition; e.g. Niemann, DIN 3960).
pub fn min_shift_without_undercut(teeth: u32, flank_depth_coeff: f64, pressure_angle: f64) -> f64 {
    flank_depth_coeff - f64::from(teeth) * pressure_angle.sin().powi(2) / 2.0
}

/// Undercut-free minimum number of teeth at shift x: z_min = 2 (h_F* − x)/sin²α0.
pub fn min_teeth_without_undercut(shift: f64, flank_depth_coeff: f64, pressure_angle: f64) -> f64 {
    2.0 * (flank_depth_coeff - shift) / pressure_angle.sin().powi(2)
}

/// Roll length of the form circle of a rack-generated gear, the lowest point of its involute:
/// ρ_F = R sin α0 − (h_F* − x) m / sin α0 (m). Negative means the gear is undercut; the form
/// radius is sqrt(R_b² + ρ_F²) otherwise. h_F* = ha* for the paper's tooth form.
pub fn form_roll_length(gear: &Gear, module: f64, pressure_angle: f64) -> f64 {
    let s = pressure_angle.sin();
    gear.pitch_radius * s - (gear.addendum_coeff - gear.profile_shift) * module / s
}

/// Tooth thickness on the tip circle s_a = 2 R_a (α2 − inv α_a), cos α_a = R_b/R_a (m).
pub fn tip_thickness(gear: &Gear) -> f64 {
    2.0 * gear.tip_half_thickness()
}

pub use crate::geometry::zero_backlash_pressure_angle;
pub use crate::stiffness::foundation::fit_range_warning;

/// The zero-backlash centre distance a0 = (R_bp + R_bg)/cos α_w0 (m); (R_bg − R_bp)/cos α_w0 for
/// an internal gear.
pub fn zero_backlash_center_distance(
    pinion: &Gear,
    gear: &Gear,
    pressure_angle: f64,
) -> Option<f64> {
    let rb = crate::geometry::centre_base_radii(pinion, gear);
    zero_backlash_pressure_angle(pinion, gear, pressure_angle).map(|aw| rb / aw.cos())
}

/// Signed departure of the centre distance from the zero-backlash one in the sense that opens
/// backlash: a − a0 for an external pair, a0 − a for an internal one (whose teeth overlap when the
/// pinion moves out into the ring).
fn backlash_side_offset(pair: &GearPair, a0: f64) -> f64 {
    if pair.is_internal() {
        a0 - pair.center_distance
    } else {
        pair.center_distance - a0
    }
}

/// Normal backlash along the line of action at the operating centre distance (m):
/// j_n = cos α_w [p_w − s_wp − s_wg], with the circular pitch p_w = 2π r_wp/z_p and the tooth
/// thicknesses s_w = 2 r_w (α2 − inv α_w) on the operating pitch circles r_w = R_b/cos α_w
/// (2 r_w (α2 + inv α_w) for a ring, docs/model.md §24.2). Zero at the zero-backlash distance,
/// negative when the teeth would overlap.
pub fn normal_backlash(pair: &GearPair) -> f64 {
    let aw = pair.working_pressure_angle;
    let inv_w = inv(aw);
    let thickness = |g: &Gear| {
        let half = if g.internal {
            g.alpha2 + inv_w
        } else {
            g.alpha2 - inv_w
        };
        2.0 * g.base_radius / aw.cos() * half
    };
    let pitch = 2.0 * std::f64::consts::PI * pair.pinion.base_radius
        / aw.cos()
        / f64::from(pair.pinion.teeth);
    aw.cos() * (pitch - thickness(&pair.pinion) - thickness(&pair.gear))
}

/// The rounding allowance δ of `crate::spec::rounding` for a built pair (0 without a working
/// pressure angle).
fn rounding_allowance_of(pair: &GearPair) -> f64 {
    crate::geometry::rounding::rounding_allowance(
        &pair.pinion,
        &pair.gear,
        pair.module,
        pair.pressure_angle,
        pair.helix.helix_angle.cos(),
    )
    .unwrap_or(0.0)
}

fn problem(key: String, value: impl std::fmt::Display, message: String) -> InputProblem {
    InputProblem {
        key,
        value: value.to_string(),
        message,
        location: None,
    }
}

/// Checks the tooth form of one gear: undercut and pointed tip. Returns false when a problem was
/// found (the gear cannot be modelled).
pub(crate) fn check_tooth_form(
    out: &mut Vec<InputProblem>,
    name: &str,
    gear: &Gear,
    module: f64,
    pressure_angle: f64,
    check_undercut: bool,
) -> bool {
    let mut ok = true;
    let x = gear.profile_shift;
    let ha = gear.addendum_coeff;
    let x_min = min_shift_without_undercut(gear.teeth, ha, pressure_angle);
    if check_undercut && x < x_min - UNDERCUT_SHIFT_TOLERANCE {
        let z_min =
            min_teeth_without_undercut(x + UNDERCUT_SHIFT_TOLERANCE, ha, pressure_angle).ceil();
        out.push(problem(
            format!("{name}.teeth"),
            gear.teeth,
            format!(
                "undercuts with profile_shift = {x} (need at least {z_min} teeth or profile_shift ≥ {x_min:.3}; undercut-free: x ≥ ha* − z sin²α0/2)"
            ),
        ));
        ok = false;
    }
    if gear.tip_radius <= gear.base_radius {
        out.push(problem(
            format!("{name}.addendum_coeff"),
            ha,
            format!(
                "with profile_shift = {x} puts the tip circle (R_a = {:.4} mm) inside the base circle (R_b = {:.4} mm): the tooth has no involute flank",
                gear.tip_radius * 1e3,
                gear.base_radius * 1e3
            ),
        ));
        return false;
    }
    let sa = tip_thickness(gear);
    let sa_min = MIN_TIP_THICKNESS_MODULE * module;
    if sa.is_nan() || sa < sa_min {
        out.push(problem(
            format!("{name}.profile_shift"),
            x,
            format!(
                "gives a pointed tooth: tip thickness s_a = {:.4} mm < {MIN_TIP_THICKNESS_MODULE}·m = {:.4} mm (with addendum_coeff = {ha}, teeth = {}); lower the shift or the addendum",
                sa * 1e3,
                sa_min * 1e3,
                gear.teeth
            ),
        ));
        ok = false;
    }
    ok
}

/// Checks the meshing of a built pair: working pressure angle, centre distance against the
/// zero-backlash distance, and involute interference of each tip with the mating fillet (the
/// start of active profile must lie on the involute, above the form circle).
pub(crate) fn check_mesh(
    out: &mut Vec<InputProblem>,
    pair: &GearPair,
    center_distance_given: bool,
) {
    let (p, g) = (&pair.pinion, &pair.gear);
    let pa = pair.pressure_angle;
    if !(pair.contact_ratio.is_finite() && pair.n1n2.is_finite()) {
        out.push(problem(
            "pair".into(),
            format!("contact ratio {}", pair.contact_ratio),
            "the pair kinematics are undefined for these dimensions".into(),
        ));
        return;
    }
    let a0 = zero_backlash_center_distance(p, g, pa);
    match a0 {
        None => out.push(problem(
            "pinion.profile_shift".into(),
            p.profile_shift,
            format!(
                "with gear.profile_shift = {} the shifts are too negative: inv α_w = inv α0 + 2 tan α0 (x_p + x_g)/(z_p + z_g) ≤ 0, no working pressure angle exists",
                g.profile_shift
            ),
        )),
        Some(a0) if center_distance_given => {
            let a = pair.center_distance;
            let rb = crate::geometry::centre_base_radii(p, g);
            if a > rb && backlash_side_offset(pair, a0) < -a0 * CENTER_DISTANCE_TOLERANCE {
                let side = if g.internal { "larger" } else { "smaller" };
                let use_a = if g.internal { "a ≤ a0" } else { "a ≥ a0" };
                out.push(problem(
                    "pair.center_distance_mm".into(),
                    a * 1e3,
                    format!(
                        "is {side} than the zero-backlash centre distance a0 = {:.6} mm for these teeth and shifts: negative backlash (j_n = {:.3} µm), the teeth would overlap, by more than the {:.3} µm that rounding the shifts to 3 decimals and a to 1 µm explains (docs/model.md §2.1); use {use_a}",
                        a0 * 1e3,
                        normal_backlash(pair) * 1e6,
                        rounding_allowance_of(pair) * 1e6
                    ),
                ));
            }
        }
        Some(_) => {}
    }
    let tol = ROLL_TOLERANCE_MODULE * pair.module;
    // Gear tip against the pinion flank: the contact starts at roll length s_A on the pinion.
    // (Generated tooth forms are checked against their exact form circle in spec.)
    let rho_fp = form_roll_length(p, pair.module, pa);
    if p.generated_tooth().is_none() && pair.s_a > 0.0 && pair.s_a < rho_fp - tol {
        out.push(problem(
            "gear.addendum_coeff".into(),
            g.addendum_coeff,
            format!(
                "the gear tip meets the pinion below its form circle (start of active profile at roll length s_A = {:.4} mm, radius {:.4} mm; the pinion involute starts at roll length {:.4} mm, radius {:.4} mm): involute interference with the pinion fillet; reduce the gear addendum or add pinion profile shift",
                pair.s_a * 1e3,
                p.base_radius.hypot(pair.s_a) * 1e3,
                rho_fp * 1e3,
                p.base_radius.hypot(rho_fp) * 1e3
            ),
        ));
    }
    // Pinion tip against the gear flank: roll length N1N2 − s_E on the gear.
    let rho_fg = form_roll_length(g, pair.module, pa);
    let roll_g = pair.roll_length(Side::Gear, pair.s_e);
    if !g.internal && g.generated_tooth().is_none() && roll_g > 0.0 && roll_g < rho_fg - tol {
        out.push(problem(
            "pinion.addendum_coeff".into(),
            p.addendum_coeff,
            format!(
                "the pinion tip meets the gear below its form circle (start of active profile at roll length N1N2 − s_E = {:.4} mm, radius {:.4} mm; the gear involute starts at roll length {:.4} mm, radius {:.4} mm): involute interference with the gear fillet; reduce the pinion addendum or add gear profile shift",
                roll_g * 1e3,
                g.base_radius.hypot(roll_g) * 1e3,
                rho_fg * 1e3,
                g.base_radius.hypot(rho_fg) * 1e3
            ),
        ));
    }
}

/// Points along the path of contact at which the fillet-foundation fit is checked for a
/// positive compliance (Eq. 5 is a quadratic in u_f/S_f and tan²α1, smooth along the path: 65
/// points resolve its minimum far better than the sign test needs).
const FIT_SAMPLES: usize = 65;

/// Checks that the fillet-foundation fit, evaluated (extrapolated, with a warning, outside its
/// fitted hf and θf range), still gives a positive compliance 1/K_f along the whole path of
/// contact for each gear. Far outside the fit (many teeth: small θf; a large bore: small hf) the
/// polynomial of Eq. (5) can turn negative, which no physical tooth has: refused.
pub(crate) fn check_fits(out: &mut Vec<InputProblem>, pair: &GearPair, fillet: FilletModel) {
    for side in [Side::Pinion, Side::Gear] {
        let g = pair.gear_on(side);
        let c = FilletCoefficients::for_gear(fillet, g);
        let worst = (0..FIT_SAMPLES)
            .map(|i| {
                let s = pair.s_a + (pair.s_e - pair.s_a) * i as f64 / (FIT_SAMPLES - 1) as f64;
                let a1 = pair.force_angle(side, s);
                let k = fillet_compliance(
                    &c,
                    a1,
                    g.fillet_lever(a1),
                    g.root_thickness,
                    g.youngs_modulus,
                    pair.face_width,
                );
                (k, s)
            })
            .fold((f64::INFINITY, 0.0), |m, v| {
                if v.0 < m.0 || v.0.is_nan() {
                    v
                } else {
                    m
                }
            });
        if worst.0.is_nan() || worst.0 <= 0.0 {
            let name = match side {
                Side::Pinion => "pinion",
                Side::Gear => "gear",
            };
            let (key, hf_words, body) = if g.internal {
                ("rim_outer_radius_mm", "hf = R_f/(2R_f − R_o)", "the rim")
            } else {
                ("bore_radius_mm", "hf = R_f/r_int", "the bore")
            };
            out.push(problem(
                format!("{name}.{key}"),
                g.bore_radius * 1e3,
                format!(
                    "with {hf_words} = {:.4} and θf = {:.5} rad the fillet-foundation fit ({fillet:?}) is extrapolated to a non-positive compliance ({:.4e} m/N at s = {:.4} mm): outside what the model can represent; change {body}, the number of teeth, or model.fillet (\"sainsot2004\" covers θf down to 0.01)",
                    g.hf(),
                    g.theta_f,
                    worst.0,
                    worst.1 * 1e3
                ),
            ));
        }
    }
}

fn relief_warning(name: &str, relief: &TipRelief, start: f64, sap: f64) -> Warning {
    Warning {
        code: "relief_beyond_active_profile",
        message: format!(
            "{name}.tip_relief.length_mm = {}: the relief starts at s = {:.4} mm on the line of action, beyond the start of active profile s = {:.4} mm; the whole active flank is relieved (the deviation at the start of active profile is not zero)",
            relief.length * 1e3,
            start * 1e3,
            sap * 1e3
        ),
    }
}

/// Warnings about an accepted input that the caller should surface: a centre distance above the
/// zero-backlash distance (below it for an internal pair; code `backlash`, with j_n), and a tip
/// relief longer than the active profile (code `relief_beyond_active_profile`; allowed, the relief
/// then covers the whole active flank). The single-pair deflection warning (code
/// `large_deflection`) needs the prepared pair: [`crate::Analysis::check_warnings`] adds it.
pub fn input_warnings(pair: &GearPair, deviations: &Deviations) -> Vec<Warning> {
    let mut w = Vec::new();
    if let Some(a0) = zero_backlash_center_distance(&pair.pinion, &pair.gear, pair.pressure_angle) {
        if backlash_side_offset(pair, a0) > a0 * CENTER_DISTANCE_TOLERANCE {
            let differs = if pair.is_internal() {
                "is below"
            } else {
                "exceeds"
            };
            w.push(Warning {
                code: "backlash",
                message: format!(
                    "centre distance {:.6} mm {differs} the zero-backlash distance {:.6} mm: normal backlash j_n = {:.3} µm; the drive flanks stay in contact (static model), the working pressure angle is {:.4}°",
                    pair.center_distance * 1e3,
                    a0 * 1e3,
                    normal_backlash(pair) * 1e6,
                    pair.working_pressure_angle.to_degrees()
                ),
            });
        }
    }
    if let Some(given) = pair.rounded_center_distance {
        w.push(Warning {
            code: "backlash_rounding",
            message: format!(
                "centre distance {:.6} mm is {:.3} µm inside the zero-backlash distance {:.6} mm, within the {:.3} µm that rounding the shifts to 3 decimals and a to 1 µm explains (docs/model.md §2.1): the teeth are taken as just touching, a = a0",
                given * 1e3,
                (given - pair.center_distance).abs() * 1e6,
                pair.center_distance * 1e3,
                rounding_allowance_of(pair) * 1e6
            ),
        });
    }
    if let Some(r) = &deviations.pinion_relief {
        let start = pinion_relief_start(pair, r);
        if r.amplitude > 0.0 && start < pair.s_a {
            w.push(relief_warning("pinion", r, start, pair.s_a));
        }
    }
    if let Some(r) = &deviations.gear_relief {
        let start = gear_relief_start(pair, r);
        if r.amplitude > 0.0 && start > pair.s_e {
            w.push(relief_warning("gear", r, start, pair.s_e));
        }
    }
    w
}
