//! Renders every figure (single run and study) and checks the PNG and SVG files: present,
//! decodable, of the documented size, and with real content (not a blank page).

mod common;
use common::{data, gearmesh, text};

fn check_png(path: &std::path::Path, shaded: bool) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    assert_eq!(
        img.dimensions(),
        gearmesh_report::plots::SIZE,
        "{}",
        path.display()
    );
    let dark = img
        .pixels()
        .filter(|p| p.0.iter().all(|&c| c < 100))
        .count();
    let grey = img
        .pixels()
        .filter(|p| p.0.iter().all(|&c| (150..=240).contains(&c)))
        .count();
    let total = img.pixels().count();
    // Text, axes and curves: well over 0.5 % dark pixels; a blank or text-only page has less
    // than that of curves and shaded zones together.
    assert!(dark * 200 > total, "{}: {dark} dark pixels", path.display());
    assert!(
        !shaded || grey * 100 > total,
        "{}: {grey} grey pixels (shading/grid)",
        path.display()
    );
}

fn check_svg(path: &std::path::Path) {
    let s = std::fs::read_to_string(path).unwrap();
    assert!(s.starts_with("<svg"), "{}", path.display());
    assert!(s.len() > 5_000, "{}: {} bytes", path.display(), s.len());
    assert!(
        s.contains("<polyline") || s.contains("<path"),
        "{}",
        path.display()
    );
    assert!(
        s.contains("(µm)") || s.contains("N/m") || s.contains("(–)"),
        "axis labels with units"
    );
}

fn render(cfg: &str) {
    let dir = tempfile::tempdir().unwrap();
    let cfg = data(cfg);
    let out = gearmesh(
        &["run", cfg.to_str().unwrap(), "-o", "out", "-q"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    for name in gearmesh_report::plots::FIGURES {
        check_png(
            &dir.path().join("out").join(format!("{name}.png")),
            !name.contains("spectrum"),
        );
        check_svg(&dir.path().join("out").join(format!("{name}.svg")));
    }
}

#[test]
fn single_run_figures() {
    render("small.toml");
}

#[test]
fn study_figures() {
    render("small_study.toml");
}
