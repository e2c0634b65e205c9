//! Generic line figures (SVG, `plotters`): one or more panels stacked
//! vertically, each a set of labelled series drawn as lines, dashed lines
//! or markers, optionally on log-log axes. Used by `lcrpim reproduce` for
//! the paper's figures (several cases overlaid, reference curves dashed)
//! and for the convergence plots.

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid line with a small circle at each point.
    Line,
    /// A dashed line (references, analytical curves).
    Dashed,
    /// Markers only (crosses).
    Markers,
    /// A dashed line in the colour of solid series `k` (a reference that
    /// belongs to that case).
    DashedLike(usize),
    /// A dotted line in the colour of solid series `k` (a formula that
    /// belongs to that case).
    DottedLike(usize),
}

/// One labelled curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// `(x, y)` points, drawn in the order given.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: Style,
}

/// One panel of a figure.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Caption above the panel.
    pub caption: String,
    /// Abscissa label.
    pub x_label: String,
    /// Ordinate label.
    pub y_label: String,
    /// Log-log axes (points with a non-positive coordinate are left out).
    pub log: bool,
    /// The curves.
    pub series: Vec<Series>,
}

/// A linear panel whose data vary by less than this, relative to their
/// size, is drawn over +-10 % of its value.
const FLAT_RTOL: f64 = 1e-6;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The colour of series `k` (a fixed palette; references are black or
/// grey: see [`Style::Dashed`]).
fn color(k: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(23, 190, 207),
    ];
    PALETTE[k % PALETTE.len()]
}

/// Tick positions on a linear axis over `[lo, hi]`: multiples of a 1-2-5
/// step, about six of them.
fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 6.0;
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * decade)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * decade);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Tick positions on a log axis (in `log10` units) over `[lo, hi]`: the
/// 1-2-5 values of every decade (1, 2, 5, 10, 20, ...), or only the
/// decades when more than six of them are shown; a linear 1-2-5 step in
/// `log10` when the range holds fewer than two of them.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let mantissas: &[f64] = if hi - lo > 6.0 {
        &[1.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    let ticks: Vec<f64> = (lo.floor() as i64..=hi.ceil() as i64)
        .flat_map(|d| mantissas.iter().map(move |m| d as f64 + m.log10()))
        .filter(|t| (lo..=hi).contains(t))
        .collect();
    if ticks.len() >= 2 {
        ticks
    } else {
        linear_ticks(lo, hi)
    }
}

/// The x range of a linear panel: where some series is nonzero (more
/// than a thousandth of the largest `|y|`), with a margin, when that is
/// less than 70 % of the data's range (a contact zone on a long
/// interface); the data's range otherwise.
fn x_of_interest(series: &[(&Series, Vec<(f64, f64)>)], x0: f64, x1: f64) -> (f64, f64) {
    let ymax = series
        .iter()
        .flat_map(|(_, p)| p.iter().map(|q| q.1.abs()))
        .fold(0.0, f64::max);
    let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, pts) in series {
        for &(x, y) in pts {
            if y.abs() > 1e-3 * ymax {
                a = a.min(x);
                b = b.max(x);
            }
        }
    }
    if a.partial_cmp(&b) != Some(std::cmp::Ordering::Less) || b - a >= 0.7 * (x1 - x0) {
        return (x0, x1);
    }
    let margin = 0.15 * (b - a);
    ((a - margin).max(x0), (b + margin).min(x1))
}

/// The y range of a linear panel over its x range: the data's, unless a
/// single point of a series rises above four times what every series
/// reaches without its one largest point (an edge singularity at one pair,
/// as at a flat punch's corner); then the top is clipped at twice that and
/// the true top returned as the third value. A concentration over several
/// pairs (a block's edge) is not clipped.
fn y_of_interest(series: &[(&Series, Vec<(f64, f64)>)], xr: (f64, f64)) -> (f64, f64, Option<f64>) {
    let (mut y0, mut y1, mut robust) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    for (_, pts) in series {
        let mut mags: Vec<f64> = Vec::new();
        for p in pts.iter().filter(|p| (xr.0..=xr.1).contains(&p.0)) {
            y0 = y0.min(p.1);
            y1 = y1.max(p.1);
            mags.push(p.1.abs());
        }
        mags.sort_by(f64::total_cmp);
        if let Some(&second) = mags.iter().rev().nth(1) {
            robust = robust.max(second);
        }
    }
    // Magnitudes: a curve of either sign is judged by its size.
    if robust > 0.0 && y1 > 4.0 * robust && y1 >= -y0 {
        return (y0, 2.0 * robust, Some(y1));
    }
    (y0, y1, None)
}

