//! (k) The contact pattern of a sliced pair (docs/model.md §22): the line load over face width ×
//! line of action at the position of the largest face load factor and its envelope over the first
//! mesh cycle, as LTCA tools draw it.

use std::path::Path;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{axes, err, frame, page, px, save, trim, Figure, FigureSet};
use crate::runner::ContactPattern;

/// File name (without extension) of the contact-pattern figure.
pub const PATTERN_FIGURE: &str = "fig_k_contact_pattern";

/// White → yellow → red → dark red for 0 … 1 of the largest line load.
fn heat(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.5 {
        let u = t / 0.5;
        (255.0, 255.0 - 40.0 * u, 255.0 - 215.0 * u)
    } else {
        let u = (t - 0.5) / 0.5;
        (255.0 - 105.0 * u, 215.0 - 215.0 * u, 40.0 - 40.0 * u)
    };
    RGBColor(r as u8, g as u8, b as u8)
}

struct PatternFigure<'a> {
    set: &'a FigureSet<'a>,
    p: &'a ContactPattern,
}

impl Figure for PatternFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let p = self.p;
        let body = page(
            root,
            "(k) Contact pattern: line load over face width and line of action",
            self.set,
        )?;
        let (plots, bar) = body.split_horizontally(body.dim_in_pixel().0 - px(170).max(0) as u32);
        let cols = plots.split_evenly((1, 2));
        let half = 0.5 * p.face_width_mm;
        let x = (-half, half);
        let y = (p.s_a_mm, p.s_e_mm);
        let qmax = p
            .envelope
            .iter()
            .cloned()
            .fold(0.0_f64, f64::max)
            .max(1e-12);
        let w = p.face_width_mm / p.slices as f64;
        let ds = (p.s_e_mm - p.s_a_mm) / p.bins as f64;
        for (i, area) in cols.iter().enumerate() {
            let desc = if i == 0 {
                format!(
                    "at θ = {}° (face load factor {:.3})",
                    trim(p.worst_angle_deg),
                    p.worst_factor
                )
            } else {
                "envelope over the first mesh cycle".to_string()
            };
            let (title, plot) = area.split_vertically(px(50).max(0) as u32);
            title
                .draw(&Text::new(
                    desc,
                    (px(140), px(8)),
                    (super::FAMILY, super::pf(28.0)),
                ))
                .map_err(err)?;
            let mut chart = axes(
                &plot,
                x,
                y,
                "Face position y (mm)",
                "Line of action s (mm)",
                1,
            )?;
            if i == 0 {
                chart
                    .draw_series(p.worst.iter().map(|&(yy, ss, q)| {
                        Rectangle::new(
                            [(yy - 0.5 * w, ss - 0.5 * ds), (yy + 0.5 * w, ss + 0.5 * ds)],
                            heat(q / qmax).filled(),
                        )
                    }))
                    .map_err(err)?;
            } else {
                let cells = (0..p.slices).flat_map(|j| (0..p.bins).map(move |b| (j, b)));
                chart
                    .draw_series(cells.filter_map(|(j, b)| {
                        let q = p.envelope[j * p.bins + b];
                        (q > 0.0).then(|| {
                            let y0 = -half + j as f64 * w;
                            let s0 = p.s_a_mm + b as f64 * ds;
                            Rectangle::new([(y0, s0), (y0 + w, s0 + ds)], heat(q / qmax).filled())
                        })
                    }))
                    .map_err(err)?;
            }
            frame(&mut chart, x, y)?;
        }
        // Colour bar.
        let (bw, bh) = (bar.dim_in_pixel().0 as i32, bar.dim_in_pixel().1 as i32);
        let (top, bottom) = (px(110), bh - px(140));
        let steps = 60;
        for k in 0..steps {
            let t0 = top + (bottom - top) * k / steps;
            let t1 = top + (bottom - top) * (k + 1) / steps;
            let t = 1.0 - (k as f64 + 0.5) / steps as f64;
            bar.draw(&Rectangle::new(
                [(px(20), t0), (px(60), t1)],
                heat(t).filled(),
            ))
            .map_err(err)?;
        }
        let label = |v: f64, yy: i32| {
            Text::new(
                format!("{v:.0}"),
                (px(68), yy - px(12)),
                (super::FAMILY, super::pf(26.0)),
            )
        };
        bar.draw(&label(qmax, top)).map_err(err)?;
        bar.draw(&label(0.5 * qmax, (top + bottom) / 2))
            .map_err(err)?;
        bar.draw(&label(0.0, bottom)).map_err(err)?;
        bar.draw(&Text::new(
            "N/mm",
            (px(20), top - px(50)),
            (super::FAMILY, super::pf(26.0)),
        ))
        .map_err(err)?;
        let _ = bw;
        Ok(())
    }
}

/// Renders figure (k) into `dir`; returns the files.
pub fn render_pattern(dir: &Path, set: &FigureSet, p: &ContactPattern) -> Result<Vec<String>> {
    Ok(save(dir, PATTERN_FIGURE, &PatternFigure { set, p })?.to_vec())
}
