//! Reference text generated from the definitions the program uses (the input keys of
//! [`gearmesh::keys::KEYS`], the output columns of [`crate::export`]), so the README and
//! `gearmesh reference` cannot drift from the code (a test compares them).

use gearmesh::keys::KEYS;

/// The input-key reference as a Markdown table.
pub fn keys_markdown() -> String {
    let mut out =
        String::from("| key | default | range | meaning (unit) |\n| --- | --- | --- | --- |\n");
    for k in KEYS {
        let path = k.path.replace("{gear}", "pinion/gear");
        // The fixed range the checks read (keys::KEYS); bounds that depend on the geometry are
        // in the meaning and in docs/input.md.
        let range = k.range.map(|r| r.to_string()).unwrap_or_default();
        out.push_str(&format!(
            "| `{path}` | {} | {range} | {} |\n",
            code_if_toml(k.default),
            k.doc.replace('|', "\\|")
        ));
    }
    out.push_str("| `study.key` | none |  | the dotted key a parameter study varies, e.g. `\"load.torque_nm\"` |\n");
    out.push_str("| `study.keys` | none |  | instead of `study.key`: several keys varied together, each variant writing its value into every one, e.g. `[\"pinion.tip_relief.amplitude_um\", \"gear.tip_relief.amplitude_um\"]` (named `pinion+gear.REST` in the outputs for the same key of both gears, else `key1+key2`) |\n");
    out.push_str(&format!(
        "| `study.values` | none |  | the values of the study, 1 to {} of them, each replacing `study.key` |\n",
        crate::config::MAX_VARIANTS
    ));
    out
}

fn code_if_toml(default: &str) -> String {
    let is_literal = default.parse::<f64>().is_ok()
        || default.starts_with('"')
        || default.starts_with('[')
        || default == "true"
        || default == "false";
    if is_literal {
        format!("`{default}`")
    } else {
        default.to_string()
    }
}

/// Meaning and unit of every column of `mesh.csv`.
pub const MESH_COLUMN_DOCS: &[(&str, &str)] = &[
    (
        "angle_deg",
        "pinion angle θ (degrees), 0 where a pair enters contact at A",
    ),
    (
        "k_mesh_n_per_m",
        "mesh stiffness K_mesh = F/(LSTE − NSTE) (N/m)",
    ),
    (
        "nste_um",
        "no-load static transmission error (µm along the line of action)",
    ),
    (
        "lste_um",
        "loaded static transmission error (µm along the line of action)",
    ),
    ("loaded_pairs", "number of tooth pairs carrying load"),
    (
        "face_load_factor",
        "largest line load over the mean line load F/(total length of the contact lines in the zone) (–; docs/model.md §22.6): unsliced, pairs × the largest pair share; sliced, the largest slice value (not mesh-independent)",
    ),
    (
        "k_h_beta",
        "ISO 6336-1 face load factor K_Hβ = max w / mean w, w the load per unit face width summed over the contact lines, over b/20 face strips (–; 1 unsliced; docs/model.md §22.6)",
    ),
    (
        "s{k}_mm",
        "position of pair k on the line of action, from N1 (mm; sliced pairs: its centre of load Σ F_j s_j/Σ F_j); blank outside the zone",
    ),
    ("f{k}_n", "force on pair k (N; sliced pairs: summed over its slices)"),
    ("lsr{k}", "load share of pair k, F_k/F (–)"),
];

