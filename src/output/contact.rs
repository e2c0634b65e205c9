//! Contact outputs: the per-interface CSV and an SVG plot of pressure,
//! shear and slip along the interface.
//!
//! The SVG is written by hand: three line charts need no plotting crate,
//! and a new dependency would cost every build on a shared two-core
//! machine.

use std::fmt::Write;

use crate::contact::record::PairRecord;

/// `pair,x,y,pressure,shear,gap,slip,state`.
pub fn pairs_csv(recs: &[PairRecord]) -> String {
    let mut s = String::from("pair,x,y,pressure,shear,gap,slip,state\n");
    for r in recs {
        let _ = writeln!(
            s,
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{}",
            r.pair,
            r.x[0],
            r.x[1],
            r.pressure,
            r.shear,
            r.gap,
            r.slip,
            r.state.as_str()
        );
    }
    s
}

/// Three stacked charts (pressure, shear, slip) against the arc length
/// along the interface from its first pair.
pub fn pairs_svg(title: &str, recs: &[PairRecord]) -> String {
    let (w, ph, m) = (640.0, 200.0, 60.0);
    let h = 3.0 * ph + 40.0;
    let mut pos = Vec::with_capacity(recs.len());
    let mut acc = 0.0;
    for (i, r) in recs.iter().enumerate() {
        if i > 0 {
            let p = recs[i - 1].x;
            acc += (r.x[0] - p[0]).hypot(r.x[1] - p[1]);
        }
        pos.push(acc);
    }
    let xmax = pos.last().copied().unwrap_or(1.0).max(f64::MIN_POSITIVE);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="20" font-size="14">{}</text>"#,
        m,
        xml(title)
    );
    let series: [Series; 3] = [
        ("pressure", |r| r.pressure),
        ("shear", |r| r.shear),
        ("slip", |r| r.slip),
    ];
    for (k, (name, f)) in series.iter().enumerate() {
        let y0 = 40.0 + k as f64 * ph;
        let vals: Vec<f64> = recs.iter().map(f).collect();
        let lo = vals.iter().copied().fold(0.0, f64::min);
        let hi = vals.iter().copied().fold(0.0, f64::max);
        let span = if hi > lo { hi - lo } else { 1.0 };
        let (pw, pht) = (w - 2.0 * m, ph - 50.0);
        let px = |x: f64| m + pw * x / xmax;
        let py = |v: f64| y0 + pht - pht * (v - lo) / span;
        let _ = writeln!(
            s,
            r##"<rect x="{m}" y="{y0}" width="{pw}" height="{pht}" fill="none" stroke="#888"/>"##
        );
        let _ = writeln!(
            s,
            r##"<line x1="{m}" y1="{0}" x2="{1}" y2="{0}" stroke="#ccc"/>"##,
            py(0.0),
            m + pw
        );
        let pts: Vec<String> = pos
            .iter()
            .zip(&vals)
            .map(|(x, v)| format!("{:.2},{:.2}", px(*x), py(*v)))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#1f5fa8" stroke-width="1.5"/>"##,
            pts.join(" ")
        );
        let _ = writeln!(s, r#"<text x="5" y="{}">{name}</text>"#, y0 + 12.0);
        let _ = writeln!(s, r#"<text x="5" y="{}">{hi:.4e}</text>"#, y0 + 26.0);
        let _ = writeln!(s, r#"<text x="5" y="{}">{lo:.4e}</text>"#, y0 + pht);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}">arc length {xmax:.4}</text>"#,
            m + pw - 120.0,
            y0 + pht + 15.0
        );
    }
    s.push_str("</svg>\n");
    s
}

/// A named quantity of a pair.
type Series = (&'static str, fn(&PairRecord) -> f64);

fn xml(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
