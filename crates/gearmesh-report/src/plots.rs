//! The figure set of a run, as PNG and SVG (plotters, pure Rust, the DejaVu Sans font compiled
//! in): (a) mesh stiffness, (b) NSTE and LSTE, (c) load share of a tooth pair, over the pinion
//! angle with the zones of two or more loaded pairs shaded, and (d) the order spectrum of K_mesh
//! and LSTE. A study overlays its variants in one figure set.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::runner::VariantResult;

mod comparison;
mod faults;
mod pattern;
pub mod planetary;
mod settings;
pub(crate) mod span;
pub use comparison::{render_comparison, Curve, Markers};
pub use faults::{render_faults, FAULTS_FIGURE};
pub use pattern::{render_pattern, PATTERN_FIGURE};
pub use settings::settings_line;
pub use span::{render_span, SPAN_FIGURE};

/// DejaVu Sans (Bitstream Vera licence, `assets/fonts/DejaVu-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
pub(crate) const FAMILY: &str = "sans-serif";

/// Pixel size of the PNG and the SVG.
pub const SIZE: (u32, u32) = (1500, 950);

/// The figure files written (without extension), in order (a)–(d).
pub const FIGURES: [&str; 4] = [
    "fig_a_mesh_stiffness",
    "fig_b_transmission_error",
    "fig_c_load_share",
    "fig_d_order_spectrum",
];

/// Harmonics of the mesh order shown in the spectrum.
pub const SPECTRUM_HARMONICS: usize = 6;

/// What the figures show.
#[derive(Debug, Clone, Copy)]
pub struct FigureSet<'a> {
    /// The variants (one without a study).
    pub variants: &'a [VariantResult],
    /// The studied key, if any (legend entries read `key = value`).
    pub study_key: Option<&'a str>,
    /// The settings line printed under each title.
    pub settings: &'a str,
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in and known to parse; a failure would only lose the text.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Okabe–Ito colour-blind-safe palette, then further distinct colours for long studies.
const PALETTE: [RGBColor; 16] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(160, 30, 40),
    RGBColor(100, 100, 100),
    RGBColor(120, 80, 170),
    RGBColor(60, 120, 40),
    RGBColor(170, 120, 60),
    RGBColor(20, 60, 120),
    RGBColor(220, 60, 120),
    RGBColor(90, 170, 170),
    RGBColor(150, 150, 40),
];

fn colour(i: usize, n: usize) -> RGBColor {
    if n == 1 {
        RGBColor(0, 0, 0)
    } else {
        PALETTE[i % PALETTE.len()]
    }
}

const ZONE2: RGBColor = RGBColor(228, 228, 228);
const ZONE3: RGBColor = RGBColor(200, 200, 200);
/// Band of the positions with load outside the path of contact (figure a, one variant).
const OUTSIDE_PATH: RGBColor = RGBColor(230, 120, 0);
const GRID: RGBColor = RGBColor(238, 238, 238);

thread_local! {
    /// Pixels per figure pixel of the backend being drawn: the PNG is drawn at 2× and averaged
    /// down (anti-aliasing, which the bitmap backend lacks); the SVG at 1×.
    static SCALE: std::cell::Cell<u32> = const { std::cell::Cell::new(1) };
}

/// Supersampling factor of the PNG.
const SUPERSAMPLE: u32 = 2;

pub(crate) fn pu(v: u32) -> u32 {
    v * SCALE.with(|k| k.get())
}

pub(crate) fn px(v: i32) -> i32 {
    v * SCALE.with(|k| k.get()) as i32
}

pub(crate) fn pf(v: f64) -> f64 {
    v * f64::from(SCALE.with(|k| k.get()))
}

/// Averages `k`×`k` blocks of an RGB buffer of `w`×`h` pixels (w, h multiples of k).
fn downsample(buf: &[u8], w: u32, h: u32, k: u32) -> Vec<u8> {
    let (ow, oh) = (w / k, h / k);
    let mut out = vec![0u8; (ow * oh * 3) as usize];
    for oy in 0..oh {
        for ox in 0..ow {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k {
                    for dx in 0..k {
                        let i = (((oy * k + dy) * w + ox * k + dx) * 3 + c) as usize;
                        sum += u32::from(buf[i]);
                    }
                }
                out[((oy * ow + ox) * 3 + c) as usize] = ((sum + k * k / 2) / (k * k)) as u8;
            }
        }
    }
    out
}

pub(crate) fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing a figure: {e}")
}

/// Something drawable on any plotters backend (the PNG and the SVG of one figure).
pub(crate) trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static;
}

/// Renders `fig` into `dir` as `<name>.png` (supersampled) and `<name>.svg`.
pub(crate) fn save(dir: &Path, name: &str, fig: &impl Figure) -> Result<[String; 2]> {
    register_font();
    let png = dir.join(format!("{name}.png"));
    let (w, h) = (SIZE.0 * SUPERSAMPLE, SIZE.1 * SUPERSAMPLE);
    let mut buf = vec![255u8; (w * h * 3) as usize];
    SCALE.with(|k| k.set(SUPERSAMPLE));
    let drawn = (|| {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(err)
    })();
    SCALE.with(|k| k.set(1));
    drawn?;
    let small = downsample(&buf, w, h, SUPERSAMPLE);
    image::save_buffer(&png, &small, SIZE.0, SIZE.1, image::ColorType::Rgb8)
        .map_err(|e| anyhow!("writing {}: {e}", png.display()))?;
    let svg = dir.join(format!("{name}.svg"));
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(err)?;
    }
    Ok([format!("{name}.png"), format!("{name}.svg")])
}

struct MeshFigure<'a> {
    which: usize,
    set: &'a FigureSet<'a>,
}

impl Figure for MeshFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        draw(self.which, root, self.set)
    }
}

/// Renders the four figures into `dir` as `<name>.png` and `<name>.svg`; returns the file names.
pub fn render_all(dir: &Path, set: &FigureSet) -> Result<Vec<String>> {
    let mut files = Vec::new();
    for (which, name) in FIGURES.iter().enumerate() {
        files.extend(save(dir, name, &MeshFigure { which, set })?);
    }
    Ok(files)
}

/// File name (without extension) of the tolerance-study figure.
pub const TOLERANCE_FIGURE: &str = "fig_e_tolerance";

struct ToleranceFigure<'a> {
    result: &'a gearmesh::ToleranceResult,
    parameters: &'a [String],
    settings: &'a str,
}

