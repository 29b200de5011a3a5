//! PNG line plots of panels with plotters (bundled DejaVu Sans for text), one panel per file or
//! several in the paper's layout ([`draw_grid_png`]).
//!
//! A panel with many curves of one parameter (a read-out curve per training amplitude ε_T)
//! colours them on one continuous scale and draws a colour bar instead of a legend entry per
//! curve; a small legend then explains only the line styles (solid, dashed). Background bands
//! mark the paper's regimes on ε_T axes, and red circles mark a point on a curve (the read-out at
//! ε_R = ε_T, as in the paper's Fig. 2). Curves of distinct quantities (no scale) take colours of
//! a qualitative, colour-blind-safe palette (Okabe and Ito) and, with markers, a distinct marker
//! shape each, so that they can be told apart also in grey. A curve breaks where its values are
//! missing (NaN) instead of bridging the gap.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::WriteError;

/// One curve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend name (and the CSV `series` column).
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Optional error bars (standard errors).
    pub err: Option<Vec<f64>>,
    /// Dashed line (predictions).
    pub dashed: bool,
    /// Draw markers.
    pub points: bool,
    /// Colour index among the panel's colours (None: the series' position).
    pub colour: Option<usize>,
    /// The value of the panel's colour scale this curve belongs to (e.g. its ε_T).
    pub value: Option<f64>,
    /// A point to mark with a red circle and a dashed drop line (e.g. ε_R = ε_T).
    pub mark: Option<(f64, f64)>,
    /// An explicit colour (e.g. the regime colour of its ε_T), over `colour` and `value`.
    pub rgb: Option<(u8, u8, u8)>,
    /// Kept out of the legend (its name still labels its CSV rows).
    pub unlabelled: bool,
    /// Markers only, no line through them (points that are not a curve, e.g. several per x).
    pub scatter: bool,
}

impl Series {
    /// A solid line.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series {
            name: name.into(),
            x,
            y,
            ..Default::default()
        }
    }

    /// With error bars.
    pub fn with_err(mut self, e: Vec<f64>) -> Series {
        self.err = Some(e);
        self
    }

    /// Dashed.
    pub fn dashed(mut self) -> Series {
        self.dashed = true;
        self
    }

    /// With markers.
    pub fn points(mut self) -> Series {
        self.points = true;
        self
    }

    /// With a given colour index.
    pub fn colour(mut self, k: usize) -> Series {
        self.colour = Some(k);
        self
    }

    /// Coloured by `v` on the panel's colour scale.
    pub fn value(mut self, v: f64) -> Series {
        self.value = Some(v);
        self
    }

    /// With the point (x, y) marked.
    pub fn mark(mut self, x: f64, y: f64) -> Series {
        self.mark = Some((x, y));
        self
    }

    /// In the colour `rgb`.
    pub fn rgb(mut self, rgb: (u8, u8, u8)) -> Series {
        self.rgb = Some(rgb);
        self
    }

    /// Markers only, with no line joining them.
    pub fn scatter(mut self) -> Series {
        self.points = true;
        self.scatter = true;
        self
    }

    /// Without a legend entry.
    pub fn unlabelled(mut self) -> Series {
        self.unlabelled = true;
        self
    }
}

/// A shaded stretch of the x axis (the paper's regime colours).
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Start.
    pub from: f64,
    /// End.
    pub to: f64,
    /// Fill colour (drawn light).
    pub rgb: (u8, u8, u8),
}

/// A panel: a set of curves with axis labels; written as NAME.csv and NAME.png.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// File stem.
    pub name: String,
    /// Title drawn above the plot.
    pub title: String,
    /// x label (the CSV column name, ASCII).
    pub xlabel: String,
    /// y label (the CSV column name, ASCII).
    pub ylabel: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// x axis title on the plot, in the paper's symbols (empty: `xlabel`).
    pub x_axis: String,
    /// y axis title on the plot (empty: `ylabel`).
    pub y_axis: String,
    /// Colour scale: series with a `value` are coloured by it and a colour bar with this title
    /// replaces their legend entries.
    pub scale: Option<String>,
    /// Legend of line styles only, (label, dashed), drawn with a colour scale.
    pub styles: Vec<(String, bool)>,
    /// Background bands.
    pub bands: Vec<Band>,
}

static FONT: Once = Once::new();

/// Registers the bundled DejaVu Sans as plotters' "sans-serif" (once per process).
pub fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            include_bytes!("../../assets/DejaVuSans.ttf"),
        );
    });
}

