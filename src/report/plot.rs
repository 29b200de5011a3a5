//! PNG line plots of panels with plotters (bundled DejaVu Sans for text).

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

use super::WriteError;

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend name.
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
}

impl Series {
    /// A solid line.
    pub fn line(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Series {
        Series {
            name: name.into(),
            x,
            y,
            err: None,
            dashed: false,
            points: false,
            colour: None,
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
}

/// A panel: a set of curves with axis labels; written as NAME.csv and NAME.png.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// File stem.
    pub name: String,
    /// Title drawn above the plot.
    pub title: String,
    /// x label (also the CSV column name).
    pub xlabel: String,
    /// y label.
    pub ylabel: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Logarithmic y axis.
    pub log_y: bool,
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

fn colour(k: usize, n: usize) -> RGBColor {
    let t = if n <= 1 {
        0.0
    } else {
        k as f64 / (n - 1) as f64
    };
    let c = colorous::VIRIDIS.eval_continuous(0.05 + 0.85 * t);
    RGBColor(c.r, c.g, c.b)
}

/// Draws `panel` to a PNG at `path`, saved atomically.
pub fn draw_png(path: &Path, panel: &Panel) -> Result<(), WriteError> {
    register_font();
    crate::io::write_atomic_file(path, |tmp| draw(tmp, panel).map_err(std::io::Error::other))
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

fn draw(path: &Path, panel: &Panel) -> Result<(), String> {
    let root = BitMapBackend::new(path, (900, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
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
    let ylabel = if panel.log_y {
        format!("log10 {}", panel.ylabel)
    } else {
        panel.ylabel.clone()
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(&panel.title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(panel.xlabel.as_str())
        .y_desc(ylabel.as_str())
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| e.to_string())?;
    let n = panel
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| s.colour.unwrap_or(i) + 1)
        .max()
        .unwrap_or(1);
    for (i, s) in panel.series.iter().enumerate() {
        let c = colour(s.colour.unwrap_or(i), n);
        let y = ys(s);
        let pts: Vec<(f64, f64)> =
            s.x.iter()
                .zip(&y)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(&a, &b)| (a, b))
                .collect();
        let style = c.stroke_width(2);
        let anno = if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts.clone(), 8, 5, style))
                .map_err(|e| e.to_string())?
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), style))
                .map_err(|e| e.to_string())?
        };
        if !s.name.is_empty() {
            anno.label(s.name.as_str()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
            });
        }
        if s.points {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(|e| e.to_string())?;
        }
        if let (Some(e), false) = (&s.err, panel.log_y) {
            let bars: Vec<_> =
                s.x.iter()
                    .zip(&y)
                    .zip(e)
                    .filter(|((a, b), c)| a.is_finite() && b.is_finite() && c.is_finite())
                    .map(|((&a, &b), &ee)| PathElement::new(vec![(a, b - ee), (a, b + ee)], c))
                    .collect();
            chart.draw_series(bars).map_err(|e| e.to_string())?;
        }
    }
    if panel.series.iter().any(|s| !s.name.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}