impl Figure for ToleranceFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        // The varied parameters lead the lines under the title (which wrap at commas).
        let varied: Vec<String> = self.parameters.iter().map(|p| parameter_words(p)).collect();
        let settings = format!("varied: {}, nominal: {}", varied.join(", "), self.settings);
        let set = FigureSet {
            variants: &[],
            study_key: None,
            settings: &settings,
        };
        let title = format!(
            "Tolerance study: {} samples, {} varied deviation{}",
            self.result.samples.len(),
            varied.len(),
            if varied.len() == 1 { "" } else { "s" }
        );
        let body = page(root, &title, &set)?;
        // Stacked, so that each histogram keeps the full width beside its legend.
        let (left, right) = body.split_vertically(body.dim_in_pixel().1 / 2);
        let lste: Vec<f64> = self.result.samples.iter().map(|s| s.lste_pp_um).collect();
        let kmean: Vec<f64> = self
            .result
            .samples
            .iter()
            .map(|s| s.k_mesh_mean_n_per_m)
            .collect();
        histogram(
            &left,
            &lste,
            1.0,
            &self.result.lste_pp_um,
            "LSTE peak-to-peak (µm)",
            "µm",
        )?;
        let e = exponent(self.result.k_mesh_mean_n_per_m.max);
        histogram(
            &right,
            &kmean,
            10f64.powi(-e),
            &self.result.k_mesh_mean_n_per_m,
            &format!("mean mesh stiffness K_mesh (10{} N/m)", superscript(e)),
            &format!("10{} N/m", superscript(e)),
        )?;
        Ok(())
    }
}

/// A histogram of `values·scale` with the 5th, 50th and 95th percentiles marked.
fn histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    values: &[f64],
    scale: f64,
    stats: &gearmesh::monte_carlo::Distribution1,
    x_desc: &str,
    unit: &str,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let bins = ((values.len() as f64).sqrt().ceil() as usize).clamp(5, 60);
    let (lo, hi) = (stats.min * scale, stats.max * scale);
    let width = if hi > lo {
        (hi - lo) / bins as f64
    } else {
        1e-9_f64.max(lo.abs() * 1e-6)
    };
    let mut counts = vec![0usize; bins];
    for v in values {
        let k = (((v * scale - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(1) as f64 * 1.1;
    let x = (lo - width, lo + width * (bins as f64 + 1.0));
    let (plot, side) = with_legend(area);
    let mut entries = Entries::new();
    let mut chart = axes(&plot, x, (0.0, top), x_desc, "samples", 0)?;
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let x0 = lo + width * k as f64;
            Rectangle::new(
                [(x0, 0.0), (x0 + width, c as f64)],
                RGBColor(120, 150, 200).filled(),
            )
        }))
        .map_err(err)?;
    // The legend names the unit only when it is short (`µm`); a scaled unit (`10⁸ N/m`) is on
    // the axis, and would overflow the legend's column.
    let unit = if unit.chars().count() <= 3 { unit } else { "" };
    // p5 dashed blue, median solid red, p95 dotted (short dashes) orange.
    for (p, label, style, dash) in [
        (
            stats.p5,
            "p5",
            line_style(RGBColor(0, 90, 160), 3),
            (pu(14), pu(8)),
        ),
        (
            stats.p50,
            "median",
            line_style(RGBColor(200, 40, 40), 4),
            (0, 0),
        ),
        (
            stats.p95,
            "p95",
            line_style(RGBColor(220, 120, 0), 3),
            (pu(4), pu(6)),
        ),
    ] {
        let pts = [(p * scale, 0.0), (p * scale, top / 1.1)];
        if dash.0 == 0 {
            chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(err)?;
            entries.push((
                format!("{label} {} {unit}", trim(p * scale)),
                Mark::Line(style),
            ));
        } else {
            chart
                .draw_series(DashedLineSeries::new(pts, dash.0, dash.1, style))
                .map_err(err)?;
            let mark = Mark::Dashed(style, dash.1 as i32);
            entries.push((format!("{label} {} {unit}", trim(p * scale)), mark));
        }
    }
    frame(&mut chart, x, (0.0, top))?;
    draw_legend(&side, &entries)
}

/// Renders the tolerance-study figure (histograms of LSTE p-p and mean K_mesh) into `dir`.
/// `parameters` are the varied keys (named in the title block).
pub fn render_tolerance(
    dir: &Path,
    result: &gearmesh::ToleranceResult,
    parameters: &[String],
    settings: &str,
) -> Result<Vec<String>> {
    let fig = ToleranceFigure {
        result,
        parameters,
        settings,
    };
    Ok(save(dir, TOLERANCE_FIGURE, &fig)?.to_vec())
}

/// A tolerance parameter in words: `pinion.tip_relief.amplitude_um` → `pinion tip relief
/// amplitude (µm)`; `profile_error.harmonics[0].phase_rad` → `profile error harmonic 1 phase (rad)`.
fn parameter_words(p: &str) -> String {
    let parts: Vec<&str> = p.split('.').collect();
    let last = parts.last().copied().unwrap_or("");
    let (name, unit) = [("_um", "µm"), ("_mm", "mm"), ("_rad", "rad"), ("_deg", "°")]
        .iter()
        .find_map(|(suffix, u)| last.strip_suffix(suffix).map(|n| (n, *u)))
        .unwrap_or((last, ""));
    let mut words: Vec<String> = parts[..parts.len().saturating_sub(1)]
        .iter()
        .map(|w| match w.split_once("harmonics[") {
            Some((_, k)) => {
                let k: usize = k.trim_end_matches(']').parse().unwrap_or(0);
                format!("harmonic {}", k + 1)
            }
            None => w.replace('_', " "),
        })
        .collect();
    words.push(name.replace('_', " "));
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    };
    format!("{}{unit}", words.join(" "))
}

fn draw<DB: DrawingBackend>(
    which: usize,
    root: &DrawingArea<DB, Shift>,
    set: &FigureSet,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    match which {
        0 => fig_mesh_stiffness(root, set),
        1 => fig_transmission_error(root, set),
        2 => fig_load_share(root, set),
        _ => fig_spectrum(root, set),
    }
}

/// White page, the title and the settings line; returns the area below them.
pub(crate) fn page<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    set: &FigureSet,
) -> Result<DrawingArea<DB, Shift>> {
    root.fill(&WHITE).map_err(err)?;
    let w = root.dim_in_pixel().0 as i32;
    let title = match set.study_key {
        Some(k) => format!("{title}: study of {k}"),
        None => title.to_string(),
    };
    let centred = |size: f64| {
        TextStyle::from((FAMILY, pf(size)).into_font())
            .color(&BLACK)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ))
    };
    let settings_style = centred(25.0).color(&RGBColor(60, 60, 60));
    let lines = wrap_settings(set.settings, |t| {
        root.estimate_text_size(t, &settings_style)
            .map(|(tw, _)| tw as i32)
            .unwrap_or(0)
            <= w - px(60)
    });
    let (top, body) = root.split_vertically(pu(80 + 32 * lines.len() as u32));
    top.draw(&Text::new(title, (w / 2, px(18)), centred(38.0)))
        .map_err(err)?;
    for (n, line) in lines.into_iter().enumerate() {
        top.draw(&Text::new(
            line,
            (w / 2, px(68 + 32 * n as i32)),
            settings_style.clone(),
        ))
        .map_err(err)?;
    }
    Ok(body.margin(0, pu(20), pu(20), pu(50)))
}

