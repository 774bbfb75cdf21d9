//! The report of `gearmesh check`: the derived geometry, the path of contact, the contact ratio
//! and the fitted-range warnings of every validated variant, as text for people or JSON for
//! scripts, without solving.

use std::fmt::Write as _;

use gearmesh::Gear;

use crate::config::{Loaded, Variant};

/// The report of every variant as JSON.
pub fn report_json(loaded: &Loaded) -> serde_json::Value {
    let variants: Vec<serde_json::Value> = loaded
        .variants
        .iter()
        .map(|v| {
            let a = &v.analysis;
            let prepared = a.prepare();
            serde_json::json!({
                "variant": v.number,
                "value": v.value_text(),
                "geometry": crate::export::geometry_json(a.pair()),
                "torque_nm": a.torque(),
                "mesh_force_n": a.force(),
                "positions": a.sweep().len(),
                "settings": a.settings(),
                "iso6336_method_b": gearmesh::iso6336::method_b(a.pair(), a.torque()),
                "iso6336_method_c_face_load": a.iso_face_load_factor(),
                "warnings": a.check_warnings(&prepared),
            })
        })
        .collect();
    serde_json::json!({
        "valid": true,
        "study": loaded.study.as_ref().map(|s| serde_json::json!({
            "key": s.key,
            "values": s.values.iter().map(crate::config::value_text).collect::<Vec<_>>(),
        })),
        "variants": variants,
    })
}

/// The report of every variant as text.
pub fn report_text(loaded: &Loaded) -> String {
    let mut s = String::new();
    match &loaded.study {
        Some(st) => {
            let _ = writeln!(
                s,
                "input is valid: study of {} with {} variants\n",
                st.key,
                loaded.variants.len()
            );
        }
        None => s.push_str("input is valid\n\n"),
    }
    for v in &loaded.variants {
        if let Some(st) = &loaded.study {
            let _ = writeln!(
                s,
                "── variant {}: {} = {}",
                v.number,
                st.key,
                v.value_text()
            );
        }
        variant_text(&mut s, v);
        s.push('\n');
    }
    s
}

/// One variant of the text report: the gear table, the path of contact, the contact ratio
/// and the face, the model options, the load and sweep, ISO 6336-1 and the warnings.
fn variant_text(s: &mut String, v: &Variant) {
    gear_table(s, v);
    path_text(s, v);
    contact_text(s, v);
    model_text(s, v);
    load_text(s, v);
}

/// The table of both gears' geometry.
fn gear_table(s: &mut String, v: &Variant) {
    let a = &v.analysis;
    let p = a.pair();
    let mm = |x: f64| format!("{:.4}", x * 1e3);
    let row = |s: &mut String, name: &str, f: &dyn Fn(&Gear) -> String| {
        let _ = writeln!(s, "  {name:<28}{:>12}{:>12}", f(&p.pinion), f(&p.gear));
    };
    let _ = writeln!(s, "  {:<28}{:>12}{:>12}", "", "pinion", "gear");
    row(s, "teeth z", &|g| g.teeth.to_string());
    // Stored transverse (× cos β, gearmesh::geometry::helical); shown as given, in units of m_n.
    let cos_beta = p.helix.helix_angle.cos();
    row(s, "profile shift x", &|g| {
        let x = format!("{:.6}", g.profile_shift / cos_beta);
        x.trim_end_matches('0').trim_end_matches('.').to_string()
    });
    row(s, "pitch radius R (mm)", &|g| mm(g.pitch_radius));
    row(s, "base radius R_b (mm)", &|g| mm(g.base_radius));
    row(s, "tip radius R_a (mm)", &|g| mm(g.tip_radius));
    row(s, "root radius R_f (mm)", &|g| mm(g.root_radius));
    let internal = p.is_internal();
    if internal {
        row(s, "bore r_int / rim R_o (mm)", &|g| mm(g.bore_radius));
    } else {
        row(s, "bore radius r_int (mm)", &|g| mm(g.bore_radius));
    }
    row(s, "root thickness (mm)", &|g| mm(g.root_thickness));
    let rim = if internal {
        "rim ratio |R_f − r_body|/h"
    } else {
        "rim ratio (R_f − r_int)/h"
    };
    row(s, rim, &|g| {
        let h = (g.tip_radius - g.root_radius).abs();
        format!("{:.3}", (g.root_radius - g.bore_radius).abs() / h)
    });
    row(s, "root below base circle", &|g| {
        if g.root_radius < g.base_radius {
            "yes"
        } else {
            "no"
        }
        .to_string()
    });
}

/// The centre distance, the line of action and (internal gears) the ring.
fn path_text(s: &mut String, v: &Variant) {
    let a = &v.analysis;
    let p = a.pair();
    let mm = |x: f64| format!("{:.4}", x * 1e3);
    let internal = p.is_internal();
    let _ = writeln!(
        s,
        "  centre distance a = {} mm, working pressure angle α_w = {:.4}°, face width W = {} mm",
        mm(p.center_distance),
        p.working_pressure_angle.to_degrees(),
        mm(p.face_width)
    );
    let _ = writeln!(
        s,
        "  line of action: N1N2 = {} mm, contact from s_A = {} mm to s_E = {} mm (length {} mm), base pitch p_b = {} mm",
        mm(p.n1n2),
        mm(p.s_a),
        mm(p.s_e),
        mm(p.s_e - p.s_a),
        mm(p.base_pitch)
    );
    if internal {
        let margin = gearmesh::validation::internal::trochoid_margin(p)
            .map_or("tip circles do not cross".to_string(), |m| {
                format!("trochoid-interference margin {m:.5} rad ≥ 0")
            });
        let _ = writeln!(
            s,
            "  internal gear (ring, docs/model.md §24): a = (R_bg − R_bp)/cos α_w, N2 at s = −N1N2; {margin}"
        );
    }
}

