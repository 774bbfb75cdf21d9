//! The modelled tooth outline of each gear as CSV and as an SVG drawing of one tooth with its
//! root, base, form, pitch and tip circles (docs/model.md §12: "see the tooth that is modelled").
//!
//! Entry point for the CLI: [`write_tooth_outlines`] writes `pinion_tooth.csv`,
//! `pinion_tooth.svg`, `gear_tooth.csv` and `gear_tooth.svg` into a folder.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use gearmesh::geometry::{tooth_outline, Gear, ToothForm, ToothOutline};
use gearmesh::Analysis;

use crate::output_dir::Staging;
use crate::Failure;

/// Points per segment of the outline (root arc, fillet, involute, half tip).
pub const OUTLINE_POINTS_PER_SEGMENT: usize = 120;

/// Writes the outline as CSV: `x_mm,y_mm,radius_mm,polar_angle_deg` (gear centre at the origin,
/// tooth centre line along +y).
pub fn write_outline_csv<W: Write>(mut w: W, outline: &ToothOutline) -> std::io::Result<()> {
    writeln!(w, "x_mm,y_mm,radius_mm,polar_angle_deg")?;
    for p in &outline.points {
        writeln!(
            w,
            "{:.9},{:.9},{:.9},{:.9}",
            p[0] * 1e3,
            p[1] * 1e3,
            p[0].hypot(p[1]) * 1e3,
            p[0].atan2(p[1]).to_degrees()
        )?;
    }
    w.flush()
}