/// Splits the settings line at its commas into as few lines as fit (`fits` measures a line).
fn wrap_settings(settings: &str, fits: impl Fn(&str) -> bool) -> Vec<String> {
    let items: Vec<&str> = settings.split(", ").collect();
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for it in items {
        let candidate = if cur.is_empty() {
            it.to_string()
        } else {
            format!("{cur}, {it}")
        };
        if cur.is_empty() || fits(&candidate) {
            cur = candidate;
        } else {
            lines.push(format!("{cur},"));
            cur = it.to_string();
        }
    }
    lines.push(cur);
    lines
}

pub(crate) fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// A power of ten for an axis whose largest magnitude is `max` (e.g. 3.5e8 → 8).
pub(crate) fn exponent(max: f64) -> i32 {
    if max > 0.0 && max.is_finite() {
        max.log10().floor() as i32
    } else {
        0
    }
}

/// [lo, hi] padded by `pad` of the span (or a unit span around a constant).
pub(crate) fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let d = if hi.abs() > 0.0 { 0.05 * hi.abs() } else { 1.0 };
        return (lo - d, hi + d);
    }
    (lo - pad * span, hi + pad * span)
}

/// Raises the top of `y` so that a legend of `entries` lines fits above the data (each line
/// takes about 4.5 % of the plot height).
pub(crate) fn headroom(y: (f64, f64), data_hi: f64, entries: usize) -> (f64, f64) {
    let f = (0.045 * entries as f64 + 0.04).min(0.6);
    let top = data_hi + f / (1.0 - f) * (data_hi - y.0);
    (y.0, top.max(y.1))
}

/// Drops points closer than about a pixel to the last kept one (in both directions): the
/// thick-line renderer of the bitmap backend draws a stray spike for a zero-length segment.
/// A point is kept when it moves by ≥ 1/1000 of the x span or ≥ 1/500 of the y span (≥ 2 px of
/// the plot area at 2× supersampling); the last point is always kept.
fn thin(
    pts: impl IntoIterator<Item = (f64, f64)>,
    x: (f64, f64),
    y: (f64, f64),
) -> Vec<(f64, f64)> {
    let (tx, ty) = ((x.1 - x.0).abs() / 1000.0, (y.1 - y.0).abs() / 500.0);
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut last_dropped = None;
    for p in pts {
        match out.last() {
            Some(&(a, b)) if (p.0 - a).abs() < tx && (p.1 - b).abs() < ty => last_dropped = Some(p),
            _ => {
                out.push(p);
                last_dropped = None;
            }
        }
    }
    if let Some(p) = last_dropped {
        // p is within a pixel of the last kept point: let it take that point's place.
        if out.len() > 1 {
            out.pop();
            out.push(p);
        }
    }
    out
}

/// Pixel columns a trace is decimated to (about the plot area's width at 1× scale).
pub(crate) const TRACE_COLUMNS: usize = 700;

/// How a trace is drawn: a line through its points, or (denser than two points per pixel
/// column) the band between the smallest and largest value in each column.
pub(crate) enum TraceShape {
    /// The points, thinned.
    Line(Vec<(f64, f64)>),
    /// A closed polygon: the column maxima left to right, then the minima back.
    Band(Vec<(f64, f64)>),
}

/// The shape of the trace (`angle`, `value`) with each point standing for the range
/// `range[i]` of the positions it was kept for (min/max decimation: no extreme is lost),
/// every value scaled by `1/scale` and clamped to the axes `y` (nothing is drawn outside them).
pub(crate) fn trace_shape(
    angle: &[f64],
    value: &[f64],
    range: Option<&[(f64, f64)]>,
    scale: f64,
    x: (f64, f64),
    y: (f64, f64),
) -> TraceShape {
    let clamp = |v: f64| (v / scale).clamp(y.0, y.1);
    if angle.len() <= 2 * TRACE_COLUMNS {
        let pts = angle.iter().zip(value).map(|(&a, &v)| (a, clamp(v)));
        return TraceShape::Line(thin(pts, x, y));
    }
    let width = (x.1 - x.0) / TRACE_COLUMNS as f64;
    let mut cols = vec![(f64::INFINITY, f64::NEG_INFINITY); TRACE_COLUMNS];
    for (i, (&a, &v)) in angle.iter().zip(value).enumerate() {
        let (lo, hi) = range.and_then(|r| r.get(i)).copied().unwrap_or((v, v));
        let c = (((a - x.0) / width).floor().max(0.0) as usize).min(TRACE_COLUMNS - 1);
        cols[c] = (cols[c].0.min(lo), cols[c].1.max(hi));
    }
    let filled: Vec<(f64, (f64, f64))> = cols
        .into_iter()
        .enumerate()
        .filter(|(_, c)| c.0 <= c.1)
        .map(|(k, c)| (x.0 + (k as f64 + 0.5) * width, c))
        .collect();
    let upper = filled.iter().map(|&(a, c)| (a, clamp(c.1)));
    let lower = filled.iter().rev().map(|&(a, c)| (a, clamp(c.0)));
    TraceShape::Band(upper.chain(lower).collect())
}

/// The two edges of a band polygon (column maxima, then minima back): each a function of x, so
/// a thick stroke along it has no reversals to spike at.
fn band_edges(poly: &[(f64, f64)]) -> [Vec<(f64, f64)>; 2] {
    let half = poly.len() / 2;
    [poly[..half].to_vec(), poly[half..].to_vec()]
}

/// Draws a trace shape in `style`'s colour (a band filled, a line stroked).
pub(crate) fn draw_trace<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    shape: TraceShape,
    style: ShapeStyle,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    match shape {
        TraceShape::Line(pts) => chart.draw_series(LineSeries::new(pts, style)),
        TraceShape::Band(poly) => {
            // The fill between the edges, and the edges stroked (a flat stretch has no area).
            for edge in band_edges(&poly) {
                chart
                    .draw_series(LineSeries::new(edge, style))
                    .map_err(err)?;
            }
            chart.draw_series(std::iter::once(Polygon::new(poly, style.color.filled())))
        }
    }
    .map_err(err)?;
    Ok(())
}

fn min_max<'a>(it: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
        (a.min(v), b.max(v))
    })
}

/// Runs of positions with two (and three or more) loaded pairs, as angle intervals.
fn zones(angle: &[f64], loaded: &[u8], min_pairs: u8, end: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for (j, (&a, &l)) in angle.iter().zip(loaded).enumerate() {
        let next = angle.get(j + 1).copied().unwrap_or(end);
        let mid_prev = if j == 0 { a } else { 0.5 * (angle[j - 1] + a) };
        match (l >= min_pairs, start) {
            (true, None) => start = Some(mid_prev),
            (false, Some(s)) => {
                out.push((s, mid_prev));
                start = None;
            }
            _ => {}
        }
        if j + 1 == angle.len() {
            if let Some(s) = start {
                out.push((s, next.min(end)));
            }
        }
    }
    out
}

