//! The input keys: one table that documents every key (default, fixed range, unit, meaning),
//! gives the checks of [`crate::spec`] their ranges, drives the unknown-key check with its
//! nearest-key suggestion, and generates the commented example file and `gearmesh reference`.
//! Depends only on [`crate::problems`].

pub use crate::problems::Range;
use crate::problems::{locate_key, InputProblem};

/// One documented input key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyDoc {
    /// Dotted path, `{gear}` standing for both `pinion` and `gear`.
    pub path: &'static str,
    /// Default as TOML text, or "required".
    pub default: &'static str,
    /// Meaning and unit.
    pub doc: &'static str,
    /// The interval a number (or an integer) must lie in, when it is fixed; `None` for a key that
    /// is not a number or whose bounds depend on the geometry (those are checked, and
    /// documented, where they are computed). The checks read it from here ([`range`]).
    pub range: Option<Range>,
}

/// The fixed range of key `path` (as written in [`KEYS`], `{gear}.teeth` for both gears). A
/// `const fn`: used in a constant, a key without a range is a compile error.
pub const fn range(path: &str) -> Range {
    const fn same(a: &str, b: &str) -> bool {
        let (a, b) = (a.as_bytes(), b.as_bytes());
        if a.len() != b.len() {
            return false;
        }
        let mut i = 0;
        while i < a.len() {
            if a[i] != b[i] {
                return false;
            }
            i += 1;
        }
        true
    }
    let mut i = 0;
    while i < KEYS.len() {
        if same(KEYS[i].path, path) {
            match KEYS[i].range {
                Some(r) => return r,
                None => panic!("this key has no range in keys::KEYS"),
            }
        }
        i += 1;
    }
    panic!("no such key in keys::KEYS")
}

