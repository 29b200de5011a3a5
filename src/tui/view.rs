//! Drawing: `impl Widget for &App`. Each panel computes only the observables it shows, and only
//! when it is on screen.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style, Stylize};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{
    Axis, Block, Cell, Chart, Clear, Dataset, GraphType, Paragraph, Row, Table, Widget, Wrap,
};

use super::app::{App, Field, PromptKind, View};
use super::heatmap::{FieldData, HeatMap, extent, fit_zoom};
use super::theme::ColorMode;
use crate::scenario::CycleState;

/// A histogram series: name, points, colour index.
type Series<'a> = (&'a str, Vec<(f64, f64)>, usize);
/// How a distance curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Look {
    /// A line (simulated d_st).
    Line,
    /// Dots joined by a line (simulated d_m).
    Dots,
    /// Points only (the Preisach prediction).
    Blocks,
}

/// A distance curve: name, points, colour index, look.
type Curve = (String, Vec<(f64, f64)>, usize, Look);

/// Below this size only a notice is drawn.
pub const MIN_SIZE: (u16, u16) = (80, 24);

/// The values of a lattice field for the current state.
pub fn field_data(app: &App, field: Field) -> FieldData {
    let s = &app.session;
    let lat = s.lattice();
    let n = lat.size();
    let n2 = n * n;
    let v: Vec<f64> = match field {
        Field::Branch => lat.configuration().iter().map(|&l| l as f64).collect(),
        Field::Delta => {
            let r = s.reference();
            lat.configuration()
                .iter()
                .zip(r)
                .map(|(a, b)| (a - b) as f64)
                .collect()
        }
        Field::Stress => (0..n2).map(|i| lat.stress(i)).collect(),
        Field::XPlus => (0..n2).map(|i| lat.x_plus(i)).collect(),
        Field::XMinus => (0..n2).map(|i| lat.x_minus(i)).collect(),
        Field::Footprint => s.footprint().iter().map(|&c| c as f64).collect(),
        Field::Slips => s.slips_per_cell().iter().map(|&c| c as f64).collect(),
        Field::WhatIf => super::graph_panel::what_if_field(app),
    };
    FieldData::new(n, v, field.signed())
}

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let area = area.intersection(buf.area);
        if area.width == 0 || area.height == 0 {
            return;
        }
        if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
            too_small(area, buf);
            return;
        }
        // The caption box grows with its text (word wrap needs a little slack), up to 8 lines.
        let caption_h = match self.caption() {
            Some(c) => {
                let w = area.width.saturating_sub(2).max(1) as usize;
                (c.text.chars().count() * 11 / 10 / w + 3).min(8) as u16
            }
            None => 0,
        };
        let [main, cap, status, message, hints] = Layout::vertical([
            Constraint::Min(10),
            Constraint::Length(caption_h),
            Constraint::Length(1),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(area);
        let n = self.session.lattice().size();
        let mono = self.theme.mode == ColorMode::Mono;
        let left_w = {
            let (w, _) = extent(n, 2, mono);
            (w + 2).min(main.width as usize * 45 / 100).max(30) as u16
        };
        let [left, right] =
            Layout::horizontal([Constraint::Length(left_w), Constraint::Min(20)]).areas(main);
        let [map, inspector] =
            Layout::vertical([Constraint::Min(6), Constraint::Length(9)]).areas(left);
        let [loop_area, lower] =
            Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(right);
        self.draw_map(map, buf);
        self.draw_inspector(inspector, buf);
        self.draw_loop(loop_area, buf);
        match self.view {
            View::Histograms => self.draw_histograms(lower, buf),
            View::Distances => self.draw_distances(lower, buf),
            View::Log => self.draw_log(lower, buf),
            View::Graph => super::graph_panel::draw(self, lower, buf),
        }
        if let Some(c) = self.caption() {
            let title = match &self.tour {
                Some(t) => format!(
                    " tour {}/{}{} ",
                    t.pos,
                    t.scenario.actions.len(),
                    if c.pause && !self.playing {
                        " · paused: space or n continues"
                    } else {
                        ""
                    }
                ),
                None => " caption ".into(),
            };
            Paragraph::new(c.text.as_str())
                .wrap(Wrap { trim: true })
                .style(self.theme.caption())
                .block(Block::bordered().title(title))
                .render(cap, buf);
        }
        self.draw_status(status, buf);
        let mut msg = vec![Span::raw(format!(" {}", self.status))];
        if let Some(k) = self.tour.as_ref().and_then(|t| t.diverged) {
            msg.insert(
                0,
                Span::styled(format!(" tour diverged at step {k}! "), self.theme.warn()),
            );
        }
        Line::from(msg).render(message, buf);
        self.draw_hints(hints, buf);
        if let Some(p) = &self.prompt {
            let what = match p.kind {
                PromptKind::Jump => "jump to cycle",
                PromptKind::Amplitude => "training amplitude ε_T",
                PromptKind::Readout => "read-out: largest ε_R and points",
            };
            let r = Rect::new(
                area.x + 2,
                area.bottom().saturating_sub(6),
                50.min(area.width - 4),
                3,
            );
            Clear.render(r, buf);
            Paragraph::new(format!("{}▏", p.text))
                .block(Block::bordered().title(format!(" {what} (enter / esc) ")))
                .render(r, buf);
        }
        if self.help {
            self.draw_help(area, buf);
        }
    }
}