pub(crate) fn line_style(c: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: c.to_rgba(),
        filled: false,
        stroke_width: pu(width),
    }
}

pub(crate) type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Axes with the journal style: boxed, light grid, labelled with units.
pub(crate) fn axes<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &str,
    y_desc: &str,
    y_decimals: usize,
) -> Result<Chart<'a, DB>> {
    let mut chart = ChartBuilder::on(area)
        .margin(pu(10))
        .x_label_area_size(pu(90))
        .y_label_area_size(pu(130))
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style((FAMILY, pf(31.0)))
        .label_style((FAMILY, pf(28.0)))
        .set_all_tick_mark_size(pu(12))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(pu(2)))
        .x_labels(10)
        .y_labels(8)
        .y_label_formatter(&|v| tick(*v, y_decimals))
        .x_label_formatter(&|v| trim(*v))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// Width kept right of every plot for its legend, so that no legend covers the data.
const LEGEND_WIDTH: u32 = 330;

/// Splits `area` into the plot and, on its right, the legend column.
fn with_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let w = area.dim_in_pixel().0;
    area.split_horizontally(w.saturating_sub(pu(LEGEND_WIDTH)))
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
enum Mark {
    /// A line.
    Line(ShapeStyle),
    /// A line of dashes (gap between the three dashes in px).
    Dashed(ShapeStyle, i32),
    /// A filled patch (a shaded zone).
    Patch(RGBColor),
    /// A dot (spectrum lines).
    Dot(RGBColor),
}

/// The legend entries of one plot.
type Entries = Vec<(String, Mark)>;

/// Draws `entries` as a boxed legend at the top of the legend column `side`.
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    side: &'a DrawingArea<DB, Shift>,
    entries: &[(String, Mark)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    if entries.is_empty() {
        return Ok(());
    }
    let side = side.margin(pu(10), 0, pu(16), 0);
    let mut lc = ChartBuilder::on(&side)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0)
        .map_err(err)?;
    for (label, m) in entries {
        let m = *m;
        lc.draw_series(std::iter::empty::<Circle<(f64, f64), u32>>())
            .map_err(err)?
            .label(label.clone())
            .legend(move |(x, y)| {
                // One element type for every kind of mark (three strokes, a patch and a dot,
                // the unused parts transparent), as plotters' legend closure needs.
                let clear = ShapeStyle {
                    color: TRANSPARENT,
                    filled: false,
                    stroke_width: 0,
                };
                let (stroke, gap) = match m {
                    Mark::Line(style) => (style, 0),
                    Mark::Dashed(style, off) => (style, off),
                    Mark::Patch(_) | Mark::Dot(_) => (clear, 0),
                };
                let len = (px(40) - 2 * gap) / 3;
                let seg = |k: i32| {
                    let a = k * (len + gap);
                    PathElement::new(vec![(a, 0), (a + len, 0)], stroke)
                };
                let patch = match m {
                    Mark::Patch(c) => c.filled(),
                    _ => clear,
                };
                let dot = match m {
                    Mark::Dot(c) => c.filled(),
                    _ => clear,
                };
                EmptyElement::at((x, y))
                    + seg(0)
                    + seg(1)
                    + seg(2)
                    + Rectangle::new([(0, -px(10)), (px(40), px(10))], patch)
                    + Circle::new((px(20), 0), pu(7), dot)
            });
    }
    lc.configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .margin(pu(14))
        .legend_area_size(pu(52))
        .background_style(WHITE)
        .border_style(BLACK.stroke_width(pu(1)))
        .label_font((FAMILY, pf(26.0)))
        .draw()
        .map_err(err)?;
    Ok(())
}

/// A tick label with at most `decimals` decimals and no trailing zeros (3.2, not 3.20).
fn tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Shortest decimal label for an axis value.
/// `v` with four significant digits (`6.234e7`, `4.112`).
pub(crate) fn trim_sig(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}

pub(crate) fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

pub(crate) fn frame<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    x: (f64, f64),
    y: (f64, f64),
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(x.0, y.0), (x.1, y.1)],
            BLACK.stroke_width(pu(2)),
        )))
        .map_err(err)?;
    Ok(())
}

/// Shades the zones of `angle`/`loaded` and adds their legend entries.
fn shade<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    angle: &[f64],
    loaded: &[u8],
    x: (f64, f64),
    y: (f64, f64),
    label_suffix: &str,
    entries: &mut Entries,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    for (min_pairs, col, label) in [(2u8, ZONE2, "2 pairs loaded"), (3, ZONE3, "3 pairs loaded")] {
        let z = zones(angle, loaded, min_pairs, x.1);
        if z.is_empty() {
            continue;
        }
        chart
            .draw_series(
                z.into_iter().map(|(a, b)| {
                    Rectangle::new([(a.max(x.0), y.0), (b.min(x.1), y.1)], col.filled())
                }),
            )
            .map_err(err)?;
        entries.push((format!("{label}{label_suffix}"), Mark::Patch(col)));
    }
    Ok(())
}

pub(crate) fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    pos: SeriesLabelPosition,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(pos)
        .margin(pu(18))
        .legend_area_size(pu(46))
        .background_style(WHITE.mix(0.92))
        .border_style(BLACK.stroke_width(pu(1)))
        .label_font((FAMILY, pf(24.0)))
        .draw()
        .map_err(err)?;
    Ok(())
}

fn variant_label(set: &FigureSet, v: &VariantResult) -> String {
    match set.study_key {
        Some(k) => study_words(k, &v.value),
        None => String::new(),
    }
}

/// A study value in words with its unit: `load.torque_nm`, `20` → `torque 20 N·m`;
/// `pinion.bore_radius_mm`, `8` → `pinion bore radius 8 mm`; `model.coupling`, `false` →
/// `coupling off`; `model.contact`, `"linear"` → `contact linear`.
pub fn study_words(key: &str, value: &str) -> String {
    let keys: Vec<&str> = key.split('+').map(str::trim).collect();
    let key = keys[0];
    let parts: Vec<&str> = key.split('.').collect();
    let last = parts.last().copied().unwrap_or("");
    let units = [
        ("_nm", "N·m"),
        ("_mm", "mm"),
        ("_um", "µm"),
        ("_deg", "°"),
        ("_rad", "rad"),
        ("_mpa", "MPa"),
        ("_n_per_m", "N/m"),
    ];
    let (name, unit) = units
        .iter()
        .find_map(|(suffix, u)| last.strip_suffix(suffix).map(|n| (n, *u)))
        .unwrap_or((last, ""));
    let mut words = name.replace('_', " ");
    if let [g @ ("pinion" | "gear"), ..] = parts.as_slice() {
        let both = keys.len() > 1 && keys.iter().all(|k| k.ends_with(&key[g.len()..]));
        words = format!("{} {words}", if both { "pinion+gear" } else { g });
    }
    let value = match value.trim_matches('"') {
        "true" => "on".to_string(),
        "false" => "off".to_string(),
        v => v.to_string(),
    };
    let unit = match unit {
        "" => String::new(),
        "°" => "°".into(),
        u => format!(" {u}"),
    };
    format!("{words} {value}{unit}")
}