/// Every input key.
pub const KEYS: &[KeyDoc] = &[
    KeyDoc { path: "pair.module_mm", default: "required", doc: "module m (mm); for a helical pair (helix_angle_deg ≠ 0) the NORMAL module m_n", range: Some(Range::closed(0.01, 1000.0)) },
    KeyDoc { path: "pair.pressure_angle_deg", default: "20.0", doc: "standard pressure angle α0 (degrees); for a helical pair the NORMAL pressure angle α_n", range: Some(Range::closed(5.0, 45.0)) },
    KeyDoc { path: "pair.face_width_mm", default: "required", doc: "face width W (mm)", range: Some(Range::closed(0.001, 100_000.0)) },
    KeyDoc { path: "pair.center_distance_mm", default: "zero-backlash distance", doc: "operating centre distance a (mm)", range: Some(Range::POSITIVE) },
    KeyDoc { path: "pair.helix_angle_deg", default: "0.0", doc: "helix angle β on the reference circle (degrees; 0 = spur; the hand does not matter for one pair). For β ≠ 0 module_mm and pressure_angle_deg are normal-plane values and profile_shift, addendum_coeff, tip_clearance_coeff are in units of m_n; the pair is computed in the transverse plane (m_t = m_n/cos β, tan α_t = tan α_n/cos β) and sliced across the face (docs/model.md §22)", range: Some(Range::closed(0.0, 45.0)) },
    KeyDoc { path: "pair.misalignment.slope_um", default: "0.0", doc: "misalignment F_βy (mesh misalignment + helix slope deviation): a gap along the line of action growing linearly across the face, 0 at one face end, this value at the other (µm, may be negative; needs model.slices ≥ 2, docs/model.md §22.5)", range: Some(Range::closed(-1000.0, 1000.0)) },
    KeyDoc { path: "{gear}.teeth", default: "required", doc: "number of teeth z", range: Some(Range::closed(6.0, 10_000.0)) },
    KeyDoc { path: "{gear}.profile_shift", default: "0.0", doc: "profile shift coefficient x", range: Some(Range::closed(-1.0, 2.0)) },
    KeyDoc { path: "{gear}.addendum_coeff", default: "1.0", doc: "addendum coefficient ha*", range: Some(Range::left_open(0.0, 2.0)) },
    KeyDoc { path: "{gear}.tip_clearance_coeff", default: "0.25", doc: "tip clearance coefficient c*", range: Some(Range::closed(0.0, 1.0)) },
    KeyDoc { path: "{gear}.bore_radius_mm", default: "required (external gear)", doc: "hub bore radius r_int (mm)", range: Some(Range::POSITIVE) },
    KeyDoc { path: "{gear}.internal", default: "false", doc: "gear only: an internal gear (ring) with `teeth` internal teeth (positive), its tip inside the reference circle (docs/model.md §24); profile_shift with the ISO 21771 sign (x > 0 thickens the ring tooth and moves its tip inward; KHK tables use −x); needs rim_outer_radius_mm instead of bore_radius_mm; zero-backlash a = (R_bg − R_bp)/cos α_w, (z_g − z_p) m/2 without shifts", range: None },
    KeyDoc { path: "{gear}.rim_outer_radius_mm", default: "required with internal = true", doc: "outer radius R_o of the ring's rim (mm, (R_f, 2R_f)), held fixed as the hub bore of an external gear is (a ring in a rigid housing; docs/model.md §24.3)", range: Some(Range::POSITIVE) },
    KeyDoc { path: "{gear}.youngs_modulus_mpa", default: "206800.0", doc: "Young's modulus E (MPa)", range: Some(Range::closed(1.0, 1e7)) },
    KeyDoc { path: "{gear}.poisson_ratio", default: "0.3", doc: "Poisson's ratio ν", range: Some(Range::open(0.0, 0.5)) },
    KeyDoc { path: "{gear}.tip_relief.amplitude_um", default: "0.0", doc: "tip relief amplitude Ca at the tip (µm)", range: Some(Range::closed(0.0, 1e4)) },
    KeyDoc { path: "{gear}.tip_relief.length_mm", default: "required with tip_relief", doc: "tip relief length La (mm)", range: Some(Range::POSITIVE) },
    KeyDoc { path: "{gear}.tip_relief.length_measure", default: "\"radial\"", doc: "where La is measured: \"radial\" | \"line_of_action\" | \"profile_arc\"", range: None },
    KeyDoc { path: "{gear}.tip_relief.shape", default: "\"linear\"", doc: "relief shape: \"linear\" | \"parabolic\"", range: None },
    KeyDoc { path: "{gear}.lead_crowning.amplitude_um", default: "0.0", doc: "lead crowning C_β: parabolic gap across the face, C_β (2y/b)², C_β at both face ends (µm; needs model.slices ≥ 2, docs/model.md §22.5)", range: Some(Range::closed(0.0, 1000.0)) },
    KeyDoc { path: "{gear}.end_relief.amplitude_um", default: "0.0", doc: "end relief C_I at both face ends, linear over length_mm (µm; docs/model.md §22.5)", range: Some(Range::closed(0.0, 1000.0)) },
    KeyDoc { path: "{gear}.end_relief.length_mm", default: "required with end_relief", doc: "end relief length L_I from each face end (mm, (0, b/2])", range: None },
    KeyDoc { path: "{gear}.profile_deviation.roll_mm", default: "none", doc: "measured chart abscissa: roll length of this gear (mm), ascending", range: None },
    KeyDoc { path: "{gear}.profile_deviation.radius_mm", default: "none", doc: "alternative abscissa: radius (mm), ascending", range: None },
    KeyDoc { path: "{gear}.profile_deviation.deviation_um", default: "none", doc: "measured deviation (µm, + = material removed), linearly interpolated", range: None },
    KeyDoc { path: "{gear}.rack.addendum_coeff", default: "1.0", doc: "generated tooth form only: basic-rack addendum h_aP/m (the rack's root line, R + (h_aP/m + x)m, must clear the tip)", range: Some(Range::left_open(0.0, 2.0)) },
    KeyDoc { path: "{gear}.rack.dedendum_coeff", default: "1.25", doc: "generated tooth form only: basic-rack dedendum h_fP/m; root circle R_f = R − (h_fP/m − x)m (replaces tip_clearance_coeff)", range: Some(Range::left_open(0.0, 3.0)) },
    KeyDoc { path: "{gear}.rack.tip_radius_coeff", default: "0.38", doc: "generated tooth form only: cutting-rack tip radius ρ/m (ISO 53 profile A: 0.38); pressure angle = pair.pressure_angle_deg", range: Some(Range::closed(0.0, 1.0)) },
    KeyDoc { path: "{gear}.pitch_deviation.cumulative_um", default: "none", doc: "cumulative pitch deviation of every tooth, tooth 1 first (µm, + = material removed: contact later); one value per tooth", range: None },
    KeyDoc { path: "{gear}.pitch_deviation.single_um", default: "none", doc: "or single pitch deviations f_p,k (µm); cumulative F_k = f_1 + … + f_k; must sum to 0 (within 0.001 µm per tooth)", range: None },
    KeyDoc { path: "{gear}.pitch_deviation.measured_on", default: "\"line_of_action\"", doc: "\"line_of_action\" | \"reference_circle\" (ISO 1328-1 chart of the loaded flank: arcs on the reference circle, × cos α0 to the line of action)", range: None },
    KeyDoc { path: "{gear}.runout.eccentricity_um", default: "0.0", doc: "runout: e(φ) = eccentricity · sin(φ + phase) added to every contact of this gear (µm, along the line of action)", range: None },
    KeyDoc { path: "{gear}.runout.phase_deg", default: "0.0", doc: "runout phase (degrees); φ = this gear's rotation from the start of the sweep", range: Some(Range::closed(-360.0, 360.0)) },
    KeyDoc { path: "{gear}.tooth", default: "[]", doc: "per-tooth flank overrides: [[pinion.tooth]] (or [[gear.tooth]]) index = K (1 … z), tip_relief = { … }, profile_deviation = { … } (replace the gear's for tooth K)", range: None },
    KeyDoc { path: "{gear}.crack.tooth", default: "required with crack", doc: "root crack (docs/model.md §19, Chen & Shao 2011): the cracked tooth (1 … z); [pinion.crack] for one crack, [[pinion.crack]] for several (one per tooth)", range: None },
    KeyDoc { path: "{gear}.crack.depth_mm", default: "required with crack", doc: "crack depth q along its straight path from the root of the loaded flank (mm); 0 = healthy; beyond depth · sin(angle) = half the root thickness h_c the tip has passed the centre line (Mohammed et al. 2013); depth · sin(angle) < h_c + the thinnest section's half thickness h_min (deeper would cut the tooth off)", range: None },
    KeyDoc { path: "{gear}.crack.angle_deg", default: "45.0", doc: "angle ν of the crack path to the tooth centre line (degrees)", range: Some(Range::left_open(0.0, 90.0)) },
    KeyDoc { path: "{gear}.crack.width_mm", default: "the face width", doc: "cracked part of the face from one end (mm); on an unsliced tooth a partial crack is face-averaged (slices in parallel), on sliced teeth (model.slices > 1, helical pairs) it covers the slices from the face end y = −b/2 (docs/model.md §22.5)", range: None },
    KeyDoc { path: "{gear}.spall.tooth", default: "required with spall", doc: "spall (pitting) on the loaded flank (docs/model.md §19, Chaari et al. 2008): the tooth (1 … z); [gear.spall] or [[gear.spall]] for several", range: None },
    KeyDoc { path: "{gear}.spall.start_roll_mm", default: "required with spall", doc: "where the spall starts: roll length of this gear (mm, from its base tangent point; within the active flank)", range: None },
    KeyDoc { path: "{gear}.spall.length_mm", default: "required with spall", doc: "extent of the spall along the roll length (mm)", range: Some(Range::POSITIVE) },
    KeyDoc { path: "{gear}.spall.width_mm", default: "required with spall", doc: "extent across the face (mm); the rest of the face carries the contact on the spall (on sliced teeth the spall covers the slices from the face end y = −b/2)", range: None },
    KeyDoc { path: "{gear}.spall.depth_um", default: "none", doc: "only for a spall across the whole face: the gap at its floor (µm)", range: Some(Range::left_open(0.0, 1000.0)) },
    KeyDoc { path: "{gear}.broken_tooth.tooth", default: "required with broken_tooth", doc: "broken tooth (docs/model.md §19): the tooth (1 … z); [pinion.broken_tooth] or [[pinion.broken_tooth]]", range: None },
    KeyDoc { path: "{gear}.broken_tooth.fraction", default: "required with broken_tooth", doc: "missing outer fraction of the tooth height, tip to root (1.0 = missing tooth; limited so that some tooth stays in contact)", range: Some(Range::left_open(0.0, 1.0)) },
    KeyDoc { path: "profile_error.harmonics", default: "[]", doc: "Eq. 23 harmonics: [{ order, amplitude_um, phase_rad }], per tooth pair", range: None },
    KeyDoc { path: "load.torque_nm", default: "40.0", doc: "torque on the pinion T0 (N·m)", range: Some(Range::closed(1e-6, 1e9)) },
    KeyDoc { path: "model.fidelity", default: "\"paper\"", doc: "preset of contact, tooth_modulus, tooth_form and extended_contact (docs/model.md §23.5): \"paper\" (nonlinear, E, chen_shao, false: the paper's model) | \"high\" (weber, plane_strain_full, generated, true: the closest to a real pair); a key given here overrides its preset value", range: None },
    KeyDoc { path: "model.contact", default: "from fidelity (paper: \"nonlinear\", high: \"weber\")", doc: "contact law: \"nonlinear\" (δ = C_h F^0.9, the paper) | \"linear\" | \"weber\" (Weber–Banaschek plane-strain line contact to the tooth centre lines, docs/model.md §23.1)", range: None },
    KeyDoc { path: "model.coupling", default: "true", doc: "gear-body coupling between adjacent loaded teeth (Eqs. 8–9)", range: None },
    KeyDoc { path: "model.fillet", default: "\"xie2018\"", doc: "fillet-foundation fit: \"xie2018\" (Table A.1) | \"sainsot2004\"", range: None },
    KeyDoc { path: "model.tooth_modulus", default: "from fidelity (paper: \"E\", high: \"plane_strain_full\")", doc: "modulus: \"E\" (the paper) | \"plane_strain\" (E/(1−ν²) in the three beam terms) | \"plane_strain_full\" (E/(1−ν²) in bending, axial, fillet foundation and coupling; shear with G; docs/model.md §23.3)", range: None },
    KeyDoc { path: "model.coupling_side", default: "\"opposite\"", doc: "which neighbour Xie's tooth 2 is: \"opposite\" | \"loaded_flank\"", range: None },
    KeyDoc { path: "model.evaluation", default: "\"interpolated\"", doc: "beam integrals: \"interpolated\" (fast) | \"reference\" (adaptive quadrature per position)", range: None },
    KeyDoc { path: "model.tooth_form", default: "from fidelity (paper: \"chen_shao\", high: \"generated\")", doc: "tooth model: \"chen_shao\" (the paper: straight root below the base circle) | \"generated\" (rack-generated involute + trochoidal fillet, docs/model.md §12; undercut is an error)", range: None },
    KeyDoc { path: "model.extended_contact", default: "from fidelity (paper: false, high: true)", doc: "contact outside the path of contact: the tip corners of the approaching and the leaving tooth against the mating flanks, with their gaps from the exact geometry (docs/model.md §23.2)", range: None },
    KeyDoc { path: "model.slices", default: "1 spur, 40 helical or with lead modifications", doc: "slices across the face width, each a contact of its own (docs/model.md §22); from 40 to 80 slices K_mesh, LSTE peak-to-peak and K_Hβ change by ≤ 1 % (convergence study there)", range: Some(Range::closed(1.0, 200.0)) },
    KeyDoc { path: "model.slice_coupling", default: "true", doc: "elastic (Pasternak) coupling of the slices of one tooth (docs/model.md §22.4); false = independent slices (ISO 6336's face-load-factor assumption)", range: None },
    KeyDoc { path: "sweep.positions_per_cycle", default: "360", doc: "positions per mesh cycle", range: Some(Range::closed(2.0, 100_000_000.0)) },
    KeyDoc { path: "sweep.cycles", default: "1", doc: "number of mesh cycles (span = \"mesh_cycle\" only)", range: Some(Range::closed(1.0, 1_000_000.0)) },
    KeyDoc { path: "sweep.span", default: "\"mesh_cycle\"", doc: "\"mesh_cycle\" (cycles × one mesh cycle) | \"pinion_revolution\" (z_p cycles) | \"gear_revolution\" (z_g) | \"hunting_period\" (lcm(z_p, z_g))", range: None },
    KeyDoc { path: "tolerance.samples", default: "required with [tolerance]", doc: "Monte Carlo samples of the tolerance study (each solves one mesh cycle of the sweep)", range: Some(Range::closed(1.0, 10_000_000.0)) },
    KeyDoc { path: "tolerance.seed", default: "1", doc: "seed of the per-sample random streams (results are reproducible and order-independent)", range: None },
    KeyDoc { path: "tolerance.vary", default: "required with [tolerance]", doc: "varied deviations: [{ parameter, distribution = \"uniform\", low, high }] or [{ parameter, distribution = \"normal\", mean, std, low, high }] or, for pitch, [{ parameter, distribution = \"iso1328\", class }] (normal, σ = f_pT/3, truncated at ±f_pT of ISO 1328-1:2013 class 1 … 11); parameter = {pinion,gear}.tip_relief.{amplitude_um,length_mm} | {pinion,gear}.pitch_deviation.single_um (every tooth drawn, closed, accumulated) | {pinion,gear}.runout.{eccentricity_um,phase_deg} | profile_error.harmonics[K].{amplitude_um,phase_rad}, in the parameter's unit; per-tooth parameters need sweep.span of a revolution or more", range: None },
    KeyDoc { path: "dynamics.speed_rpm", default: "required with [dynamics]", doc: "pinion speed (rpm), or a list of speeds: a speed sweep, one steady state per speed", range: Some(Range::left_open(0.0, 1e6)) },
    KeyDoc { path: "dynamics.pinion_inertia_kg_m2", default: "steel disk", doc: "pinion polar inertia J_p (kg·m²); the steel disk: ρπ(R² − r_int²)W·(R² + r_int²)/2, R the pitch radius (a ring: the annulus from R to its rim R_o)", range: Some(Range::left_open(0.0, 1e6)) },
    KeyDoc { path: "dynamics.gear_inertia_kg_m2", default: "steel disk", doc: "gear polar inertia J_g (kg·m²); the steel disk as for the pinion", range: Some(Range::left_open(0.0, 1e6)) },
    KeyDoc { path: "dynamics.pinion_mass_kg", default: "steel disk", doc: "pinion mass (kg) for the bearing DOFs; the steel disk: ρπ(R² − r_int²)W", range: Some(Range::left_open(0.0, 1e6)) },
    KeyDoc { path: "dynamics.gear_mass_kg", default: "steel disk", doc: "gear mass (kg) for the bearing DOFs", range: Some(Range::left_open(0.0, 1e6)) },
    KeyDoc { path: "dynamics.density_kg_m3", default: "7850.0", doc: "density of the default disks ρ (kg/m³)", range: Some(Range::left_open(0.0, 1e5)) },
    KeyDoc { path: "dynamics.damping_ratio", default: "0.05", doc: "mesh damping ratio ζ: c = 2ζ sqrt(k_mean m_e), acting while a flank is in contact", range: Some(Range::closed(0.0, 1.0)) },
    KeyDoc { path: "dynamics.backlash_um", default: "100.0", doc: "normal backlash along the line of action b (µm): separated for −b ≤ d ≤ 0, back-side contact below", range: Some(Range::left_open(0.0, 1e5)) },
    KeyDoc { path: "dynamics.revolutions", default: "1.0", doc: "pinion revolutions recorded after the steady state (rounded up to whole excitation periods)", range: Some(Range::left_open(0.0, 1e3)) },
    KeyDoc { path: "dynamics.max_settling_revolutions", default: "50.0", doc: "most pinion revolutions spent reaching the steady state; past it the speed is recorded and flagged not steady", range: Some(Range::left_open(0.0, 1e5)) },
    KeyDoc { path: "dynamics.steps_per_mesh_cycle", default: "sweep.positions_per_cycle", doc: "time steps per mesh cycle (at least; never fewer than 32 per period of the highest natural frequency)", range: Some(Range::closed(16.0, 1e5)) },
    KeyDoc { path: "dynamics.steady_tolerance", default: "1e-6", doc: "steady when the state at a period start repeats within this fraction of F/k_mean (velocities scaled by ω_n)", range: Some(Range::left_open(0.0, 0.1)) },
    KeyDoc { path: "dynamics.bearing_stiffness_n_per_m", default: "none (rigid bearings)", doc: "bearing stiffness along the line of action (N/m), both gears: adds their translations (the 6-DOF model)", range: Some(Range::left_open(0.0, 1e14)) },
    KeyDoc { path: "dynamics.bearing_damping_ratio", default: "0.02", doc: "bearing damping ratio: c_b = 2ζ_b sqrt(k_b m)", range: Some(Range::closed(0.0, 1.0)) },
    KeyDoc { path: "dynamics.start", default: "\"static\"", doc: "each speed of a list starts from: \"static\" (the static solution, separate steady states) | \"continuation\" (the previous speed's end: a run-up or run-down in list order)", range: None },
    KeyDoc { path: "dynamics.spectrum_speed_rpm", default: "the first speed", doc: "speed whose time history (dynamics.csv) and DTE spectrum are written (the nearest listed speed)", range: Some(Range::left_open(0.0, 1e6)) },
    KeyDoc { path: "dynamics.history_speeds_rpm", default: "none", doc: "more speeds whose time histories are written to dynamics_histories.csv (the nearest listed speeds, at most 50)", range: Some(Range::left_open(0.0, 1e6)) },
    KeyDoc { path: "dynamics.iso_pitch_deviation_um", default: "0.0", doc: "ISO 6336-1 K_v method B: effective base-pitch deviation f_pb,eff (µm)", range: Some(Range::closed(0.0, 1e3)) },
    KeyDoc { path: "dynamics.iso_profile_deviation_um", default: "0.0", doc: "ISO 6336-1 K_v method B: effective profile form deviation f_fα,eff (µm)", range: Some(Range::closed(0.0, 1e3)) },
    KeyDoc { path: "dynamics.iso_tip_relief_um", default: "the larger tip relief", doc: "ISO 6336-1 K_v method B: tip relief C_a (µm)", range: Some(Range::closed(0.0, 1e3)) },
];

