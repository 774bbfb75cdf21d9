//! The figures of a `[dynamics]` run (PNG and SVG, drawn like the rest of the figure set):
//! for a speed list (f) the dynamic factor beside ISO 6336-1 K_v and (g) the DTE peak-to-peak and
//! RMS over speed, both with the resonance speeds marked; for a single speed (f) the DTE time
//! history beside the LSTE; always (h) the DTE amplitude spectrum at the history's speed.

use std::path::Path;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::dynamics_out::DynamicsRun;
use crate::plots::{
    axes, err, frame, headroom, legend, line_style, padded, page, pf, pu, px, save, Chart, Figure,
    FigureSet, FAMILY,
};

/// Figure files (without extension) of a speed list.
pub const SWEEP_FIGURES: [&str; 4] = [
    "fig_f_dynamic_factor",
    "fig_g_dte_over_speed",
    "fig_h_dte_spectrum",
    "fig_l_campbell",
];
/// Figure files (without extension) of a single speed.
pub const SINGLE_FIGURES: [&str; 2] = ["fig_f_dte_history", "fig_h_dte_spectrum"];

const MODEL: RGBColor = RGBColor(0, 0, 0);
const ISO: RGBColor = RGBColor(213, 94, 0);
const RMS: RGBColor = RGBColor(0, 114, 178);
const RES: RGBColor = RGBColor(200, 40, 40);
const SUB: RGBColor = RGBColor(140, 140, 140);

/// Renders the dynamics figures into `dir`; returns the file names.
pub fn render(dir: &Path, run: &DynamicsRun, settings: &str) -> Result<Vec<String>> {
    let mut files = Vec::new();
    if run.config.is_sweep && run.results.len() > 1 {
        files.extend(save(
            dir,
            SWEEP_FIGURES[0],
            &Fig {
                run,
                settings,
                which: 0,
            },
        )?);
        files.extend(save(
            dir,
            SWEEP_FIGURES[1],
            &Fig {
                run,
                settings,
                which: 1,
            },
        )?);
        files.extend(save(
            dir,
            SWEEP_FIGURES[3],
            &Fig {
                run,
                settings,
                which: 4,
            },
        )?);
    } else {
        files.extend(save(
            dir,
            SINGLE_FIGURES[0],
            &Fig {
                run,
                settings,
                which: 2,
            },
        )?);
    }
    files.extend(save(
        dir,
        "fig_h_dte_spectrum",
        &Fig {
            run,
            settings,
            which: 3,
        },
    )?);
    Ok(files)
}

struct Fig<'a> {
    run: &'a DynamicsRun,
    settings: &'a str,
    which: usize,
}

impl Figure for Fig<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let set = FigureSet {
            variants: &[],
            study_key: None,
            settings: self.settings,
        };
        let settings_line = format!(
            "{}, ζ = {}, backlash {} µm, J = {:.3e}/{:.3e} kg·m²",
            self.settings,
            self.run.config.model.damping_ratio,
            crate::plots::trim(self.run.config.model.backlash * 1e6),
            self.run.config.model.pinion_inertia,
            self.run.config.model.gear_inertia
        );
        let set = FigureSet {
            settings: &settings_line,
            ..set
        };
        match self.which {
            0 => {
                let body = page(root, "(f) Dynamic factor over speed", &set)?;
                factor(&body, self.run)
            }
            1 => {
                let body = page(root, "(g) Dynamic transmission error over speed", &set)?;
                dte_over_speed(&body, self.run)
            }
            2 => {
                let r = self.run.history_result();
                let title = format!(
                    "(f) Dynamic transmission error at {} rpm",
                    crate::export::num(r.speed_rpm)
                );
                let body = page(root, &title, &set)?;
                history(&body, self.run)
            }
            4 => {
                let body = page(root, "(l) Run-up map: DTE order spectrum over speed", &set)?;
                campbell(&body, self.run)
            }
            _ => {
                let r = self.run.history_result();
                let title = format!(
                    "(h) DTE spectrum at {} rpm",
                    crate::export::num(r.speed_rpm)
                );
                let body = page(root, &title, &set)?;
                spectrum(&body, self.run)
            }
        }
    }
}