fn too_small(area: Rect, buf: &mut Buffer) {
    let msg = format!(
        "Terminal too small: {}×{}, need at least {}×{}",
        area.width, area.height, MIN_SIZE.0, MIN_SIZE.1
    );
    let y = area.y + area.height / 2;
    let lines = [msg.as_str(), "enlarge the window, or q to quit"];
    for (k, l) in lines.iter().enumerate() {
        let yy = y + k as u16;
        if yy >= area.bottom() {
            break;
        }
        let w = l.chars().count() as u16;
        let x = area.x + area.width.saturating_sub(w) / 2;
        buf.set_stringn(x, yy, l, area.width as usize, Style::default());
    }
}

impl App {
    fn panel<'a>(&self, title: String, focus: bool) -> Block<'a> {
        let b = Block::bordered().title(title);
        if focus {
            b.border_style(self.theme.focus())
        } else {
            b
        }
    }

    fn draw_map(&self, area: Rect, buf: &mut Buffer) {
        let data = field_data(self, self.field);
        let n = data.n;
        let mono = self.theme.mode == ColorMode::Mono;
        let title = format!(" {} ({n}×{n}) ", self.field.title());
        let block = self.panel(title, true);
        let inner = block.inner(area);
        block.render(area, buf);
        if inner.height < 2 {
            return;
        }
        let [mapr, bar] =
            Layout::vertical([Constraint::Min(1), Constraint::Length(1)]).areas(inner);
        let zoom = if self.zoom == 0 {
            fit_zoom(n, mapr.width as usize, mapr.height as usize, mono)
        } else {
            self.zoom
        };
        // Pan so the cursor stays visible.
        let (cw, ch) = extent(n, zoom, mono);
        let per_col = if zoom >= 1 {
            1.0 / zoom as f64
        } else {
            (-zoom) as f64
        };
        let rows_per_line = if mono { 1.0 } else { 2.0 };
        let vis_x = ((mapr.width as f64) * per_col).floor() as usize;
        let vis_y = ((mapr.height as f64) * per_col * rows_per_line).floor() as usize;
        let pan = |c: usize, vis: usize| {
            if vis >= n || vis == 0 {
                0
            } else {
                c.saturating_sub(vis / 2).min(n - vis)
            }
        };
        let origin = if cw as u16 > mapr.width || ch as u16 > mapr.height {
            (pan(self.cursor.0, vis_x), pan(self.cursor.1, vis_y))
        } else {
            (0, 0)
        };
        let origin = if zoom <= -2 {
            let f = (-zoom) as usize;
            (origin.0 / f * f, origin.1 / f * f)
        } else {
            origin
        };
        let w = (cw as u16).min(mapr.width);
        let h = (ch as u16).min(mapr.height);
        let mr = Rect::new(mapr.x, mapr.y, w, h);
        self.map_area.set((mr, zoom, origin.0, origin.1));
        HeatMap {
            data: &data,
            theme: &self.theme,
            zoom,
            origin,
            cursor: Some(self.cursor),
        }
        .render(mr, buf);
        self.draw_colorbar(&data, zoom, bar, buf);
    }