/// Keys of features that other gear types need and gearmesh does not model yet: a file that
/// uses one gets "… are not supported yet" instead of "unknown key". A key that becomes a real
/// input (an entry of [`KEYS`]) is no longer checked here, so its entry can simply be deleted.
pub const NOT_SUPPORTED_YET: &[(&str, &str)] = &[];

/// The message for a feature that is not modelled yet.
pub fn not_supported_yet(what: &str) -> String {
    format!("{what} are not supported yet: gearmesh models external spur and helical gears only")
}

/// Every concrete dotted key (with `{gear}` expanded to `pinion` and `gear`).
pub fn known_keys() -> Vec<String> {
    let mut out = Vec::new();
    for k in KEYS {
        if k.path.contains("{gear}") {
            out.push(k.path.replace("{gear}", "pinion"));
            out.push(k.path.replace("{gear}", "gear"));
        } else {
            out.push(k.path.to_string());
        }
    }
    out
}

/// Levenshtein distance (for "did you mean").
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The known key nearest to `key`.
pub fn nearest_key(key: &str) -> Option<String> {
    let known = known_keys();
    let mut tables: Vec<String> = known
        .iter()
        .flat_map(|k| {
            let parts: Vec<&str> = k.split('.').collect();
            (1..parts.len()).map(move |n| parts[..n].join("."))
        })
        .collect();
    tables.sort();
    tables.dedup();
    known
        .into_iter()
        .chain(tables)
        .map(|k| (edit_distance(key, &k), k))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// Most unknown keys reported one by one (each is located in the text and matched to its
/// nearest known key); the rest are counted in one more problem, so the check stays linear in
/// the size of the input.
pub const MAX_UNKNOWN_REPORTED: usize = 20;

/// The problem for a key name that holds a dot (`"load.torque_nm" = 400` in TOML, or
/// `cfg["load.torque_nm"]` in Python): one key of that name, which TOML does not split, so it
/// would otherwise be joined into a known path by the check and then ignored.
fn dotted_name_problem(prefix: &str, name: &str, text: &str) -> InputProblem {
    let meant = if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    };
    let shown = if prefix.is_empty() {
        format!("\"{name}\"")
    } else {
        format!("{prefix}.\"{name}\"")
    };
    let (table, leaf) = meant.rsplit_once('.').unwrap_or(("", &meant));
    InputProblem {
        key: shown,
        value: String::new(),
        message: format!(
            "is one key whose name contains a dot (a quoted key, or a dict key with a dot), not `{meant}`: write `{leaf} = …` under [{table}] or the dotted key unquoted (`{meant} = …`; in Python nested dicts)"
        ),
        location: locate_key(text, name),
    }
}