/// Vertical lines at the resonance speeds inside the x range.
fn resonances<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    run: &DynamicsRun,
    x: (f64, f64),
    y: (f64, f64),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let other = RGBColor(0, 114, 178);
    for (i, &s) in run.modal.mode_resonance_speeds_rpm.iter().enumerate() {
        if i == run.modal.mesh_mode || s < x.0 || s > x.1 {
            continue;
        }
        let style = line_style(other, 2);
        chart
            .draw_series(DashedLineSeries::new(
                [(s, y.0), (s, y.1)],
                pu(4),
                pu(6),
                style,
            ))
            .map_err(err)?
            .label(format!(
                "f_m = f_{} ({:.0} Hz, bearing mode): {s:.0} rpm",
                i + 1,
                run.modal.natural_frequencies_hz[i]
            ))
            .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], style));
    }
    for r in &run.modal.resonance_speeds {
        if r.speed_rpm < x.0 || r.speed_rpm > x.1 {
            continue;
        }
        let primary = r.kind == "primary";
        let (c, w) = if primary { (RES, 3) } else { (SUB, 2) };
        let label = match r.kind {
            "primary" => format!("primary resonance f_m = f_n: {:.0} rpm", r.speed_rpm),
            "superharmonic_2" => format!("2 f_m = f_n: {:.0} rpm", r.speed_rpm),
            "superharmonic_3" => format!("3 f_m = f_n: {:.0} rpm", r.speed_rpm),
            _ => format!("f_m = 2 f_n (parametric): {:.0} rpm", r.speed_rpm),
        };
        let style = line_style(c, w);
        chart
            .draw_series(DashedLineSeries::new(
                [(r.speed_rpm, y.0), (r.speed_rpm, y.1)],
                pu(12),
                pu(8),
                style,
            ))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], style));
    }
    Ok(())
}

/// Legend lines of the resonance marks inside the x range.
fn marks(run: &DynamicsRun, x: (f64, f64)) -> usize {
    let inside = |s: f64| s >= x.0 && s <= x.1;
    let m = &run.modal;
    m.resonance_speeds
        .iter()
        .filter(|r| inside(r.speed_rpm))
        .count()
        + m.mode_resonance_speeds_rpm
            .iter()
            .enumerate()
            .filter(|&(i, &s)| i != m.mesh_mode && inside(s))
            .count()
}

/// The legend corner away from the curve's peak.
fn corner(pts: &[(f64, f64)], x: (f64, f64)) -> SeriesLabelPosition {
    let peak = pts
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(x.0, |p| p.0);
    if peak > 0.5 * (x.0 + x.1) {
        SeriesLabelPosition::UpperLeft
    } else {
        SeriesLabelPosition::UpperRight
    }
}

fn speed_range(run: &DynamicsRun) -> (f64, f64) {
    let lo = run
        .results
        .iter()
        .map(|r| r.speed_rpm)
        .fold(f64::INFINITY, f64::min);
    let hi = run
        .results
        .iter()
        .map(|r| r.speed_rpm)
        .fold(f64::NEG_INFINITY, f64::max);
    padded(lo, hi, 0.02)
}

fn sorted(
    run: &DynamicsRun,
    f: impl Fn(&gearmesh::dynamics::SpeedResult) -> f64,
) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = run.results.iter().map(|r| (r.speed_rpm, f(r))).collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

fn factor<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, run: &DynamicsRun) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let x = speed_range(run);
    let model = sorted(run, |r| r.dynamic_factor);
    let iso: Vec<(f64, f64)> = (0..=400)
        .map(|i| {
            let s = x.0.max(1e-9) + (x.1 - x.0.max(1e-9)) * i as f64 / 400.0;
            (s, run.iso.kv(s))
        })
        .collect();
    let hi = model.iter().chain(&iso).map(|p| p.1).fold(1.0, f64::max);
    let lo = model
        .iter()
        .chain(&iso)
        .map(|p| p.1)
        .fold(1.0, f64::min)
        .min(1.0);
    let y = headroom((lo.min(0.7) - 0.05, hi), hi, 2 + marks(run, x));
    let mut chart = axes(area, x, y, "pinion speed (rpm)", "dynamic factor", 2)?;
    let s = line_style(MODEL, 3);
    chart
        .draw_series(LineSeries::new(model.clone(), s))
        .map_err(err)?
        .label("model: max F_m / F")
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], s));
    chart
        .draw_series(model.iter().map(|&p| Circle::new(p, pu(4), MODEL.filled())))
        .map_err(err)?;
    let si = line_style(ISO, 3);
    chart
        .draw_series(LineSeries::new(iso, si))
        .map_err(err)?
        .label("ISO 6336-1 method B K_v")
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], si));
    resonances(&mut chart, run, x, y)?;
    legend(&mut chart, corner(&model, x))?;
    frame(&mut chart, x, y)
}

