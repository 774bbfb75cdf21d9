//! (g) A faulty run beside its healthy twin: K_mesh and LSTE over the sweep, with the passes of
//! the faulty teeth through the mesh shaded (docs/model.md §19).

use std::path::Path;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    axes, err, exponent, frame, headroom, legend, line_style, padded, page, px, save, superscript,
    thin, x_range, zones, Figure, FigureSet,
};
use crate::faults_out::FaultComparison;
use crate::runner::VariantResult;

/// File name (without extension) of the fault figure.
pub const FAULTS_FIGURE: &str = "fig_j_faults";

const PASS: RGBColor = RGBColor(250, 215, 205);
const HEALTHY: RGBColor = RGBColor(120, 120, 120);
const FAULTY: RGBColor = RGBColor(200, 40, 30);

struct FaultsFigure<'a> {
    set: &'a FigureSet<'a>,
    faulty: &'a VariantResult,
    cmp: &'a FaultComparison,
}

impl Figure for FaultsFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let title = format!("(j) Healthy and faulty mesh: {}", self.cmp.label);
        let body = page(root, &title, self.set)?;
        let rows = body.split_evenly((2, 1));
        let (f, h) = (&self.faulty.trace, &self.cmp.healthy.trace);
        let x = x_range(std::slice::from_ref(self.faulty));
        let passes: Vec<u8> = self.cmp.in_mesh.iter().map(|&b| u8::from(b)).collect();
        for (idx, area) in rows.iter().enumerate() {
            let (hv, fv) = if idx == 0 {
                (&h.k_mesh, &f.k_mesh)
            } else {
                (&h.lste_um, &f.lste_um)
            };
            let (lo, hi) = super::min_max(hv.iter().chain(fv.iter()));
            let (scale, y_desc) = if idx == 0 {
                let e = exponent(hi);
                (10f64.powi(e), format!("K_mesh (10{} N/m)", superscript(e)))
            } else {
                (1.0, "LSTE (µm)".to_string())
            };
            // Transmission error from 0, as figure (b) (and the bitmap backend's thick lines then
            // stay inside the plot at the steep flanks).
            let lo = if idx == 0 { lo } else { lo.min(0.0) };
            let y = padded(lo / scale, hi / scale, 0.08);
            // A half-height panel: room for its three legend entries above the curves.
            let y = headroom(y, hi / scale, 10);
            let mut chart = axes(area, x, y, "Pinion angle θ (°)", &y_desc, 2)?;
            let z = zones(&f.angle_deg, &passes, 1, x.1);
            if !z.is_empty() {
                chart
                    .draw_series(z.into_iter().map(|(a, b)| {
                        Rectangle::new([(a.max(x.0), y.0), (b.min(x.1), y.1)], PASS.filled())
                    }))
                    .map_err(err)?
                    .label("faulty tooth in mesh")
                    .legend(|(x, y)| {
                        Rectangle::new([(x, y - px(9)), (x + px(36), y + px(9))], PASS.filled())
                    });
            }
            for (data, c, width, name) in [(hv, HEALTHY, 5, "healthy"), (fv, FAULTY, 3, "faulty")] {
                let pts = f.angle_deg.iter().zip(data).map(|(&a, &v)| (a, v / scale));
                chart
                    .draw_series(LineSeries::new(thin(pts, x, y), line_style(c, width)))
                    .map_err(err)?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + px(36), y)], line_style(c, 3))
                    });
            }
            frame(&mut chart, x, y)?;
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    }
}

/// Renders figure (g) into `dir`; returns the files.
pub fn render_faults(
    dir: &Path,
    set: &FigureSet,
    faulty: &VariantResult,
    cmp: &FaultComparison,
) -> Result<Vec<String>> {
    Ok(save(dir, FAULTS_FIGURE, &FaultsFigure { set, faulty, cmp })?.to_vec())
}