/// The qualitative palette of curves of distinct quantities: Okabe and Ito's colour-blind-safe
/// colours (their yellow, too pale on white, last), then repeating.
const PALETTE: [(u8, u8, u8); 8] = [
    (0, 114, 178),
    (213, 94, 0),
    (0, 158, 115),
    (204, 121, 167),
    (230, 159, 0),
    (86, 180, 233),
    (0, 0, 0),
    (200, 180, 0),
];

/// Colour k of the qualitative palette.
fn colour(k: usize) -> RGBColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Marker k, as a polygon around (0, 0) in pixels: circle (an octagon), square, triangle,
/// diamond, downward triangle, then repeating.
fn marker(k: usize) -> Vec<(i32, i32)> {
    match k % 5 {
        0 => vec![
            (4, 0),
            (3, 3),
            (0, 4),
            (-3, 3),
            (-4, 0),
            (-3, -3),
            (0, -4),
            (3, -3),
        ],
        1 => vec![(-3, -3), (3, -3), (3, 3), (-3, 3)],
        2 => vec![(0, -5), (4, 3), (-4, 3)],
        3 => vec![(0, -5), (4, 0), (0, 5), (-4, 0)],
        _ => vec![(0, 5), (4, -3), (-4, -3)],
    }
}

/// The stretches of consecutive finite points of a curve (a NaN breaks it).
fn runs(x: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            out.last_mut().expect("never empty").push((a, b));
        } else if !out.last().expect("never empty").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// The colour scale at t ∈ [0, 1] (viridis without its palest end, readable on white).
fn on_scale(t: f64) -> RGBColor {
    let c = colorous::VIRIDIS.eval_continuous(0.05 + 0.85 * t.clamp(0.0, 1.0));
    RGBColor(c.r, c.g, c.b)
}

/// One panel's pixel size in its own file and in a grid cell.
const CELL: (u32, u32) = (900, 650);

/// Draws `panel` to a PNG at `path`, saved atomically.
pub fn draw_png(path: &Path, panel: &Panel) -> Result<(), WriteError> {
    register_font();
    crate::io::write_atomic_file(path, |tmp| {
        let root = BitMapBackend::new(tmp, CELL).into_drawing_area();
        draw_on(&root, panel)
            .and_then(|()| root.present())
            .map_err(std::io::Error::other)
    })
}

/// Draws several panels into one PNG, `cols` per row, in the order given (the paper's panel
/// layout), under a common title.
pub fn draw_grid_png(
    path: &Path,
    title: &str,
    panels: &[&Panel],
    cols: usize,
) -> Result<(), WriteError> {
    register_font();
    let cols = cols.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(cols).max(1);
    let head = 50;
    let size = (CELL.0 * cols as u32, CELL.1 * rows as u32 + head);
    crate::io::write_atomic_file(path, |tmp| {
        let run = || -> Result<(), DrawError> {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            root.fill(&WHITE)?;
            let (top, body) = root.split_vertically(head);
            // A long title on a one-column figure (S2) shrinks to fit the width (≈ 0.55 em per
            // character) instead of running off the right edge.
            let fit = size.0 as f64 / (0.55 * title.chars().count().max(1) as f64);
            top.titled(title, ("sans-serif", fit.clamp(14.0, 30.0)))?;
            for (cell, p) in body.split_evenly((rows, cols)).iter().zip(panels) {
                draw_on(cell, p)?;
            }
            root.present()
        };
        run().map_err(std::io::Error::other)
    })
}

fn finite_range(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    (lo <= hi).then_some((lo, hi))
}

