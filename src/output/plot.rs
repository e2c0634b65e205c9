//! SVG plots of an interface's contact tractions, drawn with `plotters`
//! (SVG backend only, no font crate: text is written as SVG `<text>` and
//! the viewer's fonts draw it, so nothing of the machine's fonts is needed
//! at build or run time).
//!
//! One file per interface: pressure (top panel) and shear (bottom panel)
//! against the global coordinate along which the interface's pairs spread
//! most (x or y, said in the axis label with its direction), one colour per
//! load step, all steps overlaid, the pair states as markers (stick a
//! filled circle, slip a triangle, open or debonded a cross, closed a
//! square, bonded a diamond, supported a hollow circle), and the analytical
//! Hertz pressure as a dashed line when the scene declares one.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::contact::law::PairState;
use crate::contact::record::PairRecord;

/// Axis labels' units: the scene's `[units]` labels, "scene length unit"
/// and "scene stress unit" where it gives none.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotUnits {
    /// Length unit, e.g. `m`.
    pub length: String,
    /// Stress unit, e.g. `MPa`.
    pub stress: String,
}

impl Default for PlotUnits {
    fn default() -> Self {
        Self {
            length: "scene length unit".into(),
            stress: "scene stress unit".into(),
        }
    }
}

/// Hertz's pressure `p0 sqrt(1 - (s - centre)^2 / a^2)` on the plot's
/// abscissa `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzCurve {
    /// Where the contact is centred, on the abscissa.
    pub centre: f64,
    /// Contact half-width `a`.
    pub half_width: f64,
    /// Peak pressure `p0`.
    pub peak: f64,
}

impl HertzCurve {
    /// The pressure at `s`.
    pub fn pressure(&self, s: f64) -> f64 {
        let r = (s - self.centre) / self.half_width;
        if r.abs() < 1.0 {
            self.peak * (1.0 - r * r).sqrt()
        } else {
            0.0
        }
    }
}

/// One load step's pairs of the interface.
#[derive(Debug, Clone, Copy)]
pub struct StepPairs<'a> {
    /// Step number (1-based).
    pub step: usize,
    /// Load factor at its end.
    pub factor: f64,
    /// The pairs.
    pub recs: &'a [PairRecord],
    /// Hertz's curve for this step's load, if the scene declares one.
    pub hertz: Option<HertzCurve>,
}

/// Which global coordinate the plot's abscissa is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Abscissa {
    /// `x`, increasing to the right.
    X,
    /// `y`, increasing upward.
    Y,
}

impl Abscissa {
    /// The coordinate along which `recs` spread most (x on a tie).
    pub fn of(recs: &[PairRecord]) -> Self {
        let span = |k: usize| {
            let lo = recs.iter().map(|r| r.x[k]).fold(f64::INFINITY, f64::min);
            let hi = recs
                .iter()
                .map(|r| r.x[k])
                .fold(f64::NEG_INFINITY, f64::max);
            if hi >= lo {
                hi - lo
            } else {
                0.0
            }
        };
        if span(1) > span(0) {
            Abscissa::Y
        } else {
            Abscissa::X
        }
    }

    /// The coordinate of a point.
    pub fn coordinate(self, x: [f64; 2]) -> f64 {
        match self {
            Abscissa::X => x[0],
            Abscissa::Y => x[1],
        }
    }

    fn label(self, unit: &str) -> String {
        match self {
            Abscissa::X => format!("x, global, increasing to the right ({unit})"),
            Abscissa::Y => format!("y, global, increasing upward ({unit})"),
        }
    }
}

/// The marker drawn for a state (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Marker {
    Disc,
    Triangle,
    Cross,
    Square,
    Diamond,
    Ring,
}

fn marker(s: PairState) -> Marker {
    match s {
        PairState::Stick => Marker::Disc,
        PairState::Slip => Marker::Triangle,
        PairState::Open | PairState::Debonded => Marker::Cross,
        PairState::Closed => Marker::Square,
        PairState::Bonded => Marker::Diamond,
        PairState::Supported => Marker::Ring,
    }
}

