//! (i) The spectra over a span of several mesh cycles: K_mesh and LSTE against the order per
//! pinion revolution and per gear revolution, so the mesh orders, their sidebands and the
//! once-per-revolution orders of runout and pitch errors show (docs/model.md §17).

use std::path::Path;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    axes, colour, draw_legend, err, frame, line_style, page, save, with_legend, Entries, Figure,
    FigureSet, Mark,
};

/// File name (without extension) of the span-spectrum figure.
pub const SPAN_FIGURE: &str = "fig_i_span_spectrum";

/// Mesh orders shown: 2.5 mesh orders, so the first two mesh harmonics with their sidebands.
const SHOWN_MESH_ORDERS: f64 = 2.5;
/// Lowest level of the span spectra (dB re each panel's largest line).
pub const SPAN_FLOOR_DB: f64 = -80.0;

struct SpanFigure<'a> {
    set: &'a FigureSet<'a>,
}

impl Figure for SpanFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let set = self.set;
        let v0 = set.variants.iter().find(|v| v.span.is_some());
        let Some(v0) = v0 else { return Ok(()) };
        let s0 = v0.span.as_ref().expect("found above");
        let title = format!(
            "(i) Spectra over the sweep: {} mesh cycles = {} pinion, {} gear revolutions",
            v0.cycles,
            super::trim(s0.pinion_revolutions),
            super::trim(s0.gear_revolutions)
        );
        let body = page(root, &title, set)?;
        let (w, h) = body.dim_in_pixel();
        let rows = body.split_evenly((2, 2));
        let _ = (w, h);
        let (zp, zg) = v0.teeth;
        for (idx, area) in rows.iter().enumerate() {
            // Room above each panel so its axis label clears the subtitle.
            let area = &area.margin(super::pu(16), 0, 0, 0);
            let signal = idx / 2; // 0: K_mesh, 1: LSTE
            let per_gear = idx % 2 == 1;
            let z = if per_gear { zg } else { zp };
            let x_max = SHOWN_MESH_ORDERS * f64::from(z);
            let spectra: Vec<(usize, Vec<(f64, f64)>)> = set
                .variants
                .iter()
                .enumerate()
                .filter_map(|(i, v)| {
                    let s = v.span.as_ref()?;
                    let data = if signal == 0 { &s.k_mesh } else { &s.lste_um };
                    let revs = if per_gear {
                        s.gear_revolutions
                    } else {
                        s.pinion_revolutions
                    };
                    let comps = gearmesh::mesh_cycle::span_spectrum(
                        data,
                        s.pinion_revolutions,
                        s.gear_revolutions,
                        x_max * s.pinion_revolutions / revs,
                    );
                    Some((
                        i,
                        comps
                            .iter()
                            .map(|c| {
                                let o = if per_gear {
                                    c.gear_order
                                } else {
                                    c.pinion_order
                                };
                                (o, c.amplitude)
                            })
                            .filter(|(o, _)| *o <= x_max)
                            .collect(),
                    ))
                })
                .collect();
            let hi = spectra
                .iter()
                .flat_map(|(_, c)| c.iter().map(|p| p.1))
                .fold(0.0, f64::max)
                .max(f64::MIN_POSITIVE);
            // Decibels re the panel's largest line: a fault's once-per-revolution comb sits
            // 30–60 dB below the mesh order, invisible on a linear axis.
            let db = |a: f64| (20.0 * (a / hi).log10()).max(SPAN_FLOOR_DB);
            let y = (SPAN_FLOOR_DB, 8.0);
            let (y_desc, reference) = if signal == 0 {
                ("K_mesh (dB)", format!("0 dB = {} N/m", super::trim_sig(hi)))
            } else {
                ("LSTE (dB)", format!("0 dB = {} µm", super::trim_sig(hi)))
            };
            let x_desc = if per_gear {
                format!("order of the gear (mesh order z_g = {zg})")
            } else {
                format!("order of the pinion (mesh order z_p = {zp})")
            };
            let decimals = 0;
            let n = set.variants.len();
            let (plot, side) = if n > 1 {
                let (p, s) = with_legend(area);
                (p, Some(s))
            } else {
                (area.clone(), None)
            };
            let mut chart = axes(&plot, (0.0, x_max), y, &x_desc, y_desc, decimals)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    reference,
                    (0.62 * x_max, 5.0),
                    (super::FAMILY, super::pf(18.0)).into_font(),
                )))
                .map_err(err)?;
            let mut entries: Entries = Vec::new();
            for (i, comps) in &spectra {
                let c = colour(*i, n);
                chart
                    .draw_series(comps.iter().filter(|p| p.1 > 0.0).map(|&(o, a)| {
                        PathElement::new(vec![(o, SPAN_FLOOR_DB), (o, db(a))], line_style(c, 2))
                    }))
                    .map_err(err)?;
                entries.push((
                    super::variant_label(set, &set.variants[*i]),
                    Mark::Line(line_style(c, 3)),
                ));
            }
            frame(&mut chart, (0.0, x_max), y)?;
            if let Some(side) = &side {
                draw_legend(side, &entries)?;
            }
        }
        Ok(())
    }
}

/// Renders figure (f) into `dir` when some variant spans several mesh cycles; returns the files.
pub fn render_span(dir: &Path, set: &FigureSet) -> Result<Vec<String>> {
    if set.variants.iter().all(|v| v.span.is_none()) {
        return Ok(Vec::new());
    }
    Ok(save(dir, SPAN_FIGURE, &SpanFigure { set })?.to_vec())
}