/// The contact ratio and the face (helix, slices).
fn contact_text(s: &mut String, v: &Variant) {
    let a = &v.analysis;
    let p = a.pair();
    let mm = |x: f64| format!("{:.4}", x * 1e3);
    let eps = p.contact_ratio;
    let frac = eps - eps.floor();
    let n = eps.floor() as u32;
    let _ = writeln!(
        s,
        "  contact ratio ε = {eps:.4}: {} pairs over {:.1} % of the mesh cycle, {} over {:.1} %",
        n + 1,
        100.0 * frac,
        n,
        100.0 * (1.0 - frac)
    );
    if !p.helix.is_spur() {
        let h = &p.helix;
        let _ = writeln!(
            s,
            "  helical: β = {:.4}° (base helix β_b = {:.4}°), normal module m_n = {} mm, α_n = {:.4}° → transverse m_t = {} mm, α_t = {:.4}°; overlap ratio ε_β = {:.4}, total contact ratio ε_γ = {:.4}; {} slices across the face{}",
            h.helix_angle.to_degrees(),
            h.base_helix_angle.to_degrees(),
            mm(h.normal_module),
            h.normal_pressure_angle.to_degrees(),
            mm(p.module),
            p.pressure_angle.to_degrees(),
            h.overlap_ratio,
            p.total_contact_ratio(),
            a.settings().slices,
            if a.settings().slice_coupling { " (Pasternak-coupled)" } else { " (independent)" }
        );
    } else if a.settings().slices > 1 {
        let _ = writeln!(
            s,
            "  face: {} slices{}",
            a.settings().slices,
            if a.settings().slice_coupling {
                " (Pasternak-coupled)"
            } else {
                " (independent)"
            }
        );
    }
}

/// The high-fidelity options (docs/model.md §23), when any is on.
fn model_text(s: &mut String, v: &Variant) {
    let a = &v.analysis;
    let st = a.settings();
    let weber = st.contact == gearmesh::stiffness::hertz::ContactModel::Weber;
    let full = st.tooth_modulus == gearmesh::model::ToothModulus::PlaneStrainFull;
    if weber || full || st.extended_contact {
        let _ = writeln!(
            s,
            "  model: {} contact, {}, {} (docs/model.md §23)",
            format!("{:?}", st.contact).to_lowercase(),
            if full {
                "plane strain in every elastic term"
            } else {
                "the beam-term modulus of model.tooth_modulus"
            },
            if st.extended_contact {
                "contact outside the path of contact (tip corners before A and after E)"
            } else {
                "contact on the path only"
            }
        );
    }
}

/// The load, the sweep, ISO 6336-1 method B and the warnings.
fn load_text(s: &mut String, v: &Variant) {
    let a = &v.analysis;
    let p = a.pair();
    let _ = writeln!(
        s,
        "  load: T0 = {} N·m on the pinion, F = T0/R_bp = {:.2} N along the line of action",
        a.torque(),
        a.force()
    );
    let _ = writeln!(
        s,
        "  sweep: {} positions per mesh cycle × {} cycle(s) = {} positions (Δθ = {:.6}°)",
        a.sweep().positions_per_cycle,
        a.sweep().cycles,
        a.sweep().len(),
        p.mesh_cycle_angle().to_degrees() / a.sweep().positions_per_cycle as f64
    );
    let iso = gearmesh::iso6336::method_b(a.pair(), a.torque());
    let _ = writeln!(
        s,
        "  ISO 6336-1 method B: c′ = {:.2} N/(mm·µm) ({:.3e} N/m), c_γα = {:.2} N/(mm·µm) ({:.3e} N/m) (C_M = {}, C_R = {}, C_B = {:.4}, E/E_st = {:.4}, low-load factor {:.4}; solid discs)",
        iso.c_single,
        iso.c_single_n_per_m,
        iso.c_mesh,
        iso.c_mesh_n_per_m,
        iso.c_m,
        iso.c_r,
        iso.c_b,
        iso.material_ratio,
        iso.low_load_factor
    );
    if let Some(cgb) = iso.c_gamma_beta {
        let _ = writeln!(
            s,
            "  ISO 6336-1 helical: c_γβ = 0.85 c_γα = {:.2} N/(mm·µm) ({:.3e} N/m); c′ includes cos β, q′ uses z_n = z/(cos² β_b cos β)",
            cgb,
            cgb * a.pair().face_width * 1e9
        );
    }
    let kc = a.iso_face_load_factor();
    let _ = writeln!(
        s,
        "  ISO 6336-1 method C: K_Hβ = {:.4} (f_ma = {:.2} µm, B2 = {}, F_βy = F_βx = {:.2} µm, c_γβ = {:.2} N/(mm·µm), F_m/b = {:.1} N/mm; K_A = K_v = 1, no running-in)",
        kc.k_h_beta,
        kc.f_ma_um,
        kc.b2,
        kc.f_beta_y_um,
        kc.c_gamma_beta,
        kc.line_load_n_per_mm
    );
    let warnings = a.check_warnings(&a.prepare());
    if warnings.is_empty() {
        s.push_str("  warnings: none\n");
    } else {
        for w in &warnings {
            let _ = writeln!(s, "  warning [{}]: {}", w.code, w.message);
        }
    }
}