/// Reports every key of `table` that is not a known key (the `[study]` table is free-form and
/// checked by the front end; harmonics are checked by their own type), the first
/// [`MAX_UNKNOWN_REPORTED`] one by one and a count of the rest.
pub fn check_unknown_keys(table: &toml::Table, text: &str, out: &mut Vec<InputProblem>) {
    let known = known_keys();
    let before = out.len();
    walk_keys(table, "", &known, text, out);
    let unknown = out.len() - before;
    if unknown > MAX_UNKNOWN_REPORTED {
        out.truncate(before + MAX_UNKNOWN_REPORTED);
        out.push(InputProblem {
            key: "input".into(),
            value: String::new(),
            message: format!(
                "and {} more unknown or misplaced keys (the first {MAX_UNKNOWN_REPORTED} are listed)",
                unknown - MAX_UNKNOWN_REPORTED
            ),
            location: None,
        });
    }
}

/// [`check_unknown_keys`] under `prefix`; problems past [`MAX_UNKNOWN_REPORTED`] are pushed
/// without their location and suggestion (they are only counted).
fn walk_keys(
    t: &toml::Table,
    prefix: &str,
    known: &[String],
    text: &str,
    out: &mut Vec<InputProblem>,
) {
    {
        let walk = walk_keys;
        for (k, v) in t {
            let cheap = out.len() >= MAX_UNKNOWN_REPORTED;
            if k.contains('.') {
                out.push(if cheap {
                    InputProblem {
                        key: k.clone(),
                        value: String::new(),
                        message: String::new(),
                        location: None,
                    }
                } else {
                    dotted_name_problem(prefix, k, text)
                });
                continue;
            }
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            if path == "study"
                || path == "profile_error.harmonics"
                || path == "tolerance.vary"
                || path == "pinion.tooth"
                || path == "gear.tooth"
            {
                continue;
            }
            let is_leaf = known.contains(&path);
            if !is_leaf {
                if let Some((_, what)) = NOT_SUPPORTED_YET.iter().find(|(k, _)| *k == path) {
                    out.push(InputProblem {
                        key: path.clone(),
                        value: String::new(),
                        message: not_supported_yet(what),
                        location: locate_key(text, &path),
                    });
                    continue;
                }
            }
            let is_table = known.iter().any(|kk| kk.starts_with(&format!("{path}.")));
            match v {
                toml::Value::Table(sub) if is_table => walk(sub, &path, known, text, out),
                // An array of tables of a table key (`[[pinion.crack]]`): each as the table.
                toml::Value::Array(items)
                    if is_table && items.iter().all(toml::Value::is_table) =>
                {
                    for item in items.iter().filter_map(toml::Value::as_table) {
                        walk(item, &path, known, text, out);
                    }
                }
                _ if is_leaf => {}
                _ if is_table => {
                    // A known table given as a value (`pinion = [1, 2]`): say what it must be.
                    let mut subkeys: Vec<&str> = known
                        .iter()
                        .filter_map(|kk| kk.strip_prefix(&format!("{path}.")))
                        .map(|rest| rest.split('.').next().unwrap_or(rest))
                        .collect();
                    subkeys.dedup();
                    let shown = subkeys
                        .iter()
                        .take(4)
                        .copied()
                        .collect::<Vec<_>>()
                        .join(", ");
                    out.push(InputProblem {
                        key: path.clone(),
                        value: v.to_string(),
                        message: format!(
                            "expected a table ([{path}] with keys such as {shown}), got {} {}",
                            if matches!(v, toml::Value::Array(_) | toml::Value::Integer(_)) {
                                "an"
                            } else {
                                "a"
                            },
                            v.type_str()
                        ),
                        location: locate_key(text, &path),
                    });
                }
                _ if cheap => out.push(InputProblem {
                    key: path.clone(),
                    value: String::new(),
                    message: "unknown key".into(),
                    location: None,
                }),
                _ => {
                    let hint = nearest_key(&path)
                        .map(|n| format!(" (did you mean `{n}`?)"))
                        .unwrap_or_default();
                    out.push(InputProblem {
                        key: path.clone(),
                        value: String::new(),
                        message: format!("unknown key{hint}"),
                        location: locate_key(text, &path),
                    });
                }
            }
        }
    }
}