fn dte_over_speed<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    run: &DynamicsRun,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let x = speed_range(run);
    let pp = sorted(run, |r| r.dte_pp_um);
    let rms = sorted(run, |r| r.dte_rms_um);
    let loss = sorted(run, |r| r.contact_loss_fraction);
    let hi = pp.iter().map(|p| p.1).fold(0.0, f64::max);
    let entries = 2 + usize::from(loss.iter().any(|p| p.1 > 0.0)) + marks(run, x);
    let y = headroom((0.0, hi + 1e-9), hi + 1e-9, entries);
    let mut chart = axes(area, x, y, "pinion speed (rpm)", "DTE (µm)", 2)?;
    let s = line_style(MODEL, 3);
    chart
        .draw_series(LineSeries::new(pp.clone(), s))
        .map_err(err)?
        .label("DTE peak-to-peak")
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], s));
    chart
        .draw_series(pp.iter().map(|&p| Circle::new(p, pu(4), MODEL.filled())))
        .map_err(err)?;
    let r = line_style(RMS, 3);
    chart
        .draw_series(LineSeries::new(rms, r))
        .map_err(err)?
        .label("DTE RMS about the mean")
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], r));
    if loss.iter().any(|p| p.1 > 0.0) {
        // Speeds with contact loss, marked on the axis.
        chart
            .draw_series(
                loss.iter()
                    .filter(|p| p.1 > 0.0)
                    .map(|p| TriangleMarker::new((p.0, y.1 * 0.03), pu(9), RES.filled())),
            )
            .map_err(err)?
            .label("contact lost during part of the mesh")
            .legend(move |(x, y)| TriangleMarker::new((x + px(10), y), pu(9), RES.filled()));
    }
    resonances(&mut chart, run, x, y)?;
    legend(&mut chart, corner(&pp, x))?;
    frame(&mut chart, x, y)
}

fn history<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, run: &DynamicsRun) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let r = run.history_result();
    let Some(h) = &r.history else {
        return Ok(());
    };
    // At most five mesh cycles, in ms.
    let t_end = (5.0 / r.mesh_frequency_hz).min(h.time_s.last().copied().unwrap_or(0.0));
    let idx: Vec<usize> = (0..h.time_s.len())
        .filter(|&i| h.time_s[i] <= t_end)
        .collect();
    let dte: Vec<(f64, f64)> = idx
        .iter()
        .map(|&i| (h.time_s[i] * 1e3, h.dte[i] * 1e6))
        .collect();
    let qs: Vec<(f64, f64)> = idx
        .iter()
        .map(|&i| (h.time_s[i] * 1e3, h.quasi_static[i] * 1e6))
        .collect();
    let lo = dte
        .iter()
        .chain(&qs)
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);
    let hi = dte
        .iter()
        .chain(&qs)
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let (y0, y1) = padded(lo, hi, 0.08);
    let y = (y0, y1 + 0.3 * (y1 - y0));
    let x = (0.0, t_end * 1e3);
    let mut chart = axes(
        area,
        x,
        y,
        "time in the steady state (ms)",
        "transmission error (µm)",
        2,
    )?;
    let s = line_style(MODEL, 3);
    chart
        .draw_series(LineSeries::new(dte, s))
        .map_err(err)?
        .label("dynamic TE")
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], s));
    let q = line_style(ISO, 2);
    chart
        .draw_series(DashedLineSeries::new(qs, pu(10), pu(7), q))
        .map_err(err)?
        .label("LSTE (quasi-static)")
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], q));
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    frame(&mut chart, x, y)
}