fn zone_note(set: &FigureSet) -> &'static str {
    if set.variants.len() > 1 {
        " (all variants)"
    } else {
        ""
    }
}

/// The zone shading of figures (a) and (b): when all variants share their multi-pair zones
/// (within 10⁻⁶ of the x span, [`shared_zones`]) they are shaded once over the plot; when they
/// differ, each variant's as a strip along the bottom ([`variant_zone_strips`]: one variant's
/// zones under the others' curves would mislead).
fn shade_trace_zones<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    set: &FigureSet,
    x: (f64, f64),
    y: (f64, f64),
    entries: &mut Entries,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let vs = set.variants;
    let traces: Vec<(Vec<f64>, Vec<u8>)> = vs
        .iter()
        .map(|v| (v.trace.angle_deg.clone(), v.trace.loaded.clone()))
        .collect();
    if !shared_zones(&traces, x.1) {
        return variant_zone_strips(chart, set, x, y, entries);
    }
    let t = &vs[0].trace;
    shade(
        chart,
        &t.angle_deg,
        &t.loaded,
        x,
        y,
        zone_note(set),
        entries,
    )
}

/// Zones that differ between variants: a strip per variant along the bottom of the plot, in
/// the variant's colour, over its positions with two or more loaded pairs.
fn variant_zone_strips<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    set: &FigureSet,
    x: (f64, f64),
    y: (f64, f64),
    entries: &mut Entries,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let vs = set.variants;
    let h = 0.025 * (y.1 - y.0);
    for (i, v) in vs.iter().enumerate() {
        let z = zones(&v.trace.angle_deg, &v.trace.loaded, 2, x.1);
        let (b0, b1) = (y.0 + i as f64 * h, y.0 + (i + 1) as f64 * h);
        let c = colour(i, vs.len()).mix(0.45);
        chart
            .draw_series(
                z.into_iter()
                    .map(|(a, b)| Rectangle::new([(a.max(x.0), b0), (b.min(x.1), b1)], c.filled())),
            )
            .map_err(err)?;
    }
    entries.push(("2+ pairs: strips".to_string(), Mark::Patch(ZONE3)));
    Ok(())
}

fn shared_zones(series: &[(Vec<f64>, Vec<u8>)], end: f64) -> bool {
    let Some((a0, l0)) = series.first() else {
        return false;
    };
    let tol = 1e-6 * end.abs().max(1e-12);
    series.iter().all(|(a, l)| {
        [2u8, 3].iter().all(|&m| {
            let (z, z0) = (zones(a, l, m, end), zones(a0, l0, m, end));
            z.len() == z0.len()
                && z.iter()
                    .zip(&z0)
                    .all(|(p, q)| (p.0 - q.0).abs() <= tol && (p.1 - q.1).abs() <= tol)
        })
    })
}

fn fig_mesh_stiffness<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    set: &FigureSet,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = page(root, "(a) Time-varying mesh stiffness", set)?;
    let vs = set.variants;
    let (lo, hi) = min_max(vs.iter().flat_map(|v| v.trace.k_mesh.iter()));
    let e = exponent(hi);
    let scale = 10f64.powi(e);
    let y = padded(lo / scale, hi / scale, 0.12);
    let x = x_range(vs);
    let (plot, side) = with_legend(&body);
    let mut entries = Entries::new();
    let mut chart = axes(
        &plot,
        x,
        y,
        "Pinion angle θ (°)",
        &format!("Mesh stiffness K_mesh (10{} N/m)", superscript(e)),
        2,
    )?;
    shade_trace_zones(&mut chart, set, x, y, &mut entries)?;
    // Where a tip corner outside the path of contact carries load (docs/model.md §23.2): a band
    // along the bottom of the plot, for every variant that has such contact, stacked in the
    // variant's colour (one legend entry).
    let mut bands = 0;
    for (i, v) in vs.iter().enumerate() {
        let t = &v.trace;
        let outside: Vec<u8> = t
            .before_entry_share
            .iter()
            .zip(&t.after_exit_share)
            .map(|(&b, &a)| u8::from(a > 0.0 || b > 0.0) + 1)
            .collect();
        let z = zones(&t.angle_deg, &outside, 2, x.1);
        if z.is_empty() {
            continue;
        }
        let c = if vs.len() == 1 {
            OUTSIDE_PATH
        } else {
            colour(i, vs.len())
        };
        let h = 0.04 * (y.1 - y.0);
        let (b0, b1) = (y.0 + bands as f64 * h, y.0 + (bands + 1) as f64 * h);
        chart
            .draw_series(
                z.into_iter()
                    .map(|(a, b)| Rectangle::new([(a.max(x.0), b0), (b.min(x.1), b1)], c.filled())),
            )
            .map_err(err)?;
        if bands == 0 {
            let (label, patch) = if vs.len() == 1 {
                ("corner contact", c)
            } else {
                ("corner contact", ZONE3)
            };
            entries.push((label.to_string(), Mark::Patch(patch)));
        }
        bands += 1;
    }
    for (i, v) in vs.iter().enumerate() {
        let c = colour(i, vs.len());
        let t = &v.trace;
        let shape = trace_shape(&t.angle_deg, &t.k_mesh, Some(&t.k_mesh_range), scale, x, y);
        draw_trace(&mut chart, shape, line_style(c, 3))?;
        let label = if vs.len() == 1 {
            "K_mesh".to_string()
        } else {
            variant_label(set, v)
        };
        entries.push((label, Mark::Line(line_style(c, 3))));
    }
    frame(&mut chart, x, y)?;
    draw_legend(&side, &entries)?;
    Ok(())
}

fn x_range(vs: &[VariantResult]) -> (f64, f64) {
    // Whole mesh cycles: the sweep ends one step before the next cycle starts.
    let end = vs
        .iter()
        .map(|v| v.cycles as f64 * v.cycle_angle.to_degrees())
        .fold(0.0, f64::max);
    (0.0, end)
}