/// Meaning and unit of every column of `components.csv`.
pub const COMPONENT_COLUMN_DOCS: &[(&str, &str)] = &[
    ("angle_deg", "pinion angle θ (degrees)"),
    ("pair", "pair number k (1 = the pair that entered last)"),
    (
        "slice",
        "face slice j of the contact (1 … model.slices; 1 for an unsliced pair)",
    ),
    (
        "face_position_mm",
        "face coordinate of the slice centre from the face centre (mm; 0 unsliced)",
    ),
    ("s_mm", "position on the line of action from N1 (mm)"),
    ("loaded", "1 if the contact carries load, else 0"),
    ("force_n", "force on the contact (N)"),
    (
        "bending_pinion_m_per_n",
        "bending compliance of the pinion tooth (m/N)",
    ),
    (
        "shear_pinion_m_per_n",
        "shear compliance of the pinion tooth (m/N)",
    ),
    (
        "axial_pinion_m_per_n",
        "axial compression compliance of the pinion tooth (m/N)",
    ),
    (
        "fillet_pinion_m_per_n",
        "fillet-foundation compliance of the pinion tooth (m/N)",
    ),
    (
        "bending_gear_m_per_n",
        "bending compliance of the gear tooth (m/N)",
    ),
    (
        "shear_gear_m_per_n",
        "shear compliance of the gear tooth (m/N)",
    ),
    (
        "axial_gear_m_per_n",
        "axial compression compliance of the gear tooth (m/N)",
    ),
    (
        "fillet_gear_m_per_n",
        "fillet-foundation compliance of the gear tooth (m/N)",
    ),
    (
        "coupling_pinion_prev_m_per_n",
        "pinion-body coupling with pair k−1 (m/N); blank if none",
    ),
    (
        "coupling_pinion_next_m_per_n",
        "pinion-body coupling with pair k+1 (m/N)",
    ),
    (
        "coupling_gear_prev_m_per_n",
        "gear-body coupling with pair k−1 (m/N)",
    ),
    (
        "coupling_gear_next_m_per_n",
        "gear-body coupling with pair k+1 (m/N)",
    ),
    (
        "contact_m_per_n",
        "Hertzian contact compliance (m/N); blank for nonlinear contact",
    ),
    ("contact_deflection_um", "Hertzian contact deflection (µm)"),
    (
        "deviation_pinion_um",
        "pinion deviation at the contact point (µm, + = material removed)",
    ),
    (
        "deviation_gear_um",
        "gear deviation at the contact point (µm)",
    ),
    ("profile_error_um", "Eq. 23 profile error of the pair (µm)"),
    (
        "lead_gap_um",
        "gap of the lead modifications and the misalignment at the slice (µm; docs/model.md §22.5)",
    ),
    (
        "deviation_total_um",
        "total deviation e of the contact (µm)",
    ),
    (
        "gap_um",
        "remaining gap of an unloaded pair to the LSTE (µm); 0 when loaded",
    ),
    (
        "zone",
        "0 on the path of contact; −1 the approaching tooth's tip corner before A, +1 the leaving tooth's after E (model.extended_contact, docs/model.md §23.2)",
    ),
];