/// The range of the panel's colour scale: the smallest and largest series value.
fn scale_range(panel: &Panel) -> Option<(f64, f64)> {
    panel.scale.as_ref()?;
    finite_range(panel.series.iter().filter_map(|s| s.value))
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// What plotters reports when drawing on a bitmap fails (a font, a coordinate, the PNG encoder);
/// the PNG writers turn it into the I/O error of the file being written.
type DrawError = DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

fn draw_on(area: &Area, panel: &Panel) -> Result<(), DrawError> {
    area.fill(&WHITE)?;
    let scale = scale_range(panel);
    let (plot_area, bar_area) = match scale {
        Some(_) => {
            let (w, _) = area.dim_in_pixel();
            let (a, b) = area.split_horizontally(w.saturating_sub(105));
            (a, Some(b))
        }
        None => (area.clone(), None),
    };
    let ys = |s: &Series| -> Vec<f64> {
        s.y.iter()
            .map(|&y| {
                if panel.log_y {
                    if y > 0.0 { y.log10() } else { f64::NAN }
                } else {
                    y
                }
            })
            .collect()
    };
    let (x0, x1) =
        finite_range(panel.series.iter().flat_map(|s| s.x.iter().copied())).unwrap_or((0.0, 1.0));
    let (y0, y1) = finite_range(panel.series.iter().flat_map(|s| {
        let y = ys(s);
        let e = s.err.clone().unwrap_or_default();
        let mut v = y.clone();
        if !panel.log_y {
            for (k, &yy) in y.iter().enumerate() {
                if let Some(&ee) = e.get(k) {
                    v.push(yy + ee);
                    v.push(yy - ee);
                }
            }
        }
        v
    }))
    .unwrap_or((0.0, 1.0));
    let pad = |a: f64, b: f64| {
        let w = if b > a { b - a } else { a.abs().max(1e-3) };
        (a - 0.05 * w, b + 0.05 * w)
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = pad(y0, y1);
    let title_of = |axis: &str, label: &str| {
        if axis.is_empty() {
            label.to_string()
        } else {
            axis.to_string()
        }
    };
    let x_title = title_of(&panel.x_axis, &panel.xlabel);
    let mut y_title = title_of(&panel.y_axis, &panel.ylabel);
    if panel.log_y {
        y_title = format!("log₁₀ {y_title}");
    }
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&panel.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_title.as_str())
        .y_desc(y_title.as_str())
        .axis_desc_style(("sans-serif", 20))
        .label_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for b in &panel.bands {
        let (r, g, bl) = b.rgb;
        let (lo, hi) = (b.from.max(x0), b.to.min(x1));
        if hi > lo {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(lo, y0), (hi, y1)],
                RGBColor(r, g, bl).mix(0.22).filled(),
            )))?;
        }
    }
    let colour_of = |i: usize, s: &Series| -> RGBColor {
        match (s.rgb, scale, s.value) {
            (Some((r, g, b)), _, _) => RGBColor(r, g, b),
            (None, Some((lo, hi)), Some(v)) => {
                on_scale(if hi > lo { (v - lo) / (hi - lo) } else { 0.0 })
            }
            _ => colour(s.colour.unwrap_or(i)),
        }
    };
    let legend_by_series = scale.is_none();
    for (i, s) in panel.series.iter().enumerate() {
        let c = colour_of(i, s);
        let y = ys(s);
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&y)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(&a, &b)| (a, b))
                .collect();
        let style = c.stroke_width(2);
        // Markers by colour index on panels of distinct quantities; circles on a colour scale.
        let shape = if legend_by_series {
            marker(s.colour.unwrap_or(i))
        } else {
            marker(0)
        };
        for run in runs(&s.x, &y).into_iter().filter(|_| !s.scatter) {
            if s.dashed {
                chart.draw_series(DashedLineSeries::new(run, 8, 5, style))?;
            } else {
                chart.draw_series(LineSeries::new(run, style))?;
            }
        }
        if legend_by_series && !s.name.is_empty() && !s.unlabelled {
            let (dashed, points, scatter, shape) = (s.dashed, s.points, s.scatter, shape.clone());
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(s.name.as_str())
                .legend(move |(x, y)| {
                    let seg = if scatter {
                        0
                    } else if dashed {
                        8
                    } else {
                        20
                    };
                    let dot = if points { shape.clone() } else { Vec::new() };
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (seg, 0)], c.stroke_width(2))
                        + Polygon::new(
                            dot.iter().map(|&(a, b)| (a + 10, b)).collect::<Vec<_>>(),
                            c.filled(),
                        )
                });
        }
        if s.points {
            chart.draw_series(
                pts.iter()
                    .map(|&p| EmptyElement::at(p) + Polygon::new(shape.clone(), c.filled())),
            )?;
        }
        if let (Some(e), false) = (&s.err, panel.log_y) {
            let bars: Vec<_> =
                s.x.iter()
                    .zip(&y)
                    .zip(e)
                    .filter(|((a, b), c)| a.is_finite() && b.is_finite() && c.is_finite())
                    .map(|((&a, &b), &ee)| PathElement::new(vec![(a, b - ee), (a, b + ee)], c))
                    .collect();
            chart.draw_series(bars)?;
        }
    }
    // Marks last, above every curve.
    for s in &panel.series {
        let Some((mx, my)) = s.mark else { continue };
        let my = if panel.log_y {
            if my > 0.0 { my.log10() } else { continue }
        } else {
            my
        };
        if !(mx.is_finite() && my.is_finite()) {
            continue;
        }
        chart.draw_series(DashedLineSeries::new(
            vec![(mx, y0), (mx, my)],
            4,
            4,
            RGBColor(120, 120, 120).stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(Circle::new(
            (mx, my),
            5,
            RGBColor(215, 25, 28).stroke_width(2),
        )))?;
    }
    if !legend_by_series {
        // One entry per line style, in black.
        for (label, dashed) in &panel.styles {
            let dashed = *dashed;
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    let seg = |a: i32, b: i32| {
                        PathElement::new(vec![(a, 0), (b, 0)], BLACK.stroke_width(2))
                    };
                    if dashed {
                        EmptyElement::at((x, y)) + seg(0, 6) + seg(10, 16) + seg(20, 24)
                    } else {
                        EmptyElement::at((x, y)) + seg(0, 24) + seg(0, 0) + seg(0, 0)
                    }
                });
        }
    }
    let any_legend = if legend_by_series {
        panel
            .series
            .iter()
            .any(|s| !s.name.is_empty() && !s.unlabelled)
    } else {
        !panel.styles.is_empty()
    };
    if any_legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
    }
    if let (Some(bar), Some((lo, hi)), Some(label)) = (bar_area, scale, &panel.scale) {
        colour_bar(&bar, label, lo, hi)?;
    }
    Ok(())
}