/// The TOML type a key expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expected {
    /// An integer (`40`).
    Integer,
    /// A number (`40` or `40.5`).
    Number,
    /// `true` or `false`.
    Boolean,
    /// A quoted string.
    Text,
    /// An array of numbers.
    Numbers,
    /// An array of inline tables (checked entry by entry where its fields are known).
    Tables,
    /// A number or an array of numbers (a speed or a list of speeds).
    NumberOrNumbers,
}

impl Expected {
    fn words(self) -> &'static str {
        match self {
            Self::Integer => "an integer",
            Self::Number => "a number",
            Self::Boolean => "true or false",
            Self::Text => "a quoted string",
            Self::Numbers => "an array of numbers",
            Self::Tables => "an array of inline tables",
            Self::NumberOrNumbers => "a number or an array of numbers",
        }
    }

    fn accepts(self, v: &toml::Value) -> bool {
        use toml::Value as V;
        match (self, v) {
            (Self::Integer, V::Integer(_)) => true,
            (Self::Number, V::Integer(_) | V::Float(_)) => true,
            (Self::Boolean, V::Boolean(_)) => true,
            (Self::Text, V::String(_)) => true,
            (Self::Numbers, V::Array(a)) => a.iter().all(|x| Self::Number.accepts(x)),
            (Self::Tables, V::Array(a)) => a.iter().all(|x| matches!(x, V::Table(_))),
            (Self::NumberOrNumbers, v) => Self::Number.accepts(v) || Self::Numbers.accepts(v),
            _ => false,
        }
    }
}