fn fig_transmission_error<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    set: &FigureSet,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = page(root, "(b) Static transmission error", set)?;
    let vs = set.variants;
    let (lo, hi) = min_max(
        vs.iter()
            .flat_map(|v| v.trace.lste_um.iter().chain(v.trace.nste_um.iter())),
    );
    let (lo, hi) = (lo.min(0.0), hi);
    let nste_differs = vs.len() > 1
        && vs.iter().any(|w| {
            w.trace
                .nste_um
                .iter()
                .zip(&vs[0].trace.nste_um)
                .any(|(a, b)| (a - b).abs() > 1e-9)
        });
    let y = padded(lo, hi, 0.1);
    let x = x_range(vs);
    let decimals = if y.1 - y.0 < 1.0 {
        3
    } else if y.1 - y.0 < 10.0 {
        2
    } else {
        1
    };
    let (plot, side) = with_legend(&body);
    let mut entries = Entries::new();
    let mut chart = axes(
        &plot,
        x,
        y,
        "Pinion angle θ (°)",
        "Transmission error along the line of action (µm)",
        decimals,
    )?;
    shade_trace_zones(&mut chart, set, x, y, &mut entries)?;
    for (i, v) in vs.iter().enumerate() {
        let c = colour(i, vs.len());
        let t = &v.trace;
        let shape = trace_shape(&t.angle_deg, &t.lste_um, Some(&t.lste_um_range), 1.0, x, y);
        draw_trace(&mut chart, shape, line_style(c, 3))?;
        let prefix = if vs.len() == 1 {
            String::new()
        } else {
            format!("{}: ", variant_label(set, v))
        };
        entries.push((format!("{prefix}LSTE"), Mark::Line(line_style(c, 3))));
        // NSTE does not depend on the load: draw it once (in grey) unless the study changes it.
        if i > 0 && !nste_differs {
            continue;
        }
        let nc = if nste_differs {
            c
        } else {
            RGBColor(90, 90, 90)
        };
        let label = if nste_differs {
            format!("{prefix}NSTE")
        } else if vs.len() > 1 {
            "NSTE (all variants)".to_string()
        } else {
            "NSTE".to_string()
        };
        match trace_shape(&t.angle_deg, &t.nste_um, Some(&t.nste_um_range), 1.0, x, y) {
            TraceShape::Line(pts) => {
                chart
                    .draw_series(DashedLineSeries::new(pts, pu(10), pu(7), line_style(nc, 2)))
                    .map_err(err)?;
            }
            band => draw_trace(&mut chart, band, line_style(RGBColor(170, 170, 170), 2))?,
        }
        entries.push((label, Mark::Dashed(line_style(nc, 2), px(7))));
    }
    frame(&mut chart, x, y)?;
    draw_legend(&side, &entries)?;
    Ok(())
}

/// The most frequent value of `xs` (the smallest of equally frequent ones); None when empty.
fn mode(xs: impl Iterator<Item = u32>) -> Option<u32> {
    let mut counts = std::collections::BTreeMap::new();
    for x in xs {
        *counts.entry(x).or_insert(0usize) += 1;
    }
    counts
        .into_iter()
        .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
        .map(|(x, _)| x)
}

/// The age in mesh cycles of each pair of the first cycle, from its pinion tooth: 0 for the
/// pair that entered at the cycle's start (the most frequent first pair of the zone), 1 for the
/// one before it (the most frequent second), and so on. A helical pair's entering contact has no
/// length at the cycle's first position, so position and zone index alone would misplace it.
fn slot_ages(c: &crate::runner::Samples, z_p: u32) -> Vec<gearmesh::ContactVec<usize>> {
    let newest = mode(c.pinion_tooth.iter().filter_map(|t| t.first().copied()));
    let second = mode(c.pinion_tooth.iter().filter_map(|t| t.get(1).copied()));
    let z = i64::from(z_p.max(1));
    let forward = match (newest, second) {
        (Some(n), Some(s)) => (i64::from(s) - i64::from(n)).rem_euclid(z) == 1,
        _ => true,
    };
    let n = i64::from(newest.unwrap_or(1));
    c.pinion_tooth
        .iter()
        .map(|teeth| {
            teeth
                .iter()
                .map(|&t| {
                    let d = i64::from(t) - n;
                    (if forward { d } else { -d }).rem_euclid(z) as usize
                })
                .collect()
        })
        .collect()
}

/// The load share of one tooth pair over its whole engagement, from its entry at A (θ = 0) to
/// its exit (θ = ε_γ·2π/z_p; at E for a spur pair, at E on the far face end for a helical one):
/// in mesh cycle j it is the pair of the first cycle that entered j cycles before it
/// ([`slot_ages`]; docs/model.md conventions), so it is assembled from the first cycle, which
/// repeats. A position where that pair has no contact gives 0.
pub fn engagement(v: &VariantResult) -> (Vec<f64>, Vec<f64>, Vec<u8>) {
    let c = &v.cycle;
    let cycle_deg = v.cycle_angle.to_degrees();
    let exit = v.total_contact_ratio * cycle_deg;
    let (mut xs, mut ys, mut loaded) = (Vec::new(), Vec::new(), Vec::new());
    let ages = slot_ages(c, v.teeth.0);
    // At most about MAX_TRACE_POINTS points over the cycles of an engagement (one per slot).
    let slots = c.load_share.iter().map(|l| l.len()).max().unwrap_or(0);
    let step = (c.len() * slots.max(1))
        .div_ceil(crate::runner::MAX_TRACE_POINTS)
        .max(1);
    // With contact outside the path (docs/model.md §23.2) the pair touches before its entry (its
    // tip-corner contact as the approaching pair, one cycle earlier) and after its exit (as the
    // leaving pair, after the slots on the path).
    let outside = |shares: &[f64]| shares.iter().any(|&x| x > 0.0);
    if outside(&c.before_entry_share) {
        for (i, &a) in c.angle_deg.iter().enumerate().step_by(step) {
            xs.push(a - cycle_deg);
            ys.push(c.before_entry_share[i]);
            loaded.push(c.loaded[i]);
        }
    }
    for j in 0..slots {
        for (i, &a) in c.angle_deg.iter().enumerate().step_by(step) {
            let th = j as f64 * cycle_deg + a;
            if th > exit + 1e-9 * cycle_deg {
                break;
            }
            let k = ages[i].iter().position(|&age| age == j);
            xs.push(th);
            ys.push(k.map_or(0.0, |k| c.load_share[i][k]));
            loaded.push(c.loaded[i]);
        }
    }
    if outside(&c.after_exit_share) {
        let mut after: Vec<(f64, f64, u8)> = c
            .angle_deg
            .iter()
            .enumerate()
            .step_by(step)
            .map(|(i, &a)| {
                let th = c.load_share[i].len() as f64 * cycle_deg + a;
                (th, c.after_exit_share[i], c.loaded[i])
            })
            .filter(|&(th, _, _)| th > exit)
            .collect();
        after.sort_by(|p, q| p.0.total_cmp(&q.0));
        for (th, y, l) in after {
            xs.push(th);
            ys.push(y);
            loaded.push(l);
        }
    }
    (xs, ys, loaded)
}