/// Meaning and unit of the columns of `study.csv`, `study_summary.csv`, `table.csv`, the
/// dynamics tables, `unit_summary.csv` and a planetary set's tables.
pub const OTHER_COLUMN_DOCS: &[(&str, &str, &str)] = &[
    ("study.csv", "variant, value", "variant number (1-based) and its study value as written in TOML"),
    ("study.csv", "index", "position index i of the sweep"),
    ("study.csv", "angle_deg … loaded_pairs", "as in mesh.csv"),
    ("study.csv", "lsr{k}", "load share of pair k (–); blank outside the zone"),
    ("study_summary.csv", "variant, key, value", "variant number, studied key, value"),
    ("study_summary.csv", "k_mesh_mean_n_per_m, k_mesh_min_n_per_m, k_mesh_max_n_per_m", "mean, minimum, maximum of K_mesh (N/m)"),
    ("study_summary.csv", "lste_mean_um, lste_pp_um, nste_pp_um", "mean LSTE, peak-to-peak LSTE and NSTE (µm)"),
    ("study_summary.csv", "contact_ratio, multi_contact_fraction", "transverse contact ratio; fraction of positions with ≥ 2 loaded pairs"),
    ("table.csv", "theta_rad, angle_deg", "pinion angle on the uniform grid θ_j = j·(2π/z_p)/M, j = 0 … M (the last row repeats the first)"),
    ("table.csv", "k_mesh_n_per_m, nste_um, lste_um", "K_mesh (N/m), NSTE and LSTE (µm) at θ_j"),
    ("table.csv", "torque_nm, mesh_force_n", "the pinion torque T₀ (N·m) and mesh force F = T₀/r_b,p (N) of the variant: K_mesh is the secant stiffness at this load"),
    ("dynamics.csv", "time_s, angle_deg", "time (s) and pinion angle (degrees) from the start of the recorded steady state, at `dynamics.spectrum_speed_rpm`"),
    ("dynamics.csv", "dte_um, lste_um", "dynamic transmission error R_bp θ_p − R_bg θ_g and the quasi-static LSTE at the same angle (µm)"),
    ("dynamics.csv", "mesh_force_n, contact", "dynamic mesh force (N); contact state: drive, separated or back"),
    ("dynamics_sweep.csv", "speed_rpm, mesh_frequency_hz", "pinion speed (rpm); mesh frequency z_p n/60 (Hz)"),
    ("dynamics_sweep.csv", "dynamic_factor, iso_kv", "largest dynamic mesh force over the static one; ISO 6336-1 method B K_v"),
    ("dynamics_sweep.csv", "dte_mean_um, dte_pp_um, dte_rms_um", "mean, peak-to-peak and RMS about the mean of the DTE (µm)"),
    ("dynamics_sweep.csv", "contact_loss_fraction, back_side_fraction", "fraction of the record without drive-side contact; in back-side contact"),
    ("dynamics_sweep.csv", "force_min_n, steady, response_periods", "smallest mesh force (N); steady state reached; response period in excitation periods"),
    ("dynamics.csv", "dte_residual_um, dte_difference_um", "the DTE's residual signal (mesh harmonics and shaft orders 1, 2 of both gears removed) and difference signal (first-order sidebands removed too), µm (docs/model.md §27)"),
    ("dynamics_histories.csv", "speed_rpm", "with `dynamics.history_speeds_rpm`: the speed of each row's history; the other columns as dynamics.csv"),
    ("dynamics_sweep.csv", "fm0, fm4, na4", "condition indicators of the DTE record: FM0 = peak-to-peak / Σ mesh-harmonic amplitudes, FM4 = kurtosis of the difference signal, NA4 = kurtosis of the residual (blank when the residual is numerically zero)"),
    ("dynamics_sweep.csv", "dte_residual_rms_um, dte_difference_rms_um", "RMS of the residual and difference signals (µm)"),
    ("dynamics_sweep.csv", "sideband_level_pinion, sideband_level_gear", "Σ of the 10 + 10 sidebands f_m ± k f_r of each shaft over the amplitude at f_m (–)"),
    ("dynamics_sweep.csv", "fm4_healthy, na4_healthy, dte_residual_rms_healthy_um, sideband_level_pinion_healthy, sideband_level_gear_healthy", "with faults: the same of the healthy twin (the input without its faults) at the same speed"),
    ("dynamics_spectra.csv", "speed_rpm, order, frequency_hz, mesh_harmonic", "one row per speed and order bin: order of the pinion speed, its frequency (Hz) and order / z_p; up to 4 mesh harmonics + 11 orders; `.parquet` with `--format parquet`"),
    ("dynamics_spectra.csv", "dte_amplitude_um, dte_phase_deg", "DTE amplitude (µm) and phase (degrees) of A cos(order·θ + φ), θ the pinion angle of the record"),
    ("dynamics_spectra.csv", "mesh_force_amplitude_n, mesh_force_phase_deg", "dynamic mesh force amplitude (N) and phase (degrees)"),
    ("dynamics_spectra.csv", "bearing_force_pinion_amplitude_n, bearing_force_pinion_phase_deg, bearing_force_gear_amplitude_n, bearing_force_gear_phase_deg", "with bearings: the bearing force k_b y + c_b ẏ along the line of action of each gear (N, degrees)"),
    ("dynamics_spectra.csv", "dte_amplitude_healthy_um", "with faults: the healthy twin's DTE amplitude (µm)"),
    ("dynamics_sidebands.csv", "speed_rpm, shaft, mesh_harmonic, sideband", "one row per speed, modulating shaft (pinion or gear), mesh harmonic m = 1 … 3 and sideband k = −10 … 10 (not 0)"),
    ("dynamics_sidebands.csv", "order, frequency_hz", "m z_p + k (pinion) or m z_p + k z_p/z_g (gear) orders of the pinion speed, and the frequency (Hz)"),
    ("dynamics_sidebands.csv", "dte_amplitude_um, relative_to_mesh_db, dte_amplitude_healthy_um", "DTE amplitude (µm), 20 log10 of it over the amplitude at m f_m (dB; blank at zero), the healthy twin's amplitude (µm, with faults)"),
    ("lste_signals.csv", "angle_deg, lste_residual_um, lste_difference_um", "a run over a pinion revolution or the hunting period: per position the quasi-static LSTE's residual and difference signals (µm; docs/model.md §27)"),
    ("lste_signals.csv", "lste_residual_healthy_um, lste_difference_healthy_um", "with faults: the healthy twin's (µm)"),
    ("sidebands.csv", "lste_amplitude_um, lste_amplitude_healthy_um", "a run over a pinion revolution or the hunting period: the same sidebands of the quasi-static LSTE (columns shaft … relative_to_mesh_db as dynamics_sidebands.csv, without speed)"),
    ("unit_summary.csv", "stage, folder, name, input", "a gear unit's stage (1-based, input first), its sub-folder `stage{k}`, name and pair file (blank inline; docs/input.md §7)"),
    ("unit_summary.csv", "pinion_teeth, gear_teeth, ratio", "z1, z2 and u = z2/z1"),
    ("unit_summary.csv", "pinion_torque_nm, pinion_speed_rpm, mesh_frequency_hz", "the stage's pinion torque (N·m) and speed (rpm) carried through the ratios without losses (docs/model.md §25), f_z = z1·n1/60 (Hz); speed and f_z blank without `unit.input_speed_rpm`"),
    ("unit_summary.csv", "contact_ratio, overlap_ratio, total_contact_ratio", "ε_α, ε_β, ε_γ"),
    ("unit_summary.csv", "k_mesh_mean_n_per_m, lste_pp_um, k_h_beta_max", "mean K_mesh (N/m), peak-to-peak LSTE (µm), ISO 6336-1 K_Hβ over b/20 strips, as in the stage's summary.json"),
    ("unit_summary.csv", "iso_k_h_beta, iso_c_gamma_alpha_n_per_mm_um", "ISO 6336-1:2019 method C K_Hβ (summary.json's `iso6336.k_h_beta`) and method B mesh stiffness c_γα (N/(mm·µm)) at the stage's torque"),
    ("unit_summary.csv", "iso_kv, dynamic_factor", "with `[dynamics]` only (blank otherwise): ISO 6336-1 method B K_v and the dynamic model's largest over static mesh force at the stage's speed"),
    ("planetary_meshes.csv", "mesh, planet, phase_mesh_cycles", "a planetary set's mesh (`sun-planet n`, `planet n-ring`), its planet (1-based) and its lag behind sun–planet mesh 1 in mesh cycles, [0, 1) (docs/model.md §26.2)"),
    ("planetary_meshes.csv", "force_n, k_mesh_mean_n_per_m, k_mesh_min_n_per_m, k_mesh_max_n_per_m", "the mesh force of its planet (N) and its K_mesh over one mesh cycle (N/m)"),
    ("planetary_meshes.csv", "lste_mean_um, lste_pp_um", "mean and peak-to-peak LSTE of the mesh (µm)"),
    ("planetary_trace.csv", "position, tau_mesh_cycles, mesh, k_mesh_n_per_m, lste_um", "every mesh at set time τ = position/n (mesh cycles of sun–planet 1), each at its phase: K_mesh (N/m), LSTE (µm)"),
    ("planet_loads.csv", "planet, angle_deg, pin_error_tangential_um, pin_error_radial_um", "planet (1-based), its angle ψ (°) and pin position errors (µm)"),
    ("planet_loads.csv", "load_n, load_ratio", "its mesh force (N) from the load sharing (docs/model.md §26.3) and that over the mean"),
    ("net_excitation.csv", "member, direction, mesh_order, amplitude, unit, frequency_hz", "sun, ring or carrier; torque, x or y; order l of the mesh frequency; amplitude of the phased net excitation in `unit` (N·m for torque, N for x, y; docs/model.md §26.4); l·f_m (Hz) with an input speed"),
    ("modes.csv", "frequency_hz, type, multiplicity", "natural frequency (Hz) of Lin & Parker's model, rotational, translational or planet, and how many modes share it (docs/model.md §26.5)"),
    ("modes.csv", "central_rotation_share, central_translation_share", "share of the modes' kinetic energy in the sun's, ring's and carrier's rotation and translation"),
    ("load_sharing.csv", "pin_error_tangential_um, load_sharing_factor_fixed_sun, load_sharing_factor_floating_sun", "planet 1's tangential pin error (µm) and K_γ with a fixed and a floating sun"),
    ("planetary_dynamics.csv", "speed_rpm, mesh_frequency_hz, dynamic_factor", "a planetary set with `[dynamics]`: the input member's speed (rpm), the mesh frequency (Hz) and the largest dynamic over static mesh force of the set's meshes (docs/model.md §26.6)"),
    ("planetary_dynamics.csv", "load_sharing_factor_dynamic, load_sharing_factor_static", "max over time and planets of N F_sn(t)/Σ F_sm(t) (Kahraman 1994), and the static one of the same model (compliant pins)"),
    ("planetary_dynamics.csv", "contact_loss_fraction, steady, response_periods, steps_per_mesh_cycle", "the largest share of time steps a mesh spent with its drive flanks apart, whether the speed reached a steady state, its period in mesh cycles and the time steps per mesh cycle"),
    ("planetary_dynamic_meshes.csv", "speed_rpm, mesh, static_force_n, mean_force_n, max_force_n, min_force_n", "one row per speed and mesh: the static load in the dynamic model and the mean, largest and smallest dynamic mesh force (N)"),
    ("planetary_dynamic_meshes.csv", "dynamic_factor, contact_loss_fraction", "the mesh's largest over static force and its share of time steps with the drive flanks apart"),
    ("planetary_dynamic_spectra.csv", "speed_rpm, member, direction, mesh_order, frequency_hz", "one row per speed, central member (sun, ring, carrier), direction (x, y: bearing force; torque: the fixed member's support) and mesh order 1 … 10, with its frequency (Hz)"),
    ("planetary_dynamic_spectra.csv", "amplitude, unit, mean, rms", "the amplitude of that order, its unit (N, or N·m for torque), and the channel's mean and RMS fluctuation over the record"),
];