/// The type a concrete dotted key expects (`pinion.teeth` → [`Expected::Integer`]); `None` for
/// an unknown key or a table.
pub fn expected_type(path: &str) -> Option<Expected> {
    let generic = path
        .strip_prefix("pinion.")
        .or_else(|| path.strip_prefix("gear."))
        .map(|rest| format!("{{gear}}.{rest}"));
    let doc = KEYS
        .iter()
        .find(|k| k.path == path || Some(k.path) == generic.as_deref())?;
    let leaf = doc.path;
    Some(match leaf {
        "{gear}.teeth"
        | "sweep.positions_per_cycle"
        | "sweep.cycles"
        | "tolerance.samples"
        | "tolerance.seed"
        | "dynamics.steps_per_mesh_cycle"
        | "model.slices" => Expected::Integer,
        "dynamics.speed_rpm" => Expected::NumberOrNumbers,
        "model.coupling"
        | "model.extended_contact"
        | "model.slice_coupling"
        | "{gear}.internal" => Expected::Boolean,
        "model.contact" | "model.tooth_modulus" | "model.tooth_form" => Expected::Text,
        "profile_error.harmonics" | "tolerance.vary" | "{gear}.tooth" => Expected::Tables,
        "{gear}.pitch_deviation.cumulative_um"
        | "{gear}.pitch_deviation.single_um"
        | "dynamics.history_speeds_rpm" => Expected::Numbers,
        _ if leaf.starts_with("{gear}.profile_deviation.") => Expected::Numbers,
        _ if doc.default.starts_with('"') => Expected::Text,
        _ => Expected::Number,
    })
}