fn spectrum<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, run: &DynamicsRun) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let r = run.history_result();
    let Some(h) = &r.history else {
        return Ok(());
    };
    let dt = if h.time_s.len() > 1 {
        h.time_s[1] - h.time_s[0]
    } else {
        1.0
    };
    let (f, a) = gearmesh::dynamics::amplitude_spectrum(&h.dte, dt);
    let fm = r.mesh_frequency_hz;
    let fn_ = run.modal.mesh_mode_frequency_hz;
    let f_max = (6.5 * fm)
        .max(1.3 * fn_)
        .min(f.last().copied().unwrap_or(1.0));
    let pts: Vec<(f64, f64)> = f
        .iter()
        .zip(&a)
        .filter(|(f, _)| **f <= f_max)
        .map(|(&f, &a)| (f / 1e3, a * 1e6))
        .collect();
    // Decibels re the largest line (the harmonics and sidebands span decades).
    let hi = pts.iter().map(|p| p.1).fold(0.0, f64::max).max(1e-300);
    let floor = crate::plots::span::SPAN_FLOOR_DB;
    let db = |a: f64| (20.0 * (a / hi).log10()).max(floor);
    let y = (floor, 25.0);
    let x = (0.0, f_max / 1e3);
    let y_desc = format!("DTE (dB re {} µm)", crate::plots::trim_sig(hi));
    let mut chart = axes(area, x, y, "frequency (kHz)", &y_desc, 0)?;
    let s = line_style(MODEL, 2);
    chart
        .draw_series(
            pts.iter()
                .filter(|p| p.1 > 0.0)
                .map(|&(f, a)| PathElement::new([(f, floor), (f, db(a))], s)),
        )
        .map_err(err)?
        .label(format!("DTE (mesh frequency f_m = {:.0} Hz)", fm))
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], s));
    let res = line_style(RES, 3);
    chart
        .draw_series(DashedLineSeries::new(
            [(fn_ / 1e3, y.0), (fn_ / 1e3, y.1)],
            pu(12),
            pu(8),
            res,
        ))
        .map_err(err)?
        .label(format!("mesh mode f_n = {:.0} Hz", fn_))
        .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], res));
    // The mesh harmonics, labelled.
    let mut k = 1;
    while (k as f64) * fm <= f_max && k <= 12 {
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{k}f_m"),
                (k as f64 * fm / 1e3, 6.0),
                (FAMILY, pf(20.0)).into_font().color(&SUB),
            )))
            .map_err(err)?;
        k += 1;
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    frame(&mut chart, x, y)
}

/// Lowest level of the run-up map's colour scale (dB re the largest amplitude).
pub const MAP_FLOOR_DB: f64 = -60.0;
/// Most order rows drawn in the map (each the largest amplitude of the bins it covers).
const MAP_ROWS: usize = 400;

