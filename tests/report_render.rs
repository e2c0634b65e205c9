//! The whole report of `lcrpim reproduce` as a reader gets it: every
//! Markdown table renders with its header's columns (issue 23, item 9: 15
//! of 25 split a `max |slip|` header cell), and the plots carry what a
//! reader needs (item 10). One run of every study (about a minute).

mod common;

use std::path::Path;
use std::process::Command;

use common::{crate_path, fresh_path};
use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd};

/// The cells of every table in `md` as a Markdown reader renders them
/// (tables on): per table, per row (header first), the cells' text.
fn parsed_tables(md: &str) -> Vec<Vec<Vec<String>>> {
    let mut tables = Vec::new();
    let (mut table, mut row, mut text) = (Vec::new(), Vec::new(), String::new());
    for event in Parser::new_ext(md, Options::ENABLE_TABLES) {
        match event {
            Event::Start(Tag::TableCell) => text.clear(),
            Event::Text(t) | Event::Code(t) => text.push_str(&t),
            Event::End(TagEnd::TableCell) => row.push(std::mem::take(&mut text)),
            Event::End(TagEnd::TableHead | TagEnd::TableRow) => {
                table.push(std::mem::take(&mut row))
            }
            Event::End(TagEnd::Table) => tables.push(std::mem::take(&mut table)),
            _ => {}
        }
    }
    tables
}

/// The header and rows of a CSV table written beside the report.
fn csv_table(path: &Path) -> Vec<Vec<String>> {
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(path)
        .unwrap();
    r.records()
        .map(|rec| rec.unwrap().iter().map(str::to_string).collect())
        .collect()
}

#[test]
fn every_table_and_plot_of_the_full_report() {
    let out = fresh_path("full-report");
    let o = Command::new(env!("CARGO_BIN_EXE_lcrpim"))
        .args(["reproduce", "-q", "--manifest"])
        .arg(crate_path("scenes/paper/studies.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // Every table: the Markdown renders the cells of its CSV, one for one.
    let csv_names: Vec<String> = md
        .match_indices("([`")
        .map(|(i, _)| {
            let rest = &md[i + 3..];
            rest[..rest.find('`').unwrap()].to_string()
        })
        .collect();
    let tables = parsed_tables(&md);
    assert!(tables.len() >= 25, "{} tables", tables.len());
    assert_eq!(tables.len(), csv_names.len());
    for (table, name) in tables.iter().zip(&csv_names) {
        let csv = csv_table(&out.join(name));
        assert_eq!(table, &csv, "{name}: the rendered table is not its CSV");
        assert!(table.iter().all(|r| r.len() == table[0].len()), "{name}");
    }
    assert!(
        tables
            .iter()
            .any(|t| t[0].iter().any(|h| h == "max |slip|")),
        "no table has the header cell `max |slip|`"
    );
    // Cattaneo-Mindlin: every step of its two default grids (the fine one
    // runs only with --fine): four loading steps each, one unloading.
    let stick = csv_table(&out.join("cattaneo-mindlin-stick-zone.csv"));
    assert_eq!(stick.len(), 1 + 2 * 4, "{stick:?}");
    assert!(stick[1..]
        .iter()
        .all(|r| r[0] != "focus 0.001, growth 0.03"));
    assert_eq!(stick[0][8], "c / c_theory - 1");
    assert!(stick[1..].iter().all(|r| r[8].ends_with(" %")), "{stick:?}");
    let unloading = csv_table(&out.join("cattaneo-mindlin-unloading.csv"));
    assert_eq!(unloading.len(), 1 + 2, "{unloading:?}");
    plots::check(&out, &md);
    let _ = std::fs::remove_dir_all(&out);
}

/// What every plot of the report must show a reader (item 10).
mod plots {
    use std::path::Path;

    pub fn check(out: &Path, md: &str) {
        let svgs: Vec<String> = md
            .match_indices("](")
            .filter_map(|(i, _)| {
                let rest = &md[i + 2..];
                let name = &rest[..rest.find(')')?];
                name.ends_with(".svg").then(|| name.to_string())
            })
            .collect();
        assert!(!svgs.is_empty());
        let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
        for name in &svgs {
            let svg = read(name);
            // Every paper scene states its units: no axis says "(stress)"
            // or "(length)" instead.
            assert!(
                !svg.contains("(stress)") && !svg.contains("(length)"),
                "{name}: an axis without its unit"
            );
        }
        // The punch: m and MPa; the x axis spans the contact zone (0 .. 1 and
        // a margin), not the block's 0 .. 4. Its edge pairs no longer spike
        // (issue 19, item 5: tributaries cut at the punch edge), so nothing
        // is clipped; a spike's clipping is tested in `output::figure`.
        let punch = read("punch-punch.svg");
        assert!(punch.contains("x (m)") && punch.contains("pressure (MPa)"));
        assert!(
            !punch.contains("clipped above"),
            "a spike at the punch edge"
        );
        assert!(
            !punch.contains(">4<") && !punch.contains(">3.5<"),
            "x runs to 4"
        );
        // A vertical interface is plotted along y, not at one x.
        assert!(read("three-bodies-A_B.svg").contains("y (m)"));
        // Log axes: 1-2-5 ticks, never 0.0631 or 1580.
        for name in svgs.iter().filter(|n| n.ends_with("-convergence.svg")) {
            let svg = read(name);
            for bad in [">0.0631<", ">0.0398<", ">1580<", ">2510<", ">0.0251<"] {
                assert!(!svg.contains(bad), "{name}: tick {bad}");
            }
        }
        // Cattaneo-Mindlin: shear over mu p0 against x / a, each step with
        // its theory, loading and unloading.
        let cm = read("cattaneo-mindlin-shear.svg");
        for want in [
            "x / a",
            "shear / (mu p0)",
            "loading: Cattaneo-Mindlin",
            "unloading: Mindlin-Deresiewicz",
            "theory, step 4",
            "theory, step 5",
        ] {
            assert!(cm.contains(want), "cattaneo-mindlin-shear.svg: no {want}");
        }
        // The CalculiX curves take the colours of their cases, not black
        // and greys (F = 1 and F = 2 were both black dashed).
        let hertz = read("hertz-contact.svg");
        for grey in ["#282828", "#505050", "#787878"] {
            assert!(!hertz.contains(grey), "a grey reference curve {grey}");
        }
    }
}