const MARKERS: [(Marker, &str); 6] = [
    (Marker::Disc, "stick"),
    (Marker::Triangle, "slip"),
    (Marker::Cross, "open / debonded"),
    (Marker::Square, "closed (no tangential row)"),
    (Marker::Diamond, "bonded"),
    (Marker::Ring, "supported"),
];

/// A panel: its area, caption, y limits and the plotted value.
type Panel<'a, 'b> = (
    &'a DrawingArea<SVGBackend<'b>, Shift>,
    &'static str,
    (f64, f64),
    fn(&PairRecord) -> f64,
);

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Draws `pts` with marker `m`; with a `label`, an empty series whose
/// legend entry shows the marker in black instead.
fn draw_markers<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    pts: &[(f64, f64)],
    m: Marker,
    color: RGBColor,
    label: Option<&str>,
) -> Result<(), String> {
    let r = 4;
    let pts: Vec<(f64, f64)> = if label.is_some() {
        Vec::new()
    } else {
        pts.to_vec()
    };
    let k = BLACK;
    macro_rules! series {
        ($el:expr, $legend:expr) => {{
            let a = chart
                .draw_series(pts.iter().map(|&c| $el(c, color)))
                .map_err(err)?;
            if let Some(l) = label {
                a.label(l)
                    .legend(move |(x, y): (i32, i32)| $legend((x + 10, y), k));
            }
        }};
    }
    match m {
        Marker::Disc => series!(
            |c, col: RGBColor| Circle::new(c, r, col.filled()),
            |c, col: RGBColor| Circle::new(c, r, col.filled())
        ),
        Marker::Ring => series!(
            |c, col: RGBColor| Circle::new(c, r, col.stroke_width(1)),
            |c, col: RGBColor| Circle::new(c, r, col.stroke_width(1))
        ),
        Marker::Triangle => series!(
            |c, col: RGBColor| TriangleMarker::new(c, r + 1, col.filled()),
            |c, col: RGBColor| TriangleMarker::new(c, r + 1, col.filled())
        ),
        Marker::Cross => series!(
            |c, col: RGBColor| Cross::new(c, r, col.stroke_width(1)),
            |c, col: RGBColor| Cross::new(c, r, col.stroke_width(1))
        ),
        Marker::Square => series!(
            |c, col: RGBColor| EmptyElement::at(c)
                + Rectangle::new([(-r, -r), (r, r)], col.filled()),
            |c, col: RGBColor| EmptyElement::at(c)
                + Rectangle::new([(-r, -r), (r, r)], col.filled())
        ),
        Marker::Diamond => series!(
            |c, col: RGBColor| EmptyElement::at(c)
                + Polygon::new(
                    vec![(0, -r - 1), (r + 1, 0), (0, r + 1), (-r - 1, 0)],
                    col.filled()
                ),
            |c, col: RGBColor| EmptyElement::at(c)
                + Polygon::new(
                    vec![(0, -r - 1), (r + 1, 0), (0, r + 1), (-r - 1, 0)],
                    col.filled()
                )
        ),
    }
    Ok(())
}

/// A tick label on an axis of length `span`: 0 for round-off of the tick
/// placement (below 1e-9 of the span), fixed notation for moderate
/// magnitudes, exponent notation otherwise.
fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    if a <= 1e-9 * span.abs() {
        return "0".into();
    }
    if (1e-3..1e4).contains(&a) {
        let t = format!("{v:.4}");
        let t = t.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" {
            "0".into()
        } else {
            t.into()
        }
    } else {
        format!("{v:.2e}")
    }
}

/// Colour of step `k` of `n` (0-based): one hue per step.
fn step_color(k: usize, n: usize) -> RGBColor {
    // Okabe and Ito's colour-blind-safe colours (yellow left out: too pale
    // on white), then again.
    const COLORS: [RGBColor; 7] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
    ];
    if n <= 1 {
        return COLORS[0];
    }
    COLORS[k % COLORS.len()]
}