    fn draw_colorbar(&self, d: &FieldData, zoom: i32, area: Rect, buf: &mut Buffer) {
        let fmt = |v: f64| {
            let v = v + 0.0;
            if v.fract() == 0.0 && v.abs() < 1e6 {
                format!("{v:.0}")
            } else {
                format!("{v:.3}")
            }
        };
        let lo = fmt(d.lo);
        let hi = fmt(d.hi);
        let zoom_s = match zoom {
            z if z >= 1 => format!(" ×{z}"),
            z => format!(" 1/{}", -z),
        };
        let room = (area.width as usize).saturating_sub(lo.len() + hi.len() + zoom_s.len() + 2);
        let mut spans = vec![Span::raw(format!("{lo} "))];
        for k in 0..room {
            let t = if room > 1 {
                k as f64 / (room - 1) as f64
            } else {
                0.0
            };
            let (c, ch) = match self.theme.mode {
                ColorMode::Mono => {
                    let i = ((t * 4.0).round() as usize).min(4);
                    (ratatui::style::Color::Reset, super::theme::SHADES[i])
                }
                _ => (
                    if d.signed {
                        self.theme.div(2.0 * t - 1.0)
                    } else {
                        self.theme.seq(t)
                    },
                    '█',
                ),
            };
            spans.push(Span::styled(ch.to_string(), Style::default().fg(c)));
        }
        spans.push(Span::raw(format!(" {hi}")));
        spans.push(Span::raw(zoom_s).dim());
        Line::from(spans).render(area, buf);
    }

    fn draw_inspector(&self, area: Rect, buf: &mut Buffer) {
        let lat = self.session.lattice();
        let n = lat.size();
        let (x, y) = self.cursor;
        let i = y * n + x;
        let (lo, hi) = self.session.visited()[i];
        let r = self.session.reference()[i];
        let mut lines = vec![
            Line::from(format!(
                "ℓ = {:+}   Δℓ = {:+}   slips {}",
                lat.configuration()[i],
                lat.configuration()[i] - r,
                self.session.slips_per_cell()[i]
            )),
            Line::from(format!("σ = {:+.4}", lat.stress(i))),
            Line::from(format!(
                "σ⁺ = {:.4}   σ⁻ = {:.4}",
                lat.sigma_plus(i),
                lat.sigma_minus(i)
            )),
            Line::from(format!(
                "x⁺ = {:.4}   x⁻ = {:.4}",
                lat.x_plus(i),
                lat.x_minus(i)
            )),
            Line::from(format!("visited ℓ ∈ [{lo:+}, {hi:+}]")),
        ];
        let sc = lat.scale();
        let br: Vec<String> = (lo..=hi)
            .take(6)
            .map(|l| {
                let b = lat.landscape().branch(i, l);
                format!("{l:+}:{:.3}/{:.3}", sc.stress_of(b.sp), sc.stress_of(b.sm))
            })
            .collect();
        lines.push(Line::from(format!("σ⁺/σ⁻ {}", br.join(" "))).dim());
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(self.panel(format!(" cell ({x}, {y}) "), false))
            .render(area, buf);
    }

