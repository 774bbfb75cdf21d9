//! The figures of a planetary set (docs/input.md §8): the phasing diagram (every mesh's
//! K_mesh against the set's time, each at its phase), the net excitation spectra of the sun,
//! ring and carrier, and K_γ against a planet's pin error.

use std::path::Path;

use anyhow::Result;
use gearmesh::planetary::dynamics::SetSpeedResult;
use gearmesh::planetary::excitation::{Direction, Member};
use gearmesh::planetary::modes::ModeType;
use gearmesh::planetary::{MeshKind, MeshResult, PlanetarySet, SetResult};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{axes, colour, err, line_style, pf, pu, px, save, Chart, Figure, FAMILY};

/// File names (without extension) of the set's figures.
pub const PLANETARY_FIGURES: [&str; 3] = [
    "fig_p1_phasing",
    "fig_p2_net_excitation",
    "fig_p3_load_sharing",
];

/// Mesh cycles of the set shown in the phasing diagram.
const PHASING_CYCLES: f64 = 2.0;

/// Planet-1 pin errors of the load-sharing figure (µm): 0 … this, in 40 steps.
pub fn sharing_errors_um(set: &PlanetarySet) -> Vec<f64> {
    let given = set
        .header()
        .pin_tangential
        .iter()
        .chain(&set.header().pin_radial)
        .fold(0.0f64, |m, e| m.max(e.abs() * 1e6));
    let top = (2.0 * given).max(20.0);
    (0..=40).map(|i| top * i as f64 / 40.0).collect()
}

/// File name (without extension) of the set's dynamics figure (with `[dynamics]`).
pub const DYNAMICS_FIGURE: &str = "fig_p4_dynamics";

struct Data<'a> {
    set: &'a PlanetarySet,
    result: &'a SetResult,
    dynamics: Option<&'a [SetSpeedResult]>,
    which: usize,
}

fn title<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    t: &str,
) -> Result<DrawingArea<DB, Shift>> {
    root.fill(&WHITE).map_err(err)?;
    let w = root.dim_in_pixel().0 as i32;
    let (top, body) = root.split_vertically(super::pu(80));
    let style = TextStyle::from((FAMILY, pf(36.0)).into_font()).pos(
        plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ),
    );
    top.draw(&Text::new(t.to_string(), (w / 2, px(18)), style))
        .map_err(err)?;
    Ok(body)
}

impl Figure for Data<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        match self.which {
            0 => phasing(root, self.set, self.result),
            1 => net(root, self.result),
            2 => sharing(root, self.set, self.result),
            _ => dynamics(root, self.set, self.result, self.dynamics.unwrap_or(&[])),
        }
    }
}

/// Renders the three figures into `dir`, and the dynamics figure when `dynamics` holds
/// speeds; returns the file names.
pub fn render_planetary(
    dir: &Path,
    set: &PlanetarySet,
    result: &SetResult,
    dynamics: Option<&[SetSpeedResult]>,
) -> Result<Vec<String>> {
    let mut files = Vec::new();
    let names = PLANETARY_FIGURES
        .iter()
        .chain(dynamics.map(|_| &DYNAMICS_FIGURE));
    for (which, name) in names.enumerate() {
        let data = Data {
            set,
            result,
            dynamics,
            which,
        };
        files.extend(save(dir, name, &data)?);
    }
    Ok(files)
}

/// (p4) The largest dynamic mesh force over the static one against the input speed, for the
/// sun–planet and planet–ring meshes, with the speeds at which mesh orders 1 and 2 meet a
/// natural frequency of the set (dashed: rotational modes, dotted: translational).
fn dynamics<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    set: &PlanetarySet,
    r: &SetResult,
    speeds: &[SetSpeedResult],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = title(
        root,
        "(p4) Dynamic factor of the set's meshes against input speed",
    )?;
    let lo = speeds
        .iter()
        .map(|s| s.speed_rpm)
        .fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().map(|s| s.speed_rpm).fold(0.0, f64::max);
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (0.5 * lo, 1.5 * lo.max(1.0))
    };
    let n = set.planets();
    let kind = |s: &SetSpeedResult, ring: bool| {
        let m = if ring { &s.meshes[n..] } else { &s.meshes[..n] };
        m.iter().map(|m| m.dynamic_factor).fold(0.0, f64::max)
    };
    let top = speeds.iter().map(|s| s.dynamic_factor).fold(1.0, f64::max);
    let mut chart = axes(
        &body,
        (lo, hi),
        (0.0, top * 1.1),
        "input speed (rpm)",
        "largest dynamic / static mesh force",
        2,
    )?;
    let per_rev = set.mesh_cycles_per_input_revolution();
    for m in r.modes.iter().filter(|m| m.frequency_hz > 1.0) {
        for order in [1.0, 2.0] {
            let rpm = m.frequency_hz / (order * per_rev) * 60.0;
            if rpm < lo || rpm > hi || m.kind == ModeType::Planet {
                continue;
            }
            let dash = if m.kind == ModeType::Rotational {
                (pu(12), pu(8))
            } else {
                (pu(3), pu(6))
            };
            chart
                .draw_series(DashedLineSeries::new(
                    [(rpm, 0.0), (rpm, top * 1.1)],
                    dash.0,
                    dash.1,
                    line_style(GRID_LINE, 2),
                ))
                .map_err(err)?;
        }
    }
    for (k, (ring, label)) in [(false, "sun–planet meshes"), (true, "planet–ring meshes")]
        .into_iter()
        .enumerate()
    {
        let c = colour(k, 2);
        let points = speeds
            .iter()
            .map(|s| (s.speed_rpm, kind(s, ring)))
            .collect();
        labelled_line(&mut chart, points, c, label.into())?;
        chart
            .draw_series(
                speeds
                    .iter()
                    .map(|s| Circle::new((s.speed_rpm, kind(s, ring)), px(5), c.filled())),
            )
            .map_err(err)?;
    }
    legend(&mut chart, 26.0)
}