/// Lower and upper plot limits holding `vals` and 0, padded by 8 %, with
/// room at the top for a legend of `entries` lines (about 15 px each on a
/// panel about 290 px high), so that the legend does not hide the data.
fn limits(vals: impl Iterator<Item = f64>, entries: usize) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.08 * span
    } else {
        hi.abs().max(1.0)
    };
    let (lo, hi) = (lo - pad, hi + pad);
    let legend = ((15 * entries + 15) as f64 / 290.0).min(0.6);
    (lo, lo + (hi - lo) / (1.0 - legend))
}

/// The y ranges of the pressure and the shear panel, each with room for its
/// legend: a line per step, per Hertz curve (pressure), and `extra` lines
/// (the states' legend: `(on pressure, on shear)`).
fn panel_limits(
    all: &[&PairRecord],
    steps: &[StepPairs<'_>],
    extra: (usize, usize),
) -> ((f64, f64), (f64, f64)) {
    let hertz_steps = steps.iter().filter(|s| s.hertz.is_some()).count();
    let p_lim = limits(
        all.iter()
            .map(|r| r.pressure)
            .chain(steps.iter().filter_map(|s| s.hertz.map(|h| h.peak))),
        steps.len() + hertz_steps + extra.0,
    );
    let s_lim = limits(all.iter().map(|r| r.shear), steps.len() + extra.1);
    (p_lim, s_lim)
}

/// The plot of one interface over the steps; `steps` must share the
/// interface (the same pairs).
pub fn interface_svg(
    interface: &str,
    steps: &[StepPairs<'_>],
    units: &PlotUnits,
) -> std::io::Result<String> {
    let mut buf = String::new();
    draw(&mut buf, interface, steps, units).map_err(std::io::Error::other)?;
    Ok(buf)
}

/// The abscissa's range (the pairs' range with a margin; Hertz's whole
/// zone when there are no pairs) and the pairs' own range, over which
/// Hertz's curve is drawn (a symmetric half model shows its half).
fn x_range(
    all: &[&PairRecord],
    steps: &[StepPairs<'_>],
    axis: &Abscissa,
) -> (std::ops::Range<f64>, (f64, f64)) {
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in all {
        let s = axis.coordinate(r.x);
        x0 = x0.min(s);
        x1 = x1.max(s);
    }
    let data_range = (x0, x1);
    if all.is_empty() {
        for h in steps.iter().filter_map(|s| s.hertz) {
            x0 = x0.min(h.centre - h.half_width);
            x1 = x1.max(h.centre + h.half_width);
        }
    }
    if x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        let c = if x0.is_finite() { x0 } else { 0.0 };
        (x0, x1) = (c - 1.0, c + 1.0);
    }
    let xpad = 0.03 * (x1 - x0);
    ((x0 - xpad)..(x1 + xpad), data_range)
}

/// The plot's title: the interface and its step or steps.
fn title(interface: &str, steps: &[StepPairs<'_>]) -> String {
    match steps {
        [] => format!("interface '{interface}': no steps"),
        [s] => format!(
            "interface '{interface}', step {} (load factor {})",
            s.step, s.factor
        ),
        [a, .., b] => format!(
            "interface '{interface}', steps {} to {} overlaid",
            a.step, b.step
        ),
    }
}

fn draw(
    buf: &mut String,
    interface: &str,
    steps: &[StepPairs<'_>],
    units: &PlotUnits,
) -> Result<(), String> {
    let all: Vec<&PairRecord> = steps.iter().flat_map(|s| s.recs).collect();
    let owned: Vec<PairRecord> = all.iter().map(|r| (*r).clone()).collect();
    let axis = Abscissa::of(&owned);
    let (xr, data_range) = x_range(&all, steps, &axis);
    let title = title(interface, steps);
    // A frictionless interface carries no shear: no panel of zeros.
    let shear_panel = all.iter().any(|r| r.shear != 0.0);
    let height = if shear_panel { 820 } else { 420 };
    let root = SVGBackend::with_string(buf, (900, height)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(&title, ("sans-serif", 20)).map_err(err)?;
    let (top, bottom) = root.split_vertically(400);
    // The states' legend lists the states that occur.
    let markers: Vec<(Marker, &str)> = MARKERS
        .into_iter()
        .filter(|(m, _)| all.iter().any(|r| marker(r.state) == *m))
        .collect();
    let hertz_pts = |h: HertzCurve| -> Vec<(f64, f64)> {
        let (mut a, mut b) = (h.centre - h.half_width, h.centre + h.half_width);
        if !all.is_empty() {
            a = a.max(data_range.0);
            b = b.min(data_range.1);
        }
        if b.partial_cmp(&a) != Some(std::cmp::Ordering::Greater) {
            return Vec::new();
        }
        (0..=200)
            .map(|k| {
                let s = a + (b - a) * k as f64 / 200.0;
                (s, h.pressure(s))
            })
            .collect()
    };
    // The legend of the states goes on the last panel.
    let (p_lim, s_lim) = if shear_panel {
        panel_limits(&all, steps, (0, markers.len()))
    } else {
        panel_limits(&all, steps, (markers.len(), 0))
    };
    let mut panels: Vec<Panel<'_, '_>> = vec![
        (&top, "pressure, positive in compression", p_lim, |r| {
            r.pressure
        }),
        (
            &bottom,
            "shear on body 2 along s = (-n_y, n_x)",
            s_lim,
            |r| r.shear,
        ),
    ];
    if !shear_panel {
        panels.pop();
    }
    let last = panels.len() - 1;
    for (k, (area, what, (y0, y1), value)) in panels.into_iter().enumerate() {
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .caption(what, ("sans-serif", 15))
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(xr.clone(), y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(axis.label(&units.length))
            .y_desc(format!(
                "{} ({})",
                if k == 0 { "pressure" } else { "shear" },
                units.stress
            ))
            .x_label_formatter(&|v| tick(*v, xr.end - xr.start))
            .y_label_formatter(&|v| tick(*v, y1 - y0))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        let n = steps.len();
        for (i, st) in steps.iter().enumerate() {
            let color = step_color(i, n);
            let mut pts: Vec<(f64, f64, PairState)> = st
                .recs
                .iter()
                .map(|r| (axis.coordinate(r.x), value(r), r.state))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let line: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.1)).collect();
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(2)))
                .map_err(err)?
                .label(format!("step {} (load factor {})", st.step, st.factor))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            for (m, _) in MARKERS {
                let at: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|p| marker(p.2) == m)
                    .map(|p| (p.0, p.1))
                    .collect();
                draw_markers(&mut chart, &at, m, color, None)?;
            }
            if k == 0 {
                if let Some(h) = st.hertz {
                    let dashed = DashedLineSeries::new(hertz_pts(h), 6, 4, BLACK.stroke_width(1));
                    chart
                        .draw_series(dashed)
                        .map_err(err)?
                        .label(format!(
                            "Hertz, step {}: a = {:.4}, p0 = {:.4}",
                            st.step, h.half_width, h.peak
                        ))
                        .legend(|(x, y)| {
                            DashedPathElement::new(
                                vec![(x, y), (x + 20, y)],
                                4,
                                3,
                                BLACK.stroke_width(1),
                            )
                        });
                }
            }
        }
        if k == last {
            // The state markers' legend, on the last panel.
            for &(m, name) in &markers {
                draw_markers(&mut chart, &[], m, BLACK, Some(name))?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(pair: usize, x: f64, pressure: f64, state: PairState) -> PairRecord {
        PairRecord {
            pair,
            x: [x, 0.0],
            normal: [0.0, 1.0],
            pressure,
            shear: 0.1 * pressure,
            gap: 0.0,
            slip: 0.0,
            state,
            length: 0.1,
        }
    }

    #[test]
    fn ticks_read_as_numbers() {
        // (value, label): fixed notation, trailing zeros dropped; tiny and
        // huge values in exponent notation.
        for (v, t) in [
            (0.0, "0"),
            (-0.0, "0"),
            (0.25, "0.25"),
            (-2.5, "-2.5"),
            (1234.5, "1234.5"),
            (2.5e-5, "2.50e-5"),
            (3.0e6, "3.00e6"),
        ] {
            assert_eq!(tick(v, 1e-6), t);
            assert_eq!(tick(v, 1e-6).parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn round_off_of_the_tick_placement_reads_zero() {
        assert_eq!(tick(-2.78e-17, 0.7), "0");
        assert_eq!(tick(2.5e-5, 1e-4), "2.50e-5");
    }

    #[test]
    fn hertz_curve_is_elliptic_inside_and_zero_outside() {
        let h = HertzCurve {
            centre: 1.0,
            half_width: 0.5,
            peak: 2.0,
        };
        assert_eq!(h.pressure(1.0), 2.0);
        assert!((h.pressure(1.3) - 2.0 * (1.0f64 - 0.36).sqrt()).abs() < 1e-15);
        assert_eq!(h.pressure(1.6), 0.0);
        assert_eq!(h.pressure(0.4), 0.0);
    }

    #[test]
    fn abscissa_follows_the_larger_spread() {
        let mut a = rec(0, 0.0, 1.0, PairState::Stick);
        let mut b = rec(1, 0.1, 1.0, PairState::Stick);
        assert_eq!(Abscissa::of(&[a.clone(), b.clone()]), Abscissa::X);
        a.x = [0.0, 0.0];
        b.x = [0.1, 2.0];
        assert_eq!(Abscissa::of(&[a, b]), Abscissa::Y);
    }

    #[test]
    fn plot_names_interface_steps_axes_and_states() {
        let s1 = [
            rec(0, 0.0, 1.0, PairState::Stick),
            rec(1, 0.5, 0.5, PairState::Slip),
            rec(2, 1.0, 0.0, PairState::Open),
        ];
        let s2 = [
            rec(0, 0.0, 2.0, PairState::Stick),
            rec(1, 0.5, 1.0, PairState::Stick),
            rec(2, 1.0, 0.2, PairState::Slip),
        ];
        let h = HertzCurve {
            centre: 0.0,
            half_width: 0.9,
            peak: 2.1,
        };
        let steps = [
            StepPairs {
                step: 1,
                factor: 0.5,
                recs: &s1,
                hertz: None,
            },
            StepPairs {
                step: 2,
                factor: 1.0,
                recs: &s2,
                hertz: Some(h),
            },
        ];
        let units = PlotUnits {
            length: "mm".into(),
            stress: "MPa".into(),
        };
        let svg = interface_svg("base", &steps, &units).unwrap();
        // The text elements' contents, one per line in plotters' output.
        let texts: Vec<&str> = svg
            .lines()
            .map(str::trim)
            .filter(|l| !l.starts_with('<'))
            .collect();
        for text in [
            "interface &apos;base&apos;, steps 1 to 2 overlaid",
            "x, global, increasing to the right (mm)",
            "pressure (MPa)",
            "shear (MPa)",
            "step 1 (load factor 0.5)",
            "step 2 (load factor 1)",
            "Hertz, step 2: a = 0.9000, p0 = 2.1000",
            "stick",
            "slip",
            "open / debonded",
        ] {
            assert!(texts.contains(&text), "missing {text:?} in {texts:?}");
        }
        // Markers of the three states drawn: stick discs, slip triangles
        // and open crosses are all present (more than the legend's one).
        assert!(svg.matches("<circle").count() > 1);
        assert!(svg.matches("<polygon").count() > 1);
        assert!(svg.starts_with("<svg"));
        assert!(svg.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn an_interface_without_pairs_still_plots() {
        let steps = [StepPairs {
            step: 1,
            factor: 1.0,
            recs: &[],
            hertz: None,
        }];
        let svg = interface_svg("empty", &steps, &PlotUnits::default()).unwrap();
        assert!(svg.contains("scene length unit"));
    }
}
