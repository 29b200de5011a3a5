//! The PNG of an export: the map of the field on screen with its colour bar, the stress–strain
//! loop, and the lower panel on screen (histograms, distances, or the avalanche sizes for the
//! log and graph panels), drawn with plotters at slide resolution.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::Snapshot;
use crate::tui::app::View;
use crate::tui::data::{HIST_BINS, hist_tops, histogram};
use crate::tui::theme::{ColorMode, Theme};

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type Coords =
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>;
type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Coords>;

/// Width and height of the picture.
pub(super) const SIZE: (u32, u32) = (1800, 1000);

fn rgb(c: ratatui::style::Color) -> RGBColor {
    match c {
        ratatui::style::Color::Rgb(r, g, b) => RGBColor(r, g, b),
        _ => RGBColor(128, 128, 128),
    }
}

/// Series colours: the explorer's Tableau palette, in RGB.
fn series(k: usize) -> RGBColor {
    let c = colorous::TABLEAU10[k % 10];
    RGBColor(c.r, c.g, c.b)
}

/// Why plotters could not draw (its message: the backend's errors are generic over it).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(super) struct PlotError(String);

impl PlotError {
    fn of(e: impl std::fmt::Display) -> PlotError {
        PlotError(e.to_string())
    }
}

/// Draws the picture into `path`, saved atomically (the one atomic writer, [`crate::io`]).
pub(super) fn draw(s: &Snapshot, path: &Path) -> Result<(), crate::io::WriteError> {
    crate::report::plot::register_font();
    crate::io::write_atomic_file(path, |tmp| draw_to(s, tmp).map_err(std::io::Error::other))
}

fn draw_to(s: &Snapshot, path: &Path) -> Result<(), PlotError> {
    let e = |x: DrawingAreaErrorKind<_>| PlotError::of(x);
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let root = root
        .titled(
            &format!("{} — {}", s.title, s.sample),
            ("sans-serif", 28).into_font(),
        )
        .map_err(e)?;
    let (left, right) = root.split_horizontally(SIZE.1 - 40);
    map(s, &left)?;
    let (top, bottom) = right.split_vertically((SIZE.1 - 40) / 2);
    loop_plot(s, &top)?;
    match s.view {
        View::Histograms => histograms(s, &bottom)?,
        View::Distances => distances(s, &bottom)?,
        View::Sweep => sweep(s, &bottom)?,
        View::Log | View::Graph => avalanche_sizes(s, &bottom)?,
    }
    root.present().map_err(e)?;
    Ok(())
}

fn map(s: &Snapshot, area: &Area) -> Result<(), PlotError> {
    let e = |x: DrawingAreaErrorKind<_>| PlotError::of(x);
    let Some((field, d)) = s.fields.iter().find(|(f, _)| *f == s.shown) else {
        return Ok(());
    };
    let theme = Theme {
        mode: ColorMode::TrueColor,
        ..s.theme
    };
    let colour = |v: f64| {
        let u = d.unit(v);
        rgb(if d.signed { theme.div(u) } else { theme.seq(u) })
    };
    let area = area
        .titled(
            &format!("{} ({}×{})", field.title(), s.n, s.n),
            ("sans-serif", 24).into_font(),
        )
        .map_err(e)?;
    let (w, h) = area.dim_in_pixel();
    let bar_h = 70u32;
    let side = w.min(h.saturating_sub(bar_h)).saturating_sub(20);
    let cell = (side as f64 / s.n as f64).max(1.0);
    let x0 = ((w as f64 - cell * s.n as f64) / 2.0) as i32;
    let y0 = 10i32;
    for y in 0..s.n {
        for x in 0..s.n {
            let (a, b) = (
                (x0 + (x as f64 * cell) as i32, y0 + (y as f64 * cell) as i32),
                (
                    x0 + ((x + 1) as f64 * cell) as i32,
                    y0 + ((y + 1) as f64 * cell) as i32,
                ),
            );
            area.draw(&Rectangle::new([a, b], colour(d.at(x, y)).filled()))
                .map_err(e)?;
        }
    }
    // The colour bar, with its ends.
    let by = y0 + (cell * s.n as f64) as i32 + 15;
    let bw = (cell * s.n as f64) as i32;
    for k in 0..bw {
        let t = k as f64 / (bw - 1).max(1) as f64;
        let v = d.lo + (d.hi - d.lo) * t;
        area.draw(&Rectangle::new(
            [(x0 + k, by), (x0 + k + 1, by + 20)],
            colour(v).filled(),
        ))
        .map_err(e)?;
    }
    let font = ("sans-serif", 18).into_font();
    let fmt = |v: f64| {
        if v.fract() == 0.0 {
            format!("{v:.0}")
        } else {
            format!("{v:.4}")
        }
    };
    area.draw(&Text::new(fmt(d.lo), (x0, by + 25), font.clone()))
        .map_err(e)?;
    area.draw(&Text::new(fmt(d.hi), (x0 + bw - 60, by + 25), font))
        .map_err(e)?;
    Ok(())
}

