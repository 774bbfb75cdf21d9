//! The settings line under each figure title.

use crate::config::Variant;

/// The settings line under each figure title, leaving out what the study varies.
pub fn settings_line(v: &Variant, study_key: Option<&str>) -> String {
    let a = &v.analysis;
    let p = a.pair();
    let varied = |keys: &[&str]| {
        study_key.is_some_and(|k| {
            keys.iter()
                .any(|s| k == *s || k.ends_with(&format!(".{s}")))
        })
    };
    let mut items = Vec::new();
    let f = |x: f64| format!("{}", (x * 1e4).round() / 1e4);
    if !varied(&["teeth"]) {
        items.push(format!("z = {}/{}", p.pinion.teeth, p.gear.teeth));
    }
    let h = &p.helix;
    if !varied(&["module_mm"]) {
        if h.is_spur() {
            items.push(format!("m = {} mm", f(p.module * 1e3)));
        } else {
            items.push(format!("m_n = {} mm", f(h.normal_module * 1e3)));
        }
    }
    if !varied(&["pressure_angle_deg"]) {
        if h.is_spur() {
            items.push(format!("α₀ = {}°", f(p.pressure_angle.to_degrees())));
        } else {
            items.push(format!(
                "α_n = {}°",
                f(h.normal_pressure_angle.to_degrees())
            ));
        }
    }
    if !varied(&["helix_angle_deg"]) && !h.is_spur() {
        items.push(format!("β = {}°", f(h.helix_angle.to_degrees())));
    }
    if !varied(&["face_width_mm"]) {
        items.push(format!("W = {} mm", f(p.face_width * 1e3)));
    }
    if !varied(&["profile_shift"]) && (p.pinion.profile_shift != 0.0 || p.gear.profile_shift != 0.0)
    {
        items.push(format!(
            "x = {}/{}",
            f(p.pinion.profile_shift),
            f(p.gear.profile_shift)
        ));
    }
    if !varied(&["bore_radius_mm", "rim_outer_radius_mm"]) {
        let what = if p.is_internal() {
            "internal gear, r_int/R_o"
        } else {
            "r_int"
        };
        items.push(format!(
            "{what} = {}/{} mm",
            f(p.pinion.bore_radius * 1e3),
            f(p.gear.bore_radius * 1e3)
        ));
    }
    if !varied(&["torque_nm"]) {
        items.push(format!("T₀ = {} N·m", f(a.torque())));
    }
    let d = a.deviations();
    if !varied(&["amplitude_um", "length_mm", "length_measure", "shape"]) {
        let ca = |r: &Option<gearmesh::deviations::TipRelief>| r.map_or(0.0, |r| r.amplitude * 1e6);
        if d.pinion_relief.is_some() || d.gear_relief.is_some() {
            items.push(format!(
                "tip relief {}/{} µm",
                f(ca(&d.pinion_relief)),
                f(ca(&d.gear_relief))
            ));
        }
    }
    let s = a.settings();
    if !varied(&["contact"]) {
        items.push(format!("{:?} contact", s.contact).to_lowercase());
    }
    if !varied(&["coupling"]) {
        items.push(format!(
            "coupling {}",
            if s.coupling { "on" } else { "off" }
        ));
    }
    if !varied(&[
        "teeth",
        "profile_shift",
        "addendum_coeff",
        "module_mm",
        "pressure_angle_deg",
    ]) {
        if h.is_spur() {
            items.push(format!("ε = {:.3}", p.contact_ratio));
        } else {
            items.push(format!(
                "ε_α = {:.3}, ε_β = {:.3}",
                p.contact_ratio, h.overlap_ratio
            ));
        }
    }
    let l = a.lead();
    if !l.is_empty() {
        items.push(format!(
            "crowning {}/{} µm, F_βy = {} µm",
            f(l.pinion().crowning * 1e6),
            f(l.gear().crowning * 1e6),
            f(l.misalignment() * 1e6)
        ));
    }
    if s.slices > 1 {
        items.push(format!(
            "{} slices{}",
            s.slices,
            if s.slice_coupling { " (coupled)" } else { "" }
        ));
    }
    items.join(", ")
}