    fn draw_loop(&self, area: Rect, buf: &mut Buffer) {
        let curve = self.session.curve();
        let cyc = self.session.cycle();
        // The current cycle in colour, the four before it faded; older ones are not drawn.
        let old: Vec<(f64, f64)> = decimate(
            curve
                .iter()
                .filter(|p| p.cycle + 4 >= cyc && p.cycle < cyc)
                .map(|p| (p.strain, p.stress)),
            4000,
        );
        let cur: Vec<(f64, f64)> = decimate(
            curve
                .iter()
                .filter(|p| p.cycle == cyc)
                .map(|p| (p.strain, p.stress)),
            4000,
        );
        let lat = self.session.lattice();
        let here = [(lat.strain(), lat.macro_stress())];
        let all = curve.iter().filter(|p| p.cycle + 4 >= cyc);
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in all {
            x0 = x0.min(p.strain);
            x1 = x1.max(p.strain);
            y0 = y0.min(p.stress);
            y1 = y1.max(p.stress);
        }
        let a = self.session.protocol().amplitude;
        x0 = x0.min(-a);
        x1 = x1.max(a);
        y0 = y0.min(here[0].1).min(-0.01);
        y1 = y1.max(here[0].1).max(0.01);
        let pad = |a: f64, b: f64| ((b - a) * 0.05).max(1e-4);
        let (px, py) = (pad(x0, x1), pad(y0, y1));
        let cur_style = Style::default().fg(self.theme.series(0));
        let ds = vec![
            Dataset::default()
                .name("earlier")
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::default().fg(self.theme.faded()))
                .data(&old),
            Dataset::default()
                .name(format!("cycle {cyc}"))
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(cur_style)
                .data(&cur),
            Dataset::default()
                .name("now")
                .marker(Marker::Block)
                .graph_type(GraphType::Scatter)
                .style(
                    Style::default()
                        .fg(self.theme.series(1))
                        .add_modifier(Modifier::BOLD),
                )
                .data(&here),
        ];
        let lbl = |v: f64| Span::raw(format!("{v:+.3}"));
        Chart::new(ds)
            .block(self.panel(" stress–strain loop Σ(ε) ".into(), false))
            .x_axis(
                Axis::default()
                    .title("ε")
                    .bounds([x0 - px, x1 + px])
                    .labels([lbl(x0), lbl(0.0), lbl(x1)]),
            )
            .y_axis(
                Axis::default()
                    .title("Σ")
                    .bounds([y0 - py, y1 + py])
                    .labels([lbl(y0), lbl(y1)]),
            )
            .legend_position(Some(ratatui::widgets::LegendPosition::TopLeft))
            .hidden_legend_constraints((Constraint::Ratio(2, 3), Constraint::Ratio(2, 3)))
            .render(area, buf);
    }

    fn draw_histograms(&self, area: Rect, buf: &mut Buffer) {
        let lat = self.session.lattice();
        let n2 = lat.cells();
        let p = lat.params();
        let [l, r] = Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)])
            .areas(area);
        let sp: Vec<f64> = (0..n2).map(|i| lat.sigma_plus(i)).collect();
        let sm: Vec<f64> = (0..n2).map(|i| lat.sigma_minus(i)).collect();
        let top = p.lambda * 3.0;
        let bins = 24;
        let hp = histogram(&sp, 0.0, top, bins);
        let hm = histogram(&sm, 0.0, top, bins);
        let (k, lam) = (p.kappa, p.lambda);
        let prior: Vec<(f64, f64)> = (0..=60)
            .map(|j| {
                let s = top * j as f64 / 60.0;
                let u = s / lam;
                (s, k / lam * u.powf(k - 1.0) * (-u.powf(k)).exp())
            })
            .collect();
        let ymax = hp
            .iter()
            .chain(&hm)
            .chain(&prior)
            .map(|p| p.1)
            .fold(1e-9, f64::max);
        self.hist_chart(
            " σ⁺ σ⁻ and the Weibull prior ",
            vec![("σ⁺", hp, 0), ("σ⁻", hm, 1), ("prior", prior, 2)],
            (0.0, top),
            ymax,
            None,
            l,
            buf,
        );
        let xp: Vec<f64> = (0..n2).map(|i| lat.x_plus(i)).collect();
        let xm: Vec<f64> = (0..n2).map(|i| lat.x_minus(i)).collect();
        let xtop = xp
            .iter()
            .chain(&xm)
            .fold(top, |a, &b| a.max(b))
            .min(top * 2.0);
        let hxp = histogram(&xp, 0.0, xtop, bins);
        let hxm = histogram(&xm, 0.0, xtop, bins);
        let ymax = hxp.iter().chain(&hxm).map(|p| p.1).fold(1e-9, f64::max);
        let mark = 2.0 * self.session.protocol().amplitude;
        self.hist_chart(
            " x⁺ x⁻, marker at 2ε_T ",
            vec![("x⁺", hxp, 0), ("x⁻", hxm, 1)],
            (0.0, xtop),
            ymax,
            Some(mark),
            r,
            buf,
        );
    }

    #[allow(clippy::too_many_arguments)]
    fn hist_chart(
        &self,
        title: &str,
        series: Vec<Series>,
        xr: (f64, f64),
        ymax: f64,
        mark: Option<f64>,
        area: Rect,
        buf: &mut Buffer,
    ) {
        let markline: Vec<(f64, f64)> = mark
            .map(|m| (0..=20).map(|j| (m, ymax * j as f64 / 20.0)).collect())
            .unwrap_or_default();
        let mut ds: Vec<Dataset> = series
            .iter()
            .map(|(name, d, k)| {
                Dataset::default()
                    .name(*name)
                    .marker(if *k == 2 {
                        Marker::Dot
                    } else {
                        Marker::Braille
                    })
                    .graph_type(GraphType::Line)
                    .style(Style::default().fg(self.theme.series(*k)))
                    .data(d)
            })
            .collect();
        if mark.is_some() {
            ds.push(
                Dataset::default()
                    .name("2ε_T")
                    .marker(Marker::Braille)
                    .graph_type(GraphType::Line)
                    .style(Style::default().fg(self.theme.series(3)))
                    .data(&markline),
            );
        }
        let lbl = |v: f64| Span::raw(format!("{v:.2}"));
        Chart::new(ds)
            .block(self.panel(title.into(), false))
            .x_axis(
                Axis::default()
                    .bounds([xr.0, xr.1])
                    .labels([lbl(xr.0), lbl(xr.1)]),
            )
            .y_axis(Axis::default().bounds([0.0, ymax * 1.05]))
            .legend_position(Some(ratatui::widgets::LegendPosition::TopRight))
            .hidden_legend_constraints((Constraint::Ratio(2, 3), Constraint::Ratio(2, 3)))
            .render(area, buf);
    }

    fn draw_distances(&self, area: Rect, buf: &mut Buffer) {
        let ros = self.session.readouts();
        let shown: Vec<_> = ros.iter().enumerate().rev().take(3).collect();
        let mut data: Vec<Curve> = Vec::new();
        let mut xmax = self.session.protocol().readout_max;
        let mut ymax = 0.05f64;
        for (k, r) in shown.iter().rev() {
            let tag = format!(
                "#{} {}{}",
                k + 1,
                if r.antipode { "T′" } else { "T" },
                if r.phase > 0 { "+" } else { "−" }
            );
            let dst: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.1)).collect();
            let dm: Vec<(f64, f64)> = r.points.iter().map(|p| (p.0, p.2)).collect();
            for p in &r.points {
                xmax = xmax.max(p.0);
                ymax = ymax.max(p.1).max(p.2);
            }
            data.push((format!("d_st {tag}"), dst, *k, Look::Line));
            data.push((format!("d_m {tag}"), dm, *k, Look::Dots));
            if self.preisach {
                for p in &r.preisach {
                    xmax = xmax.max(p.0);
                    ymax = ymax.max(p.1);
                }
                let rms = r
                    .preisach_rms()
                    .map(|e| format!(" rms {e:.3}"))
                    .unwrap_or_default();
                data.push((
                    format!("Preisach {tag}{rms}"),
                    r.preisach.clone(),
                    *k,
                    Look::Blocks,
                ));
            }
        }
        let a = self.session.protocol().amplitude;
        let mark: Vec<(f64, f64)> = (0..=20).map(|j| (a, ymax * j as f64 / 20.0)).collect();
        let mut ds: Vec<Dataset> = data
            .iter()
            .map(|(name, d, k, look)| {
                Dataset::default()
                    .name(name.clone())
                    .marker(match look {
                        Look::Line => Marker::Braille,
                        Look::Dots => Marker::Dot,
                        Look::Blocks => Marker::HalfBlock,
                    })
                    .graph_type(if *look == Look::Blocks {
                        GraphType::Scatter
                    } else {
                        GraphType::Line
                    })
                    .style(Style::default().fg(self.theme.series(*k)))
                    .data(d)
            })
            .collect();
        ds.push(
            Dataset::default()
                .name("ε_T")
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::default().fg(self.theme.faded()))
                .data(&mark),
        );
        let title = if ros.is_empty() {
            " distances d_st, d_m vs ε_R: press r for a read-out ".to_string()
        } else {
            if self.preisach {
                " distances to T: d_st line, d_m dots, Preisach ▄ (o) vs ε_R ".to_string()
            } else {
                " distances to T: d_st (line), d_m (dots) vs ε_R ".to_string()
            }
        };
        let lbl = |v: f64| Span::raw(format!("{v:.3}"));
        Chart::new(ds)
            .block(self.panel(title, false))
            .x_axis(Axis::default().title("ε_R").bounds([0.0, xmax]).labels([
                lbl(0.0),
                lbl(xmax / 2.0),
                lbl(xmax),
            ]))
            .y_axis(
                Axis::default()
                    .bounds([0.0, ymax * 1.05])
                    .labels([lbl(0.0), lbl(ymax)]),
            )
            .legend_position(Some(ratatui::widgets::LegendPosition::TopLeft))
            .hidden_legend_constraints((Constraint::Ratio(2, 3), Constraint::Ratio(2, 3)))
            .render(area, buf);
    }

    fn draw_log(&self, area: Rect, buf: &mut Buffer) {
        let av = self.session.avalanches();
        let rows_fit = area.height.saturating_sub(3) as usize;
        let rows: Vec<Row> = av
            .iter()
            .enumerate()
            .rev()
            .take(rows_fit)
            .map(|(k, a)| {
                let n = self.session.lattice().size();
                Row::new(vec![
                    Cell::from(format!("{}", k + 1)),
                    Cell::from(format!("{}", a.cycle)),
                    Cell::from(format!("{:+.5}", a.strain)),
                    Cell::from(format!("{}", a.size)),
                    Cell::from(format!("({}, {})", a.trigger % n, a.trigger / n)),
                    Cell::from(format!("{:+.5}", a.stress_after - a.stress_before)),
                ])
            })
            .collect();
        Table::new(
            rows,
            [
                Constraint::Length(7),
                Constraint::Length(6),
                Constraint::Length(10),
                Constraint::Length(6),
                Constraint::Length(10),
                Constraint::Length(10),
            ],
        )
        .header(Row::new(vec!["#", "cycle", "ε", "size", "trigger", "ΔΣ"]).bold())
        .block(self.panel(format!(" avalanches ({}) ", av.len()), false))
        .render(area, buf);
    }

    fn draw_status(&self, area: Rect, buf: &mut Buffer) {
        let s = &self.session;
        let lat = s.lattice();
        let p = s.protocol();
        let lc = match s.cycle_state() {
            CycleState::Training(c) => format!("training ({c})"),
            CycleState::Limit {
                transient,
                period,
                class,
            } => format!(
                "LIMIT CYCLE {} period {period} (after {transient})",
                class.name()
            ),
            CycleState::NoLimit(c) => format!("no limit cycle in {c}"),
        };
        let last = s.avalanches().last().map(|a| a.size).unwrap_or(0);
        let mode = if s.busy() {
            format!(
                "RUNNING {}",
                s.current().map(|c| c.label()).unwrap_or_default()
            )
        } else if self.playing {
            "PLAYING".into()
        } else {
            "PAUSED".into()
        };
        let q = ["↗", "↘", "↙", "↖"][s.quarter() as usize % 4];
        let left = format!(
            " {mode} │ ε={:+.4} Σ={:+.4} cycle {} {q} slips {} last {} │ {lc} │ ε_T={:.3}{} R≤{:.3}/{}{} ",
            lat.strain(),
            lat.macro_stress(),
            s.cycle(),
            lat.slips(),
            last,
            p.amplitude,
            if p.phase > 0 { "+" } else { "−" },
            p.readout_max,
            p.readout_points,
            if p.readout_phase > 0 { "+" } else { "−" },
        );
        let left: String = left.chars().take(area.width as usize).collect();
        let style = match self.theme.mode {
            ColorMode::Mono => Style::default().add_modifier(Modifier::REVERSED),
            _ => Style::default()
                .fg(ratatui::style::Color::Black)
                .bg(ratatui::style::Color::Gray),
        };
        Line::from(Span::styled(left, style)).render(area, buf);
    }

    fn draw_hints(&self, area: Rect, buf: &mut Buffer) {
        let mut spans = Vec::new();
        for (k, d) in self.keymap.hints() {
            spans.push(Span::styled(k, self.theme.key()));
            spans.push(Span::raw(format!(" {d}  ")));
        }
        Line::from(spans).render(area, buf);
    }

    fn draw_help(&self, area: Rect, buf: &mut Buffer) {
        let w = area.width.saturating_sub(4).min(120);
        let h = area.height.saturating_sub(2);
        let r = Rect::new(area.x + (area.width - w) / 2, area.y + 1, w, h);
        Clear.render(r, buf);
        let help = self.keymap.help();
        let mut lines: Vec<Line> = Vec::new();
        let mut last = "";
        for (g, keys, desc) in &help {
            if *g != last {
                lines.push(Line::from(Span::styled(
                    g.to_string(),
                    Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
                )));
                last = g;
            }
            lines.push(Line::from(vec![
                Span::styled(format!("  {keys:<16}"), self.theme.key()),
                Span::raw(desc.to_string()),
            ]));
        }
        let notes = [
            "Mouse: click a cell to inspect it; with the mouse on, hold Shift to select text.",
            "Rebind keys in the [keys] table of the config (qmep.sample.toml).",
        ];
        // Two columns when the list is taller than the popup.
        let inner_h = h.saturating_sub(2) as usize;
        let block = Block::bordered().title(" keys (? or esc closes) ");
        let inner = block.inner(r);
        block.render(r, buf);
        let [inner, foot] =
            Layout::vertical([Constraint::Min(1), Constraint::Length(2)]).areas(inner);
        Paragraph::new(notes.map(Line::from).to_vec())
            .dim()
            .render(foot, buf);
        let inner_h = inner_h.saturating_sub(2);
        if lines.len() > inner_h && inner.width > 60 {
            let half = lines.len().div_ceil(2);
            let right = lines.split_off(half);
            let [a, b] =
                Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)])
                    .areas(inner);
            Paragraph::new(lines).render(a, buf);
            Paragraph::new(right).render(b, buf);
        } else {
            Paragraph::new(lines).render(inner, buf);
        }
    }
}

/// Normalised histogram (density) as a step line: points at bin edges.
pub fn histogram(v: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<(f64, f64)> {
    let mut c = vec![0usize; bins];
    let w = (hi - lo) / bins as f64;
    for &x in v {
        if x.is_finite() && x >= lo && x < hi {
            c[((x - lo) / w) as usize % bins] += 1;
        }
    }
    let total = v.len().max(1) as f64;
    let mut out = Vec::with_capacity(2 * bins);
    for (k, &n) in c.iter().enumerate() {
        let d = n as f64 / total / w;
        out.push((lo + k as f64 * w, d));
        out.push((lo + (k + 1) as f64 * w, d));
    }
    out
}

/// Keeps at most about `max` points, evenly strided, always including the last.
pub fn decimate(it: impl Iterator<Item = (f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    let v: Vec<(f64, f64)> = it.collect();
    if v.len() <= max {
        return v;
    }
    let stride = v.len().div_ceil(max);
    let mut out: Vec<(f64, f64)> = v.iter().step_by(stride).copied().collect();
    if let Some(l) = v.last() {
        out.push(*l);
    }
    out
}