/// The output-column reference as Markdown.
pub fn columns_markdown() -> String {
    let mut out = String::from("`mesh.csv` (one row per position; `{k}` = 1 … the most pairs in the zone):\n\n| column | meaning (unit) |\n| --- | --- |\n");
    for (c, d) in MESH_COLUMN_DOCS {
        out.push_str(&format!("| `{c}` | {d} |\n"));
    }
    out.push_str("\n`components.csv` (one row per position and pair in the zone):\n\n| column | meaning (unit) |\n| --- | --- |\n");
    for (c, d) in COMPONENT_COLUMN_DOCS {
        out.push_str(&format!("| `{c}` | {d} |\n"));
    }
    out.push_str(
        "\nStudies and exports:\n\n| file | columns | meaning (unit) |\n| --- | --- | --- |\n",
    );
    for (f, c, d) in OTHER_COLUMN_DOCS {
        let c = c
            .split(", ")
            .map(|x| format!("`{x}`"))
            .collect::<Vec<_>>()
            .join(", ");
        out.push_str(&format!("| `{f}` | {c} | {d} |\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::{COMPONENT_COLUMNS, STUDY_SUMMARY_COLUMNS, TABLE_COLUMNS};

    #[test]
    fn every_component_column_is_documented_in_order() {
        let documented: Vec<&str> = COMPONENT_COLUMN_DOCS.iter().map(|d| d.0).collect();
        assert_eq!(documented, COMPONENT_COLUMNS);
    }

    #[test]
    fn every_other_column_is_documented() {
        let text = columns_markdown();
        for c in STUDY_SUMMARY_COLUMNS
            .iter()
            .chain(&TABLE_COLUMNS)
            .chain(&crate::dynamics_out::HISTORY_COLUMNS)
            .chain(&crate::dynamics_out::SWEEP_COLUMNS)
            .chain(&crate::dynamics_out::SWEEP_HEALTHY_COLUMNS)
            .chain(&crate::unit::UNIT_SUMMARY_COLUMNS)
        {
            assert!(text.contains(&format!("`{c}`")), "{c}");
        }
        use crate::signatures_out::{SidebandTable, SignalsTable, SpectraTable};
        use crate::table::Columns;
        let tables = [
            SpectraTable {
                bearings: true,
                healthy: true,
            }
            .columns(),
            SidebandTable {
                dynamic: true,
                healthy: true,
            }
            .columns(),
            SidebandTable {
                dynamic: false,
                healthy: true,
            }
            .columns(),
            SignalsTable { healthy: true }.columns(),
        ];
        for c in tables.iter().flatten() {
            assert!(text.contains(&format!("`{}`", c.name)), "{}", c.name);
        }
    }

    #[test]
    fn every_planetary_column_is_documented() {
        use crate::planetary::{
            MeshTable, ModeTable, NetTable, PlanetLoadTable, SharingTable, TraceTable,
        };
        use crate::table::Columns;
        let text = columns_markdown();
        use crate::planetary_dynamics as pd;
        let tables: [Box<dyn Columns>; 9] = [
            Box::new(pd::SpeedTable),
            Box::new(pd::MeshTable),
            Box::new(pd::SpectrumTable),
            Box::new(MeshTable),
            Box::new(TraceTable),
            Box::new(PlanetLoadTable),
            Box::new(NetTable {
                mesh_frequency_hz: None,
            }),
            Box::new(ModeTable),
            Box::new(SharingTable),
        ];
        for t in tables {
            for c in t.columns() {
                assert!(text.contains(&format!("`{}`", c.name)), "{}", c.name);
            }
        }
    }
}