fn chart<'a, 'b>(
    area: &'a Area<'b>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
    (xd, yd): (&str, &str),
) -> Result<Chart<'a, 'b>, PlotError> {
    let mut c = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(75)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(PlotError::of)?;
    c.configure_mesh()
        .x_desc(xd)
        .y_desc(yd)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 20))
        .draw()
        .map_err(PlotError::of)?;
    Ok(c)
}

fn range(v: impl Iterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if lo > hi {
        return (-min_span, min_span);
    }
    let pad = ((hi - lo) * 0.05).max(min_span * 0.1);
    (lo - pad, hi + pad)
}

fn legend<'a, 'b: 'a>(c: &mut Chart<'a, 'b>) -> Result<(), PlotError> {
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(PlotError::of)
}

fn loop_plot(s: &Snapshot, area: &Area) -> Result<(), PlotError> {
    let recent: Vec<_> = s.curve.iter().filter(|p| p.cycle + 4 >= s.cycle).collect();
    let xs = range(
        recent
            .iter()
            .map(|p| p.strain)
            .chain([s.amplitude, -s.amplitude]),
        0.01,
    );
    let ys = range(recent.iter().map(|p| p.stress), 0.01);
    let mut c = chart(
        area,
        "stress–strain loop",
        xs,
        ys,
        ("ε (strain)", "Σ (stress)"),
    )?;
    let old: Vec<(f64, f64)> = recent
        .iter()
        .filter(|p| p.cycle < s.cycle)
        .map(|p| (p.strain, p.stress))
        .collect();
    let cur: Vec<(f64, f64)> = recent
        .iter()
        .filter(|p| p.cycle == s.cycle)
        .map(|p| (p.strain, p.stress))
        .collect();
    let grey = RGBColor(170, 170, 170);
    if !old.is_empty() {
        c.draw_series(LineSeries::new(old, grey.stroke_width(2)))
            .map_err(PlotError::of)?
            .label("earlier cycles")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2))
            });
    }
    let c0 = series(0);
    c.draw_series(LineSeries::new(cur, c0.stroke_width(3)))
        .map_err(PlotError::of)?
        .label(format!("cycle {}", s.cycle))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c0.stroke_width(3)));
    legend(&mut c)
}