/// A line of width 3 in colour `c`, named `label` in the legend.
fn labelled_line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: Vec<(f64, f64)>,
    c: RGBColor,
    label: String,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .draw_series(LineSeries::new(points, line_style(c, 3)))
        .map_err(err)?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + px(30), y)], line_style(c, 3)));
    Ok(())
}

/// The legend box of the set's figures, its labels at `size` points.
fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, size: f64) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .label_font((FAMILY, pf(size)))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// The mode marks of (p4).
const GRID_LINE: RGBColor = RGBColor(120, 120, 120);

fn phasing<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    set: &PlanetarySet,
    r: &SetResult,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = title(
        root,
        "(p1) Mesh phasing: K_mesh of every mesh against the set's mesh cycles",
    )?;
    let (upper, lower) = body.split_vertically(body.dim_in_pixel().1 / 2);
    let n = set.planets();
    for (area, kind, label) in [
        (&upper, MeshKind::SunPlanet, "sun–planet K_mesh (10⁸ N/m)"),
        (&lower, MeshKind::PlanetRing, "planet–ring K_mesh (10⁸ N/m)"),
    ] {
        let meshes: Vec<&MeshResult> = r.meshes.iter().filter(|m| m.kind == kind).collect();
        let lo = meshes
            .iter()
            .flat_map(|m| &m.k_mesh)
            .copied()
            .fold(f64::INFINITY, f64::min)
            / 1e8;
        let hi = meshes
            .iter()
            .flat_map(|m| &m.k_mesh)
            .copied()
            .fold(0.0, f64::max)
            / 1e8;
        let pad = ((hi - lo) * 0.08).max(1e-3);
        let mut chart = axes(
            area,
            (0.0, PHASING_CYCLES),
            (lo - pad, hi + pad),
            "set time τ (mesh cycles of sun–planet 1)",
            label,
            2,
        )?;
        for m in &meshes {
            let pts = m.k_mesh.len().max(1);
            let steps = (PHASING_CYCLES * pts as f64) as usize;
            let c = colour(m.planet - 1, n);
            chart
                .draw_series(LineSeries::new(
                    (0..=steps).map(|j| {
                        let tau = j as f64 / pts as f64;
                        (
                            tau,
                            MeshResult::at_set_time(&m.k_mesh, m.phase_mesh_cycles, tau) / 1e8,
                        )
                    }),
                    line_style(c, 3),
                ))
                .map_err(err)?
                .label(format!("{} (γ = {:.3})", m.name, m.phase_mesh_cycles))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + px(30), y)], line_style(c, 3))
                });
        }
        legend(&mut chart, 24.0)?;
    }
    Ok(())
}

fn net<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, r: &SetResult) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = title(
        root,
        "(p2) Net excitation on the central members by mesh order (amplitude)",
    )?;
    let rows = body.split_evenly((3, 2));
    let members = [Member::Sun, Member::Ring, Member::Carrier];
    for (i, area) in rows.iter().enumerate() {
        let member = members[i / 2];
        let dirs: &[Direction] = if i % 2 == 0 {
            &[Direction::Torque]
        } else {
            &[Direction::X, Direction::Y]
        };
        let lines: Vec<_> = r
            .net
            .iter()
            .filter(|h| h.member == member && dirs.contains(&h.direction))
            .collect();
        let top = lines
            .iter()
            .map(|h| h.amplitude)
            .fold(0.0, f64::max)
            .max(1e-9)
            * 1.15;
        let orders = lines.iter().map(|h| h.mesh_order).max().unwrap_or(1) as f64;
        let unit = dirs[0].unit();
        let what = if i % 2 == 0 { "torque" } else { "force x | y" };
        let mut chart = axes(
            area,
            (0.4, orders + 0.6),
            (0.0, top),
            "mesh order l",
            &format!("{} {what} ({unit})", member.name()),
            1,
        )?;
        for (k, d) in dirs.iter().enumerate() {
            let c = colour(k, 2.max(dirs.len()));
            let shift = if dirs.len() == 1 {
                0.0
            } else {
                (k as f64 - 0.5) * 0.3
            };
            chart
                .draw_series(lines.iter().filter(|h| h.direction == *d).map(|h| {
                    let x = h.mesh_order as f64 + shift;
                    Rectangle::new([(x - 0.13, 0.0), (x + 0.13, h.amplitude)], c.filled())
                }))
                .map_err(err)?;
        }
    }
    Ok(())
}

fn sharing<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    set: &PlanetarySet,
    r: &SetResult,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let body = title(
        root,
        "(p3) Load-sharing factor K_γ against planet 1's tangential pin error",
    )?;
    let e = sharing_errors_um(set);
    let curve = set.sharing_curve(r.nominal_k, &e.iter().map(|x| x * 1e-6).collect::<Vec<_>>());
    let top = curve
        .iter()
        .flat_map(|c| c.iter())
        .copied()
        .fold(1.0, f64::max);
    let mut chart = axes(
        &body,
        (0.0, *e.last().unwrap_or(&20.0)),
        (1.0, top + 0.05 * (top - 1.0).max(0.1)),
        "planet 1 tangential pin error (µm)",
        "K_γ = max planet load / mean",
        2,
    )?;
    for (k, label) in [(0usize, "fixed sun"), (1, "floating sun")] {
        let points = e.iter().zip(&curve).map(|(x, f)| (*x, f[k])).collect();
        labelled_line(&mut chart, points, colour(k, 2), label.into())?;
    }
    legend(&mut chart, 26.0)
}