/// A colour for `t` in [0, 1] (dark blue → green → yellow, a perceptually ordered ramp).
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = t.clamp(0.0, 1.0);
    let i = STOPS.iter().rposition(|s| s.0 <= t).unwrap_or(0).min(3);
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let u = (t - a.0) / (b.0 - a.0);
    let c = |k: usize| (a.1[k] + u * (b.1[k] - a.1[k])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// Speed cells of the map: each speed's band from the midpoints to its neighbours.
fn speed_cells(speeds: &[f64]) -> Vec<(f64, f64)> {
    let mut s: Vec<f64> = speeds.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let mid = |i: usize| 0.5 * (s[i] + s[i + 1]);
    (0..n)
        .map(|i| {
            let lo = if i > 0 {
                mid(i - 1)
            } else if n > 1 {
                1.5 * s[0] - 0.5 * s[1]
            } else {
                s[0] - 1.0
            };
            let hi = if i + 1 < n { mid(i) } else { 2.0 * s[i] - lo };
            (lo.max(0.0), hi.max(lo + 1e-9))
        })
        .collect()
}

/// (l) the run-up map: pinion order against speed, the DTE amplitude in dB re its largest,
/// the mesh orders and the natural frequencies (order = 60 f_i / n) overlaid.
fn campbell<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, run: &DynamicsRun) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let mut res: Vec<&gearmesh::dynamics::SpeedResult> =
        run.results.iter().filter(|r| r.spectra.is_some()).collect();
    res.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    let Some(first) = res.first().and_then(|r| r.spectra.as_ref()) else {
        return Ok(());
    };
    let zp = f64::from(first.record.pinion_teeth);
    let top = first
        .dte
        .spectrum
        .order(first.dte.spectrum.len().saturating_sub(1));
    let peak = res
        .iter()
        .filter_map(|r| r.spectra.as_ref())
        .flat_map(|s| (1..s.dte.spectrum.len()).map(|h| s.dte.spectrum.amplitude(h)))
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let cells = speed_cells(&res.iter().map(|r| r.speed_rpm).collect::<Vec<_>>());
    let x = (cells[0].0, cells[cells.len() - 1].1);
    let y = (0.0, top * 1.45);
    let mut chart = axes(
        area,
        x,
        y,
        "pinion speed (rpm)",
        "order of the pinion speed",
        2,
    )?;
    let rows = MAP_ROWS.min(first.dte.spectrum.len().max(1));
    let dy = top / rows as f64;
    for (r, &(x0, x1)) in res.iter().zip(&cells) {
        let Some(s) = &r.spectra else { continue };
        let sp = &s.dte.spectrum;
        let mut level = vec![0.0_f64; rows];
        for h in 1..sp.len() {
            let row = ((sp.order(h) / dy).floor() as usize).min(rows - 1);
            level[row] = level[row].max(sp.amplitude(h));
        }
        chart
            .draw_series(
                level
                    .iter()
                    .enumerate()
                    .filter(|(_, a)| **a > 0.0)
                    .map(|(k, &a)| {
                        let db = (20.0 * (a / peak).log10()).max(MAP_FLOOR_DB);
                        let c = ramp(1.0 - db / MAP_FLOOR_DB);
                        Rectangle::new([(x0, k as f64 * dy), (x1, (k + 1) as f64 * dy)], c.filled())
                    }),
            )
            .map_err(err)?;
    }
    // Mesh orders.
    let mesh = line_style(WHITE, 1);
    let mut m = 1.0;
    while m * zp <= top {
        chart
            .draw_series(DashedLineSeries::new(
                [(x.0, m * zp), (x.1, m * zp)],
                pu(6),
                pu(6),
                mesh,
            ))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{m:.0} f_m"),
                (x.0 + 0.01 * (x.1 - x.0), m * zp + 0.01 * top),
                (FAMILY, pf(18.0)).into_font().color(&WHITE),
            )))
            .map_err(err)?;
        m += 1.0;
    }
    // Natural frequencies: order 60 f_i / n.
    let nat = line_style(RES, 2);
    for (i, f) in run.modal.natural_frequencies_hz.iter().enumerate() {
        let pts: Vec<(f64, f64)> = (0..=200)
            .map(|k| x.0.max(1e-9) + (x.1 - x.0.max(1e-9)) * k as f64 / 200.0)
            .map(|n| (n, 60.0 * f / n))
            .filter(|p| p.1 <= y.1)
            .collect();
        let series = chart.draw_series(LineSeries::new(pts, nat)).map_err(err)?;
        if i == 0 {
            series
                .label("natural frequencies (order = 60 f_i / n)")
                .legend(move |(x, y)| PathElement::new([(x - px(8), y), (x + px(28), y)], nat));
        }
    }
    for db in [0.0, -20.0, -40.0, MAP_FLOOR_DB] {
        let c = ramp(1.0 - db / MAP_FLOOR_DB);
        let text = if db == 0.0 {
            format!("0 dB = {:.3} µm", peak * 1e6)
        } else {
            format!("{db:.0} dB")
        };
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x.0, y.0), (x.0, y.0)],
                c.filled(),
            )))
            .map_err(err)?
            .label(text)
            .legend(move |(x, y)| {
                Rectangle::new(
                    [(x - px(8), y - px(8)), (x + px(20), y + px(8))],
                    c.filled(),
                )
            });
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    frame(&mut chart, x, y)
}