fn histograms(s: &Snapshot, area: &Area) -> Result<(), PlotError> {
    let (left, right) = area.split_horizontally(area.dim_in_pixel().0 / 2);
    let (kappa, lambda) = s.weibull;
    let (top, xtop) = hist_tops(lambda, &s.thresholds[2], &s.thresholds[3]);
    let sets = [
        (
            &left,
            "thresholds σ⁺, σ⁻",
            "σ (threshold)",
            top,
            [("σ⁺", 0usize), ("σ⁻", 1usize)],
        ),
        (
            &right,
            "distances to threshold x⁺, x⁻",
            "x (strength)",
            xtop,
            [("x⁺", 2usize), ("x⁻", 3usize)],
        ),
    ];
    for (k, (a, title, xd, hi, pair)) in sets.into_iter().enumerate() {
        let hs: Vec<Vec<(f64, f64)>> = pair
            .iter()
            .map(|(_, i)| histogram(&s.thresholds[*i], 0.0, hi, HIST_BINS))
            .collect();
        let ymax = hs.iter().flatten().map(|p| p.1).fold(1e-9, f64::max) * 1.1;
        let mut c = chart(a, title, (0.0, hi), (0.0, ymax), (xd, "density"))?;
        for (j, (name, _)) in pair.iter().enumerate() {
            let col = series(j);
            c.draw_series(LineSeries::new(hs[j].clone(), col.stroke_width(2)))
                .map_err(PlotError::of)?
                .label(*name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
        }
        if k == 0 {
            let prior: Vec<(f64, f64)> = (0..=120)
                .map(|j| {
                    let x = hi * j as f64 / 120.0;
                    let u = x / lambda;
                    (
                        x,
                        kappa / lambda * u.powf(kappa - 1.0) * (-u.powf(kappa)).exp(),
                    )
                })
                .collect();
            let col = series(2);
            c.draw_series(DashedLineSeries::new(prior, 6, 4, col.stroke_width(2)))
                .map_err(PlotError::of)?
                .label("Weibull prior")
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
        } else {
            let m = 2.0 * s.amplitude;
            let col = series(3);
            c.draw_series(DashedLineSeries::new(
                vec![(m, 0.0), (m, ymax)],
                6,
                4,
                col.stroke_width(2),
            ))
            .map_err(PlotError::of)?
            .label("2ε_T")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
        }
        legend(&mut c)?;
    }
    Ok(())
}

fn distances(s: &Snapshot, area: &Area) -> Result<(), PlotError> {
    let xmax = s
        .readouts
        .iter()
        .flat_map(|r| r.points.iter().map(|p| p.0))
        .fold(s.amplitude * 2.0, f64::max);
    let ymax = s
        .readouts
        .iter()
        .flat_map(|r| r.points.iter().flat_map(|p| [p.1, p.2]))
        .fold(0.05, f64::max)
        * 1.1;
    let refs: Vec<String> = s
        .readouts
        .iter()
        .enumerate()
        .map(|(k, r)| format!("#{} {}", k + 1, if r.antipode { "T′" } else { "T" }))
        .collect();
    let title = if refs.is_empty() {
        "read-out distances (none yet)".to_string()
    } else {
        format!("distances to the start state ({})", refs.join(", "))
    };
    let mut c = chart(area, &title, (0.0, xmax), (0.0, ymax), ("ε_R", "d"))?;
    for (k, r) in s.readouts.iter().enumerate() {
        let col = series(k);
        let tag = format!(
            "#{} {}{}",
            k + 1,
            if r.antipode { "T′" } else { "T" },
            if r.phase > 0 { "+" } else { "−" }
        );
        let dst: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.1)).collect();
        let dm: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.2)).collect();
        c.draw_series(LineSeries::new(dst.clone(), col.stroke_width(3)))
            .map_err(PlotError::of)?
            .label(format!("d_st {tag}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(3)));
        c.draw_series(dst.iter().map(|&p| Circle::new(p, 4, col.filled())))
            .map_err(PlotError::of)?;
        c.draw_series(DashedLineSeries::new(dm.clone(), 6, 4, col.stroke_width(2)))
            .map_err(PlotError::of)?
            .label(format!("d_m {tag}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(1)));
        c.draw_series(dm.iter().map(|&p| Circle::new(p, 4, col.stroke_width(2))))
            .map_err(PlotError::of)?;
    }
    let grey = RGBColor(120, 120, 120);
    c.draw_series(DashedLineSeries::new(
        vec![(s.amplitude, 0.0), (s.amplitude, ymax)],
        4,
        4,
        grey.stroke_width(2),
    ))
    .map_err(PlotError::of)?
    .label("ε_T")
    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
    legend(&mut c)
}

/// The sweep's limit-cycle fractions against ε_T (Fig. 2B), with ε_hys and ε_irr once found.
fn sweep(s: &Snapshot, area: &Area) -> Result<(), PlotError> {
    let Some(r) = &s.sweep else {
        return avalanche_sizes(s, area);
    };
    let xs = range(r.amps.iter().copied(), 0.01);
    let title = format!("limit cycles · {} glasses, 𝒩_T {}", r.glasses, r.cycles);
    let mut c = chart(area, &title, xs, (0.0, 1.05), ("ε_T", "fraction"))?;
    let classes: [(&str, &Vec<f64>); 4] = [
        ("elastic", &r.elastic),
        ("period 1", &r.period1),
        ("multiperiodic", &r.multi),
        ("none", &r.none),
    ];
    for (k, (name, v)) in classes.into_iter().enumerate() {
        let col = series(k);
        let pts: Vec<(f64, f64)> = r.amps.iter().copied().zip(v.iter().copied()).collect();
        c.draw_series(LineSeries::new(pts.clone(), col.stroke_width(3)))
            .map_err(PlotError::of)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(3)));
        c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, col.filled())))
            .map_err(PlotError::of)?;
    }
    let grey = RGBColor(120, 120, 120);
    for (name, x) in [("ε_hys", r.eps_hys.value), ("ε_irr", r.eps_irr.value)] {
        let Some(x) = x else { continue };
        c.draw_series(DashedLineSeries::new(
            vec![(x, 0.0), (x, 1.05)],
            4,
            4,
            grey.stroke_width(2),
        ))
        .map_err(PlotError::of)?
        .label(format!("{name} {x:.3}"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
    }
    legend(&mut c)
}

fn avalanche_sizes(s: &Snapshot, area: &Area) -> Result<(), PlotError> {
    let pts: Vec<(f64, f64)> = s
        .avalanches
        .iter()
        .map(|a| (a.strain, a.size as f64))
        .collect();
    let xs = range(
        pts.iter().map(|p| p.0).chain([s.amplitude, -s.amplitude]),
        0.01,
    );
    let ymax = pts.iter().map(|p| p.1).fold(1.0, f64::max) * 1.1;
    let mut c = chart(
        area,
        "avalanches",
        xs,
        (0.0, ymax),
        ("ε (strain)", "size (slips)"),
    )?;
    let col = series(0);
    c.draw_series(pts.iter().map(|&p| Circle::new(p, 3, col.filled())))
        .map_err(PlotError::of)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn rgb_passes_truecolor_through() {
        assert_eq!(
            super::rgb(ratatui::style::Color::Rgb(1, 2, 3)),
            plotters::style::RGBColor(1, 2, 3)
        );
    }
}
