//! A model-against-reference figure: K_mesh curves of several models over one mesh cycle beside
//! reference points (the finite-element comparison of docs/model.md §23.4 and docs/validation.md).

use std::path::Path;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    axes, err, exponent, frame, legend, line_style, padded, page, px, save, superscript, thin,
    Figure, FigureSet,
};

/// One model's curve: label, colour, width, dashed, (θ, K) points.
pub struct Curve {
    /// Legend entry.
    pub label: String,
    /// Line colour.
    pub colour: RGBColor,
    /// Dashed (true) or solid.
    pub dashed: bool,
    /// (x, K_mesh N/m).
    pub points: Vec<(f64, f64)>,
}

/// Reference points drawn as markers.
pub struct Markers {
    /// Legend entry.
    pub label: String,
    /// Marker colour.
    pub colour: RGBColor,
    /// Filled circles (true) or open squares.
    pub filled: bool,
    /// (x, K_mesh N/m).
    pub points: Vec<(f64, f64)>,
}

struct ComparisonFigure<'a> {
    title: &'a str,
    x_desc: &'a str,
    set: &'a FigureSet<'a>,
    curves: &'a [Curve],
    markers: &'a [Markers],
}

impl Figure for ComparisonFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let body = page(root, self.title, self.set)?;
        let all = || {
            self.curves
                .iter()
                .flat_map(|c| c.points.iter())
                .chain(self.markers.iter().flat_map(|m| m.points.iter()))
        };
        let (x0, x1) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
        let (lo, hi) = super::min_max(all().map(|p| &p.1));
        let e = exponent(hi);
        let scale = 10f64.powi(e);
        let y = padded(lo / scale, hi / scale, 0.1);
        let x = (x0, x1);
        let mut chart = axes(
            &body,
            x,
            y,
            self.x_desc,
            &format!("Mesh stiffness K_mesh (10{} N/m)", superscript(e)),
            2,
        )?;
        for c in self.curves {
            let pts: Vec<(f64, f64)> = c.points.iter().map(|&(a, k)| (a, k / scale)).collect();
            let style = line_style(c.colour, 3);
            let colour = c.colour;
            if c.dashed {
                chart
                    .draw_series(DashedLineSeries::new(
                        thin(pts, x, y),
                        px(12) as u32,
                        px(8) as u32,
                        style,
                    ))
                    .map_err(err)?
            } else {
                chart
                    .draw_series(LineSeries::new(thin(pts, x, y), style))
                    .map_err(err)?
            }
            .label(c.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + px(36), y)], line_style(colour, 3))
            });
        }
        for m in self.markers {
            let colour = m.colour;
            let r = px(7);
            let pts = m.points.iter().map(|&(a, k)| (a, k / scale));
            if m.filled {
                chart
                    .draw_series(pts.map(|p| Circle::new(p, r, colour.filled())))
                    .map_err(err)?
                    .label(m.label.clone())
                    .legend(move |(x, y)| Circle::new((x + px(18), y), r, colour.filled()));
            } else {
                let stroke = colour.stroke_width(px(2) as u32);
                chart
                    .draw_series(
                        pts.map(|p| {
                            EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], stroke)
                        }),
                    )
                    .map_err(err)?
                    .label(m.label.clone())
                    .legend(move |(x, y)| {
                        Rectangle::new([(x + px(18) - r, y - r), (x + px(18) + r, y + r)], stroke)
                    });
            }
        }
        frame(&mut chart, x, y)?;
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    }
}

/// Renders a comparison figure named `name` into `dir`; returns the files.
pub fn render_comparison(
    dir: &Path,
    name: &str,
    title: &str,
    x_desc: &str,
    settings: &str,
    curves: &[Curve],
    markers: &[Markers],
) -> Result<Vec<String>> {
    let set = FigureSet {
        variants: &[],
        study_key: None,
        settings,
    };
    let fig = ComparisonFigure {
        title,
        x_desc,
        set: &set,
        curves,
        markers,
    };
    Ok(save(dir, name, &fig)?.to_vec())
}