/// How a value was given, for a type error (`40.5`, `"forty"`, `a table`).
fn given(v: &toml::Value) -> String {
    match v {
        toml::Value::Table(_) => "a table".into(),
        toml::Value::Array(_) => format!("the array {v}"),
        _ => v.to_string(),
    }
}

/// Appends a problem for every value whose TOML type does not fit its key (all of them, with
/// the dotted key, what was given and what is expected: `pinion.teeth: expected an integer,
/// got 40.5`). Entries of `profile_error.harmonics` and `tolerance.vary` are checked field by
/// field (`profile_error.harmonics[0].order`).
pub fn check_types(table: &toml::Table, text: &str, out: &mut Vec<InputProblem>) {
    fn push(out: &mut Vec<InputProblem>, text: &str, path: &str, e: Expected, v: &toml::Value) {
        out.push(InputProblem {
            key: path.to_string(),
            value: String::new(),
            message: format!("expected {}, got {}", e.words(), given(v)),
            location: locate_key(text, path),
        });
    }
    fn entries(
        out: &mut Vec<InputProblem>,
        text: &str,
        path: &str,
        v: &toml::Value,
        fields: &[(&str, Expected)],
    ) {
        let Some(a) = v.as_array() else { return };
        for (i, item) in a.iter().enumerate() {
            let Some(t) = item.as_table() else { continue };
            for (name, e) in fields {
                if let Some(x) = t.get(*name) {
                    if !e.accepts(x) {
                        push(out, text, &format!("{path}[{i}].{name}"), *e, x);
                    }
                }
            }
        }
    }
    fn walk(t: &toml::Table, prefix: &str, text: &str, out: &mut Vec<InputProblem>) {
        for (k, v) in t {
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            if path == "study" {
                continue;
            }
            match (expected_type(&path), v) {
                (None, toml::Value::Table(sub)) => walk(sub, &path, text, out),
                (None, _) => {}
                (Some(e), v) if !e.accepts(v) => push(out, text, &path, e, v),
                (Some(_), v) if path == "profile_error.harmonics" => entries(
                    out,
                    text,
                    &path,
                    v,
                    &[
                        ("order", Expected::Integer),
                        ("amplitude_um", Expected::Number),
                        ("phase_rad", Expected::Number),
                    ],
                ),
                (Some(_), v) if path == "tolerance.vary" => entries(
                    out,
                    text,
                    &path,
                    v,
                    &[
                        ("parameter", Expected::Text),
                        ("distribution", Expected::Text),
                        ("low", Expected::Number),
                        ("high", Expected::Number),
                        ("mean", Expected::Number),
                        ("std", Expected::Number),
                    ],
                ),
                _ => {}
            }
        }
    }
    walk(table, "", text, out);
}