fn fig_load_share<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, set: &FigureSet) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = page(
        root,
        "(c) Load share of a tooth pair over its engagement",
        set,
    )?;
    let vs = set.variants;
    let exit = vs
        .iter()
        .map(|v| v.total_contact_ratio * v.cycle_angle.to_degrees())
        .fold(0.0, f64::max);
    // Before entry and after exit when there is contact outside the path.
    let (first, last) = vs
        .iter()
        .flat_map(|v| engagement(v).0)
        .fold((0.0_f64, exit), |(lo, hi), a| (lo.min(a), hi.max(a)));
    let x = (first, last);
    let y = (0.0, 1.1);
    let (plot, side) = with_legend(&body);
    let mut entries = Entries::new();
    let mut chart = axes(
        &plot,
        x,
        y,
        "Pinion angle from the pair's entry into contact (°)",
        "Load share of the pair F_k / F (–)",
        1,
    )?;
    let engagements: Vec<(Vec<f64>, Vec<u8>)> = vs
        .iter()
        .map(|v| {
            let (a, _, l) = engagement(v);
            (a, l)
        })
        .collect();
    if shared_zones(&engagements, x.1) {
        let (a0, l0) = &engagements[0];
        shade(
            &mut chart,
            a0,
            l0,
            x,
            (0.0, y.1),
            zone_note(set),
            &mut entries,
        )?;
    }
    for (i, v) in vs.iter().enumerate() {
        let c = colour(i, vs.len());
        let (a, s, _) = engagement(v);
        let label = if vs.len() == 1 {
            "load share".to_string()
        } else {
            variant_label(set, v)
        };
        chart
            .draw_series(LineSeries::new(
                thin(a.into_iter().zip(s), x, y),
                line_style(c, 3),
            ))
            .map_err(err)?;
        entries.push((label, Mark::Line(line_style(c, 3))));
    }
    frame(&mut chart, x, y)?;
    draw_legend(&side, &entries)?;
    Ok(())
}

fn fig_spectrum<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, set: &FigureSet) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = page(root, "(d) Order spectra of K_mesh and LSTE", set)?;
    let vs = set.variants;
    let (upper, lower) = body.split_vertically(body.dim_in_pixel().1 / 2);
    let zp = vs[0].teeth.0;
    let spectra: Vec<_> = vs
        .iter()
        .map(|v| {
            let (_, k, _, l) = v.uniform_cycle();
            (
                gearmesh::mesh_cycle::order_spectrum(&k, v.teeth.0, SPECTRUM_HARMONICS),
                gearmesh::mesh_cycle::order_spectrum(&l, v.teeth.0, SPECTRUM_HARMONICS),
            )
        })
        .collect();
    let max_order = vs
        .iter()
        .map(|v| v.teeth.0 as usize * SPECTRUM_HARMONICS)
        .max()
        .unwrap_or(1) as f64;
    let x = (0.0, max_order + 0.5 * zp as f64);
    for (panel, whole) in [(0usize, &upper), (1, &lower)] {
        spectrum_panel(whole, panel, &spectra, set, x, zp)?;
    }
    Ok(())
}

/// One panel of figure (d): K_mesh (panel 0) or LSTE (panel 1) amplitudes of every variant,
/// side by side at each mesh harmonic.
/// The y axis of a panel of figure (d): the scale of its amplitudes, its range, its labels.
struct SpectrumAxis {
    scale: f64,
    y: (f64, f64),
    y_desc: String,
    x_desc: &'static str,
    decimals: usize,
}

fn spectrum_axis(
    spectra: &[(
        Vec<gearmesh::mesh_cycle::OrderAmplitude>,
        Vec<gearmesh::mesh_cycle::OrderAmplitude>,
    )],
    panel: usize,
) -> SpectrumAxis {
    let amps: Vec<f64> = spectra
        .iter()
        .flat_map(|(k, l)| if panel == 0 { k } else { l }.iter().map(|o| o.amplitude))
        .collect();
    let hi = amps.iter().copied().fold(0.0, f64::max);
    let (scale, e) = if panel == 0 {
        let e = exponent(hi);
        (10f64.powi(e), e)
    } else {
        (1.0, 0)
    };
    let y = (0.0, (hi / scale).max(1e-12) * 1.12);
    let y_desc = if panel == 0 {
        format!("K_mesh amplitude A_h (10{} N/m)", superscript(e))
    } else {
        "LSTE amplitude A_h (µm)".to_string()
    };
    let x_desc = if panel == 0 {
        ""
    } else {
        "Order per pinion revolution h·z_p; A_h single-sided: x = mean + Σ A_h cos(h z_p θ − φ_h)"
    };
    let decimals = if y.1 < 0.1 {
        3
    } else if y.1 < 1.0 {
        2
    } else {
        1
    };
    SpectrumAxis {
        scale,
        y,
        y_desc,
        x_desc,
        decimals,
    }
}