/// A vertical colour bar from `lo` (bottom) to `hi` (top) with a title and five labelled ticks.
fn colour_bar(area: &Area, label: &str, lo: f64, hi: f64) -> Result<(), DrawError> {
    let (_, h) = area.dim_in_pixel();
    let (top, bottom) = (70i32, h as i32 - 70);
    let (left, right) = (12i32, 34i32);
    area.draw(&Text::new(
        label.to_string(),
        (left - 4, top - 34),
        ("sans-serif", 20).into_font(),
    ))?;
    let steps = (bottom - top).max(1);
    for k in 0..steps {
        let t = 1.0 - k as f64 / steps as f64;
        area.draw(&Rectangle::new(
            [(left, top + k), (right, top + k + 1)],
            on_scale(t).filled(),
        ))?;
    }
    area.draw(&Rectangle::new([(left, top), (right, bottom)], BLACK))?;
    for k in 0..5 {
        let t = k as f64 / 4.0;
        let v = lo + t * (hi - lo);
        let y = bottom - (t * (bottom - top) as f64).round() as i32;
        area.draw(&PathElement::new(vec![(right, y), (right + 5, y)], BLACK))?;
        // The ends are data values (the smallest and largest ε_T): print them exactly, so that
        // 0.015 does not read 0.01.
        let text = if k == 0 || k == 4 {
            exact_label(v)
        } else {
            tick_label(v, hi - lo)
        };
        area.draw(&Text::new(
            text,
            (right + 8, y - 8),
            ("sans-serif", 15).into_font(),
        ))?;
    }
    Ok(())
}

/// A value with up to six decimals and no trailing zeros (0.015, 0.12, 2).
fn exact_label(v: f64) -> String {
    let t = format!("{v:.6}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" { "0".into() } else { t.into() }
}

/// A tick value with as many decimals as its range needs.
fn tick_label(v: f64, range: f64) -> String {
    let digits = if range > 0.0 {
        (2.0 - range.log10().ceil()).clamp(0.0, 6.0) as usize
    } else {
        3
    };
    format!("{v:.digits$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_follow_the_range() {
        assert_eq!(tick_label(0.065, 0.06), "0.065");
        assert_eq!(tick_label(0.0625, 0.01), "0.0625");
        assert_eq!(tick_label(12.0, 100.0), "12");
        assert_eq!(exact_label(0.015), "0.015");
        assert_eq!(exact_label(0.12), "0.12");
        assert_eq!(exact_label(2.0), "2");
        assert_eq!(exact_label(0.0), "0");
    }

    #[test]
    fn colour_scale_colours_by_value_and_draws() {
        let d = tempfile::tempdir().unwrap();
        let series: Vec<Series> = (0..30)
            .map(|k| {
                let e = 0.01 + 0.003 * k as f64;
                Series::line(format!("{e}"), vec![0.0, 1.0], vec![e, 2.0 * e])
                    .value(e)
                    .mark(0.5, 1.5 * e)
            })
            .collect();
        let p = Panel {
            name: "p".into(),
            title: "t".into(),
            xlabel: "x".into(),
            ylabel: "y".into(),
            series,
            x_axis: "ε_R".into(),
            scale: Some("ε_T".into()),
            styles: vec![("in phase".into(), false), ("out of phase".into(), true)],
            bands: vec![Band {
                from: 0.0,
                to: 0.5,
                rgb: (0, 100, 0),
            }],
            ..Default::default()
        };
        assert_eq!(scale_range(&p), Some((0.01, 0.01 + 0.003 * 29.0)));
        let one = d.path().join("one.png");
        draw_png(&one, &p).unwrap();
        let grid = d.path().join("grid.png");
        draw_grid_png(&grid, "Fig", &[&p, &p, &p], 2).unwrap();
        for f in [one, grid] {
            assert_eq!(&std::fs::read(f).unwrap()[1..4], b"PNG");
        }
    }
}