#[cfg(test)]
mod type_tests {
    use crate::spec::parse_toml;

    const GOOD: &str = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                        [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
                        [gear]\nteeth = 40\nbore_radius_mm = 6.0\n";

    #[test]
    fn every_type_error_is_reported_with_key_given_and_expected() {
        let text = GOOD
            .replacen("teeth = 40", "teeth = 40.5", 1)
            .replace("face_width_mm = 20.0", "face_width_mm = \"wide\"")
            + "[model]\ncoupling = \"yes\"\n[profile_error]\nharmonics = [{ order = 2.5, amplitude_um = 1.0 }]\n";
        let e = parse_toml(&text).unwrap_err();
        let shown: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
        let expect = [
            "line 3, column 1: pair.face_width_mm: expected a number, got \"wide\"",
            "line 5, column 1: pinion.teeth: expected an integer, got 40.5",
            "line 11, column 1: model.coupling: expected true or false, got \"yes\"",
            "profile_error.harmonics[0].order: expected an integer, got 2.5",
        ];
        assert_eq!(shown.len(), expect.len(), "{shown:#?}");
        for x in expect {
            assert!(shown.iter().any(|s| s == x), "{x} not in {shown:#?}");
        }
    }

    #[test]
    fn the_gear_key_is_located_under_its_own_table() {
        let text = GOOD.replace("[gear]\nteeth = 40", "[gear]\nteeth = -3.0");
        let e = parse_toml(&text).unwrap_err();
        assert_eq!(
            e.problems[0].to_string(),
            "line 8, column 1: gear.teeth: expected an integer, got -3.0"
        );
    }

    #[test]
    fn an_internal_gear_names_its_rim_and_refuses_a_bore() {
        let ring = |body: &str| {
            GOOD.replace(
                "[gear]\nteeth = 40\nbore_radius_mm = 6.0",
                &format!("[gear]\ninternal = true\nteeth = 80\n{body}"),
            )
        };
        let e = crate::Analysis::from_toml(&ring("bore_radius_mm = 6.0")).unwrap_err();
        let shown: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
        assert!(
            shown
                .iter()
                .any(|s| s
                    .starts_with("gear.bore_radius_mm = given: an internal gear has no hub bore")),
            "{shown:#?}"
        );
        assert!(
            shown
                .iter()
                .any(|s| s.starts_with("gear.rim_outer_radius_mm: is required")),
            "{shown:#?}"
        );
        let e = crate::Analysis::from_toml(&ring("rim_outer_radius_mm = 41.0")).unwrap_err();
        assert!(
            e.to_string()
                .contains("gear.rim_outer_radius_mm = 41: must lie in (41.2500, 82.5000) mm"),
            "{e}"
        );
        assert!(crate::Analysis::from_toml(
            &ring("rim_outer_radius_mm = 48.0")
                .replace("teeth = 80", "teeth = 80\naddendum_coeff = 0.8")
        )
        .is_ok());
        let e =
            crate::Analysis::from_toml(&GOOD.replace("[pinion]\n", "[pinion]\ninternal = true\n"))
                .unwrap_err();
        assert!(
            e.to_string()
                .contains("pinion.internal = true: only the gear of a pair can be internal"),
            "{e}"
        );
        let text = GOOD.replace("[gear]\nteeth = 40", "[gear]\nteeth = -80");
        let e = crate::Analysis::from_toml(&text).unwrap_err();
        assert_eq!(
            e.problems[0].to_string(),
            "gear.teeth = -80: must be positive: an internal gear is given with its positive tooth number and [gear] internal = true (docs/model.md §24)"
        );
    }

    #[test]
    fn tips_that_never_meet_say_so() {
        let text = GOOD.replace(
            "face_width_mm = 20.0",
            "face_width_mm = 20.0\ncenter_distance_mm = 43.5",
        );
        let e = crate::Analysis::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("pair.center_distance_mm = 43.5: at this centre distance the tips never reach the line of action together"), "{e}");
        assert!(!e.contains("contact ratio -"), "{e}");
    }

    #[test]
    fn a_missing_relief_length_says_missing() {
        let text = GOOD.replace("[gear]", "[pinion.tip_relief]\namplitude_um = 10.0\n[gear]");
        let e = crate::Analysis::from_toml(&text).unwrap_err().to_string();
        assert!(
            e.contains("pinion.tip_relief.length_mm: is required (the relief length"),
            "{e}"
        );
    }

    #[test]
    fn computed_values_are_rounded_for_display() {
        assert_eq!(crate::problems::shown(59.50000000000001), "59.5");
        assert_eq!(crate::problems::shown(0.1 + 0.2), "0.3");
        assert_eq!(crate::problems::shown(1e-12), "0.000000000001");
    }

    #[test]
    fn integers_are_numbers() {
        assert!(parse_toml(&GOOD.replace("module_mm = 1.0", "module_mm = 1")).is_ok());
    }
}