/// A linear axis over `range` whose ticks are `ticks` (plotters chooses
/// its own otherwise, which on a log axis are not 1-2-5 values).
struct Ticked {
    range: (f64, f64),
    ticks: Vec<f64>,
}

impl Ticked {
    fn new(range: (f64, f64), ticks: Vec<f64>) -> Self {
        Self { range, ticks }
    }
}

impl Ranged for Ticked {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = (v - self.range.0) / (self.range.1 - self.range.0);
        let px = f64::from(limit.0) + t * f64::from(limit.1 - limit.0);
        px.round().clamp(-1e9, 1e9) as i32
    }

    fn key_points<H: KeyPointHint>(&self, _hint: H) -> Vec<f64> {
        self.ticks.clone()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.0..self.range.1
    }
}

impl ValueFormatter<f64> for Ticked {
    fn format(v: &f64) -> String {
        tick(*v, false)
    }
}

fn tick(v: f64, log: bool) -> String {
    let v = if log {
        // Three significant digits of the value the log tick stands for.
        let v = 10f64.powf(v);
        let k = 2 - v.log10().floor() as i32;
        let s = 10f64.powi(k);
        (v * s).round() / s
    } else {
        v
    };
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.1e}")
    }
}

/// The figure as an SVG document: `title` on top, the panels below it,
/// `width` pixels wide and 380 per panel high.
pub fn figure_svg(title: &str, panels: &[Panel], width: u32) -> Result<String, String> {
    let mut buf = String::new();
    {
        let height = 40 + 380 * panels.len().max(1) as u32;
        let root = SVGBackend::with_string(&mut buf, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(title, ("sans-serif", 20)).map_err(err)?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (panel, area) in panels.iter().zip(&areas) {
            draw_panel(panel, area)?;
        }
        root.present().map_err(err)?;
    }
    Ok(buf)
}

/// The data range of a panel's (mapped) series, `(x0, x1, y0, y1)`,
/// narrowed on a linear panel to what is of interest ([`x_of_interest`],
/// [`y_of_interest`]), and its caption (saying when the top is clipped).
fn frame(panel: &Panel, series: &[(&Series, Vec<(f64, f64)>)]) -> ((f64, f64, f64, f64), String) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (_, pts) in series {
        for &(x, y) in pts {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) {
        let c = if x0.is_finite() { x0 } else { 0.0 };
        (x0, x1) = (c - 1.0, c + 1.0);
    }
    if y0.partial_cmp(&y1) != Some(std::cmp::Ordering::Less) {
        let c = if y0.is_finite() { y0 } else { 0.0 };
        let d = if c == 0.0 { 1.0 } else { 0.1 * c.abs() };
        (y0, y1) = (c - d, c + d);
    }
    let mut caption = panel.caption.clone();
    if !panel.log {
        (x0, x1) = x_of_interest(series, x0, x1);
        let (a, b, clipped) = y_of_interest(series, (x0, x1));
        if a < b {
            (y0, y1) = (a, b);
        }
        // Series that agree to round-off (a uniform pressure reproduced to
        // 1e-13) are drawn as the constant they are, not magnified until
        // every tick reads the same number.
        let size = y0.abs().max(y1.abs());
        if y1 - y0 <= FLAT_RTOL * size {
            let c = 0.5 * (y0 + y1);
            (y0, y1) = (c - 0.1 * c.abs(), c + 0.1 * c.abs());
        }
        if let Some(top) = clipped {
            caption = format!(
                "{caption} (clipped above {}; the edge pairs reach up to {})",
                tick(y1, false),
                tick(top, false)
            );
        }
    }
    ((x0, x1, y0, y1), caption)
}

fn draw_panel(
    panel: &Panel,
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
) -> Result<(), String> {
    let map = |(x, y): (f64, f64)| -> Option<(f64, f64)> {
        if !x.is_finite() || !y.is_finite() {
            return None;
        }
        if panel.log {
            (x > 0.0 && y > 0.0).then(|| (x.log10(), y.log10()))
        } else {
            Some((x, y))
        }
    };
    let mut series: Vec<(&Series, Vec<(f64, f64)>)> = Vec::new();
    for s in &panel.series {
        let pts: Vec<(f64, f64)> = s.points.iter().filter_map(|&p| map(p)).collect();
        // Nothing to draw, or a curve drawn already under the same label
        // (a formula repeated per grid): no legend entry of its own.
        let repeated = series.iter().any(|(o, q)| o.label == s.label && *q == pts);
        if !pts.is_empty() && !repeated {
            series.push((s, pts));
        }
    }
    let ((x0, x1, y0, y1), caption) = frame(panel, &series);
    let (xp, yp) = (0.03 * (x1 - x0), 0.08 * (y1 - y0));
    // Room for the legend above the curves.
    let legend = (0.06 * series.len() as f64).min(0.5);
    let ytop = y1 + yp + (y1 - y0 + 2.0 * yp) * legend / (1.0 - legend);
    let (xr, yr) = ((x0 - xp, x1 + xp), (y0 - yp, ytop));
    let ticks = |lo: f64, hi: f64| {
        if panel.log {
            log_ticks(lo, hi)
        } else {
            linear_ticks(lo, hi)
        }
    };
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .caption(&caption, ("sans-serif", 15))
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(
            Ticked::new(xr, ticks(xr.0, xr.1)),
            Ticked::new(yr, ticks(yr.0, y1 + yp)),
        )
        .map_err(err)?;
    let log = panel.log;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&|v| tick(*v, log))
        .y_label_formatter(&|v| tick(*v, log))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    let mut solid = 0;
    let mut dashed = 0;
    for (s, pts) in series {
        match s.style {
            Style::Line | Style::Markers => {
                let c = color(solid);
                solid += 1;
                if s.style == Style::Line {
                    chart
                        .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                        .map_err(err)?;
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 2, c.filled())))
                        .map_err(err)?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                        });
                } else {
                    chart
                        .draw_series(pts.iter().map(|&p| Cross::new(p, 4, c.stroke_width(2))))
                        .map_err(err)?
                        .label(&s.label)
                        .legend(move |(x, y)| Cross::new((x + 10, y), 4, c.stroke_width(2)));
                }
            }
            Style::DashedLike(k) | Style::DottedLike(k) => {
                let c = color(k);
                let (dash, gap, width) = match s.style {
                    Style::DashedLike(_) => (7, 4, 2),
                    _ => (2, 3, 1),
                };
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        pts,
                        dash,
                        gap,
                        c.stroke_width(width),
                    )))
                    .map_err(err)?
                    .label(&s.label)
                    .legend(move |(x, y)| {
                        DashedPathElement::new(
                            vec![(x, y), (x + 20, y)],
                            dash,
                            gap,
                            c.stroke_width(width),
                        )
                    });
            }
            Style::Dashed => {
                let c = if dashed == 0 {
                    RGBColor(0, 0, 0)
                } else {
                    RGBColor(
                        (40 * dashed).min(160) as u8,
                        (40 * dashed).min(160) as u8,
                        (40 * dashed).min(160) as u8,
                    )
                };
                let width = if dashed % 2 == 0 { 2 } else { 1 };
                dashed += 1;
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        pts,
                        6,
                        4,
                        c.stroke_width(width),
                    )))
                    .map_err(err)?
                    .label(&s.label)
                    .legend(move |(x, y)| {
                        DashedPathElement::new(
                            vec![(x, y), (x + 20, y)],
                            4,
                            3,
                            c.stroke_width(width),
                        )
                    });
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spike_at_the_edge_is_clipped_and_said_so() {
        let spiky = Series {
            label: "pairs".into(),
            points: vec![(0.0, 1.0), (0.5, 1.1), (0.9, 1.5), (1.0, 30.0)],
            style: Style::Markers,
        };
        let panel = Panel {
            caption: "punch".into(),
            series: vec![spiky.clone()],
            ..Panel::default()
        };
        let mapped = vec![(&spiky, spiky.points.clone())];
        let ((_, _, _, y1), caption) = frame(&panel, &mapped);
        assert_eq!(y1, 3.0, "twice the second largest");
        assert!(
            caption.contains("clipped above") && caption.contains("30"),
            "{caption}"
        );
        // No spike (the largest under 4 times the second): the whole range.
        let smooth = Series {
            points: vec![(0.0, 1.0), (0.5, 1.1), (0.9, 1.5), (1.0, 5.0)],
            ..spiky
        };
        let mapped = vec![(&smooth, smooth.points.clone())];
        let ((_, _, _, y1), caption) = frame(&panel, &mapped);
        assert_eq!(y1, 5.0);
        assert!(!caption.contains("clipped"), "{caption}");
    }

    #[test]
    fn a_figure_holds_its_labels_and_log_ticks() {
        let panels = [
            Panel {
                caption: "pressure".into(),
                x_label: "x (m)".into(),
                y_label: "p (MPa)".into(),
                log: false,
                series: vec![
                    Series {
                        label: "ours".into(),
                        points: vec![(0.0, 1.0), (1.0, 2.0)],
                        style: Style::Line,
                    },
                    Series {
                        label: "CalculiX".into(),
                        points: vec![(0.0, 1.1), (1.0, 2.1)],
                        style: Style::Dashed,
                    },
                ],
            },
            Panel {
                caption: "error".into(),
                log: true,
                series: vec![Series {
                    label: "err".into(),
                    points: vec![(100.0, 0.1), (1000.0, 0.01), (0.0, 1.0)],
                    style: Style::Markers,
                }],
                ..Panel::default()
            },
        ];
        let svg = figure_svg("t", &panels, 800).unwrap();
        assert!(svg.starts_with("<svg"));
        for s in ["ours", "CalculiX", "pressure", "x (m)", "err"] {
            assert!(svg.contains(s), "{s}");
        }
        // 1-2-5 ticks: decades and their 2 and 5 (not 0.0631 or 1580).
        let values: Vec<String> = log_ticks(-2.3, 0.1)
            .iter()
            .map(|&t| tick(t, true))
            .collect();
        assert_eq!(values, ["0.01", "0.02", "0.05", "0.1", "0.2", "0.5", "1"]);
        let values: Vec<String> = log_ticks(2.9, 4.2).iter().map(|&t| tick(t, true)).collect();
        assert_eq!(values, ["1000", "2000", "5000", "10000"]);
        assert_eq!(linear_ticks(-0.1, 4.1), [0.0, 1.0, 2.0, 3.0, 4.0]);
        let fine: Vec<String> = linear_ticks(0.0, 0.0125)
            .iter()
            .map(|&t| tick(t, false))
            .collect();
        assert_eq!(fine, ["0", "0.005", "0.01"]);
        let fine: Vec<String> = linear_ticks(0.0, 0.012)
            .iter()
            .map(|&t| tick(t, false))
            .collect();
        assert_eq!(
            fine,
            ["0", "0.002", "0.004", "0.006", "0.008", "0.01", "0.012"]
        );
        // The log panel's ticks are values (three digits), not logarithms.
        assert_eq!(tick(3.0, true), "1000");
        assert_eq!(tick(1584.8932_f64.log10(), true), "1580");
        assert_eq!(tick(-2.0, true), "0.01");
        assert_eq!(tick(0.5, false), "0.5");
        assert_eq!(tick(2.5e-5, false), "2.5e-5");
    }

    #[test]
    fn round_off_is_drawn_flat_and_a_repeated_curve_has_one_legend_entry() {
        let flat = |k: usize| Series {
            label: format!("grid {k}"),
            points: (0..5)
                .map(|i| (i as f64, 1.0 + 1e-13 * (i * k) as f64))
                .collect(),
            style: Style::Line,
        };
        let panel = Panel {
            caption: "pressure".into(),
            series: vec![flat(1), flat(2)],
            ..Panel::default()
        };
        let series: Vec<(&Series, Vec<(f64, f64)>)> =
            panel.series.iter().map(|s| (s, s.points.clone())).collect();
        let ((_, _, y0, y1), _) = frame(&panel, &series);
        assert!(
            (y0 - 0.9).abs() < 1e-12 && (y1 - 1.1).abs() < 1e-12,
            "{y0} {y1}"
        );
        let formula = Series {
            label: "Hertz, F = 1".into(),
            points: vec![(0.0, 1.0), (1.0, 0.0)],
            style: Style::DottedLike(1),
        };
        let twice = Panel {
            caption: "p".into(),
            series: vec![flat(1), formula.clone(), flat(2), formula],
            ..Panel::default()
        };
        let svg = figure_svg("t", &[twice], 600).unwrap();
        assert_eq!(svg.matches("Hertz, F = 1").count(), 1, "{svg}");
    }
}