fn spectrum_panel<DB: DrawingBackend>(
    whole: &DrawingArea<DB, Shift>,
    panel: usize,
    spectra: &[(
        Vec<gearmesh::mesh_cycle::OrderAmplitude>,
        Vec<gearmesh::mesh_cycle::OrderAmplitude>,
    )],
    set: &FigureSet,
    x: (f64, f64),
    zp: u32,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let vs = set.variants;
    let n = vs.len();
    let (area, side) = with_legend(whole);
    let area = &area;
    let mut entries = Entries::new();
    let SpectrumAxis {
        scale,
        y,
        y_desc,
        x_desc,
        decimals,
    } = spectrum_axis(spectra, panel);
    let mut chart = ChartBuilder::on(area)
        .margin(pu(10))
        .x_label_area_size(pu(if panel == 0 { 45 } else { 90 }))
        .y_label_area_size(pu(130))
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    let ticks: Vec<f64> = (1..=SPECTRUM_HARMONICS)
        .map(|h| (h as u32 * zp) as f64)
        .collect();
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style((FAMILY, pf(29.0)))
        .label_style((FAMILY, pf(28.0)))
        .set_all_tick_mark_size(pu(12))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(pu(2)))
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(5)
        .y_label_formatter(&|v| tick(*v, decimals))
        .draw()
        .map_err(err)?;
    // Tick labels at the mesh harmonics h·z_p.
    chart
        .draw_series(ticks.iter().map(|&t| {
            EmptyElement::at((t, y.0))
                + PathElement::new(vec![(0, 0), (0, px(12))], BLACK.stroke_width(pu(2)))
                + Text::new(
                    format!("{}", t as u64),
                    (px(-8 * (t as u64).to_string().len() as i32), px(16)),
                    (FAMILY, pf(28.0)).into_font(),
                )
        }))
        .map_err(err)?;
    // Every variant's stem on its exact order, the tallest drawn first so that each shorter
    // one (and every dot) stays visible in front of it.
    let colour_of = |i: usize| {
        if n == 1 && panel == 1 {
            RGBColor(0, 114, 178)
        } else {
            colour(i, n)
        }
    };
    let mut stems: Vec<(f64, f64, RGBColor)> = spectra
        .iter()
        .enumerate()
        .flat_map(|(i, (k, l))| {
            let orders = if panel == 0 { k } else { l };
            orders
                .iter()
                .map(move |o| (f64::from(o.order), o.amplitude / scale, colour_of(i)))
        })
        .collect();
    stems.sort_by(|a, b| b.1.total_cmp(&a.1));
    chart
        .draw_series(
            stems
                .iter()
                .map(|&(o, a, c)| PathElement::new(vec![(o, 0.0), (o, a)], line_style(c, 4))),
        )
        .map_err(err)?;
    chart
        .draw_series(
            stems
                .iter()
                .map(|&(o, a, c)| Circle::new((o, a), pu(7), c.filled())),
        )
        .map_err(err)?;
    for i in 0..spectra.len() {
        let c = colour_of(i);
        if n > 1 && panel == 0 {
            entries.push((variant_label(set, &vs[i]), Mark::Dot(c)));
        } else if n == 1 {
            let label = if panel == 0 {
                "K_mesh, first cycle"
            } else {
                "LSTE, first cycle"
            };
            entries.push((label.to_string(), Mark::Dot(c)));
        }
    }
    frame(&mut chart, x, y)?;
    draw_legend(&side, &entries)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zones_are_the_runs_of_loaded_pairs() {
        let a = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let l = [2, 2, 1, 1, 2, 2];
        let z = zones(&a, &l, 2, 6.0);
        assert_eq!(z, vec![(0.0, 1.5), (3.5, 6.0)]);
        assert!(zones(&a, &[1; 6], 2, 6.0).is_empty());
    }

    #[test]
    fn downsample_averages_blocks() {
        // 2×2 RGB image → 1 pixel: the mean of each channel (rounded).
        let buf = [0, 10, 255, 2, 10, 255, 4, 10, 0, 6, 11, 0];
        assert_eq!(downsample(&buf, 2, 2, 2), vec![3, 10, 128]);
    }

    #[test]
    fn thin_keeps_jumps_and_drops_duplicates() {
        let pts = vec![
            (0.0, 0.0),
            (0.0001, 0.0),
            (0.5, 0.0),
            (0.5, 1.0),
            (1.0, 1.0),
        ];
        let t = thin(pts, (0.0, 1.0), (0.0, 1.0));
        assert_eq!(t, vec![(0.0, 0.0), (0.5, 0.0), (0.5, 1.0), (1.0, 1.0)]);
    }

    #[test]
    fn settings_wrap_at_commas() {
        let l = wrap_settings("aaa, bbb, ccc", |t| t.len() <= 8);
        assert_eq!(l, vec!["aaa, bbb,", "ccc"]);
        assert_eq!(wrap_settings("a, b", |_| true), vec!["a, b"]);
    }

    #[test]
    fn a_helical_engagement_runs_from_zero_to_zero_over_the_total_contact_ratio() {
        // The issue-23 pair (23/47, m_n 2.5 mm, β = 25°, b = 20 mm): ε_γ = 2.531803, so one tooth
        // pair is engaged over 2.53 mesh cycles; its load share rises from 0 at entry (a point
        // contact at the first face end) and falls back to 0 at exit, and in between carries
        // at most the whole force.
        let text = "[pair]\nmodule_mm = 2.5\nface_width_mm = 20.0\nhelix_angle_deg = 25.0\n[pinion]\nteeth = 23\nbore_radius_mm = 12.0\n[gear]\nteeth = 47\nbore_radius_mm = 25.0\n[load]\ntorque_nm = 150.0\n[sweep]\npositions_per_cycle = 48\n";
        let loaded = crate::config::load_text(text).unwrap();
        let v = crate::runner::solve(&loaded.variants[0], &mut (), |_| Ok(())).unwrap();
        assert!((v.total_contact_ratio - 2.531803).abs() < 1e-6);
        let (x, share, _) = engagement(&v);
        let cycle = v.cycle_angle.to_degrees();
        assert_eq!(x[0], 0.0);
        let last = *x.last().unwrap();
        assert!(
            last > 2.5 * cycle && last <= 2.531803 * cycle + 1e-9,
            "{last} of {cycle}"
        );
        assert!(
            share[0] < 0.02 && *share.last().unwrap() < 0.05,
            "{share:?}"
        );
        let peak = share.iter().cloned().fold(0.0, f64::max);
        assert!(peak > 0.3 && peak <= 1.0 + 1e-12, "{peak}");
        // Followed by its tooth, the pair's share is continuous across the cycle boundaries (a
        // helical pair's shares change smoothly: no step above 0.05 at 48 positions per cycle;
        // following the zone index instead jumps by 0.3–0.6 there).
        let jump = share
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(jump < 0.05, "{jump}");
    }

    #[test]
    fn axis_helpers() {
        assert_eq!(exponent(3.5e8), 8);
        assert_eq!(superscript(-12), "⁻¹²");
        assert_eq!(trim(2.5), "2.5");
        assert_eq!(trim(-0.0001), "0");
    }
}

#[cfg(test)]
mod label_tests {
    use super::*;

    #[test]
    fn study_values_read_as_words_with_units() {
        assert_eq!(study_words("load.torque_nm", "20"), "torque 20 N·m");
        assert_eq!(
            study_words("pinion.bore_radius_mm", "8.0"),
            "pinion bore radius 8.0 mm"
        );
        assert_eq!(study_words("model.coupling", "false"), "coupling off");
        assert_eq!(study_words("model.contact", "\"linear\""), "contact linear");
        assert_eq!(
            study_words("pair.pressure_angle_deg", "25"),
            "pressure angle 25°"
        );
    }

    #[test]
    fn tolerance_parameters_read_as_words() {
        assert_eq!(
            parameter_words("pinion.tip_relief.amplitude_um"),
            "pinion tip relief amplitude (µm)"
        );
        assert_eq!(
            parameter_words("profile_error.harmonics[0].phase_rad"),
            "profile error harmonic 1 phase (rad)"
        );
    }

    #[test]
    fn tick_labels_have_no_stray_zeros() {
        assert_eq!(tick(3.2, 2), "3.2");
        assert_eq!(tick(3.0, 2), "3");
        assert_eq!(tick(2.25, 2), "2.25");
        assert_eq!(tick(-0.0001, 2), "0");
        assert_eq!(tick(40.0, 0), "40");
    }

    #[test]
    fn zones_are_shaded_for_all_variants_or_none() {
        let a: Vec<f64> = (0..10).map(f64::from).collect();
        let one = (a.clone(), vec![1, 1, 2, 2, 1, 1, 1, 1, 1, 1]);
        let other = (a.clone(), vec![1, 2, 2, 2, 1, 1, 1, 1, 1, 1]);
        assert!(shared_zones(&[one.clone(), one.clone()], 10.0));
        assert!(!shared_zones(&[one, other], 10.0));
    }
}