/// An SVG drawing (pure string) of one tooth with arcs of its root, base, form, pitch and tip
/// circles, in mm, y up, with a legend. `title` names the gear.
pub fn outline_svg(outline: &ToothOutline, title: &str) -> String {
    let half = std::f64::consts::PI / f64::from(outline.teeth);
    // Bounding box of the tooth in mm (y up), padded.
    let xs = outline.points.iter().map(|p| p[0] * 1e3);
    let ys = outline.points.iter().map(|p| p[1] * 1e3);
    let (xmin, xmax) = xs.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let (ymin, ymax) = ys.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.08 * (xmax - xmin).max(ymax - ymin);
    let (x0, y0) = (xmin - pad, ymin - pad);
    let (wd, ht) = (xmax - xmin + 2.0 * pad, ymax - ymin + 2.0 * pad);
    let px = 800.0 / wd.max(ht);
    let (w_px, h_px) = (wd * px, ht * px + 90.0);
    // Maps mm (y up) to pixels (y down).
    let map = |x: f64, y: f64| ((x - x0) * px, (y0 + ht - y) * px);
    let stroke = (1.5f64).max(0.002 * px);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w_px:.0}" height="{h_px:.0}" viewBox="0 0 {w_px:.1} {h_px:.1}" font-family="sans-serif" font-size="14">"##
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="white"/>"##);
    let circles: [(&str, f64, &str, &str); 5] = [
        ("tip circle", outline.tip_radius, "#888888", "2 4"),
        ("pitch circle", outline.pitch_radius, "#2a9d2a", "8 4"),
        ("form circle", outline.form_radius, "#d07000", "6 3"),
        ("base circle", outline.base_radius, "#1f5fbf", "4 3"),
        ("root circle", outline.root_radius, "#b01818", ""),
    ];
    for (name, r, color, dash) in circles {
        let mut d = String::new();
        for i in 0..=200 {
            let t = -half + 2.0 * half * f64::from(i) / 200.0;
            let (x, y) = map(r * 1e3 * t.sin(), r * 1e3 * t.cos());
            let _ = write!(d, "{}{x:.2},{y:.2} ", if i == 0 { "M" } else { "L" });
        }
        let dash = if dash.is_empty() {
            String::new()
        } else {
            format!(r##" stroke-dasharray="{dash}""##)
        };
        let _ = writeln!(
            s,
            r##"<path d="{}" fill="none" stroke="{color}" stroke-width="1"{dash}><title>{name} {:.4} mm</title></path>"##,
            d.trim_end(),
            r * 1e3
        );
    }
    let mut d = String::new();
    for (i, p) in outline.points.iter().enumerate() {
        let (x, y) = map(p[0] * 1e3, p[1] * 1e3);
        let _ = write!(d, "{}{x:.2},{y:.2} ", if i == 0 { "M" } else { "L" });
    }
    let _ = writeln!(
        s,
        r##"<path d="{}" fill="#e8eef8" fill-opacity="0.6" stroke="black" stroke-width="{stroke:.2}"/>"##,
        d.trim_end()
    );
    let form = match outline.form {
        ToothForm::ChenShao => "paper's tooth (Chen & Shao 2011)",
        ToothForm::Generated => "rack-generated tooth",
    };
    let top = ht * px + 22.0;
    let _ = writeln!(
        s,
        r##"<text x="10" y="{top:.0}">{} — {}, z = {}</text>"##,
        escape(title),
        escape(form),
        outline.teeth
    );
    let mut lx = 10.0;
    for (name, r, color, _) in circles {
        let _ = writeln!(
            s,
            r##"<text x="{lx:.0}" y="{:.0}" fill="{color}">{name} {:.4}</text>"##,
            top + 24.0,
            r * 1e3
        );
        lx += 160.0;
    }
    let _ = writeln!(
        s,
        r##"<text x="10" y="{:.0}" fill="#555555">radii in mm; gear centre below, tooth centre line vertical</text>"##,
        top + 48.0
    );
    s.push_str("</svg>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes `{pinion,gear}_tooth.csv` and `{pinion,gear}_tooth.svg` for the analysed pair into
/// the folder `dir` and returns the paths written, by the rules of `gearmesh run --out`
/// ([`crate::output_dir`]): written into a staging folder and moved into place with a manifest;
/// an existing `dir` is replaced only when it holds exactly an earlier gearmesh output, a link
/// or a folder holding anything else is refused ([`crate::output_dir::OutputError::Refused`])
/// and left untouched, and no file is ever written through a link.
///
/// Wiring for `gearmesh check CONFIG --tooth-outline DIR`: after validating the input into an
/// [`Analysis`], call `outline::write_tooth_outlines(&analysis, dir)`.
pub fn write_tooth_outlines(analysis: &Analysis, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let staging = Staging::new_for(dir, COMMAND, "--tooth-outline")?;
    let mut written = Vec::new();
    let gears: [(&str, &Gear); 2] = [
        ("pinion", &analysis.pair().pinion),
        ("gear", &analysis.pair().gear),
    ];
    for (name, g) in gears {
        let outline = tooth_outline(g, OUTLINE_POINTS_PER_SEGMENT);
        let csv_name = format!("{name}_tooth.csv");
        write_outline_csv(staging.create(&csv_name)?, &outline)
            .with_context(|| format!("writing {csv_name}"))?;
        let svg_name = format!("{name}_tooth.svg");
        let mut w = staging.create(&svg_name)?;
        w.write_all(outline_svg(&outline, name).as_bytes())
            .and_then(|()| w.flush())
            .with_context(|| format!("writing {svg_name}"))?;
        written.push(dir.join(csv_name));
        written.push(dir.join(svg_name));
    }
    for n in staging.commit(COMMAND)? {
        eprintln!("warning: {n}");
    }
    Ok(written)
}

/// The command named in the manifest and lock of a tooth-outline folder.
const COMMAND: &str = "gearmesh check --tooth-outline";

#[cfg(test)]
mod tests {
    use super::*;
    use gearmesh::InputSpec;

    fn outline(form: ToothForm) -> ToothOutline {
        let mut spec = InputSpec::paper_table1();
        spec.model.tooth_form = Some(form);
        let a = Analysis::try_from(&spec).unwrap();
        tooth_outline(&a.pair().pinion, 30)
    }

    #[test]
    fn csv_has_one_row_per_point_with_radius_in_range() {
        let o = outline(ToothForm::Generated);
        let mut buf = Vec::new();
        write_outline_csv(&mut buf, &o).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "x_mm,y_mm,radius_mm,polar_angle_deg");
        assert_eq!(lines.len(), o.points.len() + 1);
        for l in &lines[1..] {
            let r: f64 = l.split(',').nth(2).unwrap().parse().unwrap();
            // Table 1: R_f = 18.75 mm, R_a = 21 mm (9 decimals written).
            assert!((18.75 - 1e-9..=21.0 + 1e-9).contains(&r), "{r}");
        }
    }

    #[test]
    fn svg_is_well_formed_and_labels_the_circles() {
        for form in [ToothForm::ChenShao, ToothForm::Generated] {
            let svg = outline_svg(&outline(form), "pinion <1>");
            assert!(svg.starts_with("<svg ") && svg.trim_end().ends_with("</svg>"));
            assert_eq!(svg.matches("<path ").count(), 6);
            for name in ["root circle", "base circle", "form circle", "tip circle"] {
                assert!(svg.contains(name), "{name}");
            }
            assert!(svg.contains("pinion &lt;1&gt;"));
            assert!(!svg.contains("NaN") && !svg.contains("inf"));
            // Every '&' starts an entity (the paper's form is "Chen &amp; Shao").
            assert_eq!(
                svg.matches('&').count(),
                svg.matches("&amp;").count()
                    + svg.matches("&lt;").count()
                    + svg.matches("&gt;").count()
            );
        }
        // The generated form circle is 19.1976 mm for Table 1; the paper's form ends at R_b.
        assert!(outline_svg(&outline(ToothForm::Generated), "p").contains("form circle 19.1976"));
        assert!(outline_svg(&outline(ToothForm::ChenShao), "p").contains("form circle 18.7939"));
    }
}
