//! The reports of one diagnosis as snapshots, so that a change of presentation is a reviewed
//! diff (`cargo insta review`): the terminal text in full, the JSON as its shape (keys and value
//! types, so that a re-measured number does not churn it), and the HTML as its skeleton
//! (headings, table headers, row counts and classes).

use std::path::PathBuf;
use std::sync::OnceLock;

use fdi_data::{DataDirectory, ReadOptions};
use fdi_pipeline::{Baseline, Pipeline, PipelineConfig, Report, Silent};
use fdi_report::{DataSet, HtmlReport, Width};

use crate::shape::shape;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/examples")
}

/// The walk-through's diagnosis: the example healthy tests against the damaged sensor 2.
fn diagnosis() -> &'static (Baseline, Report, DataSet) {
    static RUN: OnceLock<(Baseline, Report, DataSet)> = OnceLock::new();
    RUN.get_or_init(|| {
        let open = |name: &str| DataDirectory::open(&examples().join(name), ReadOptions::default());
        let (healthy, current) = (open("healthy").unwrap(), open("sensor-2-damaged").unwrap());
        let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
        let baseline = pipeline.baseline(&healthy, &Silent).unwrap();
        let report = pipeline.diagnose(&baseline, &current, &Silent).unwrap();
        let data = DataSet {
            healthy: "healthy".into(),
            baseline: Some("out/baseline.json".into()),
            healthy_files: fdi_data::RecordSource::len(&healthy),
            current: "sensor-2-damaged".into(),
            current_files: fdi_data::RecordSource::len(&current),
        };
        (baseline, report, data)
    })
}

#[test]
fn terminal_report() {
    let (baseline, report, _) = diagnosis();
    let text = fdi_report::render_text(report, baseline, Width::Narrow);
    assert!(
        text.lines()
            .all(|l| l.chars().count() <= fdi_report::COLUMNS),
        "{text}"
    );
    // Three inputs: the single-input n_cc test does not apply, and is not shown.
    assert!(!text.contains("n_cc / n_cc_healthy"), "{text}");
    insta::assert_snapshot!(text);
}

#[test]
fn terminal_report_wide() {
    let (baseline, report, _) = diagnosis();
    let text = fdi_report::render_text(report, baseline, Width::Wide);
    assert!(
        text.lines()
            .any(|l| l.chars().count() > fdi_report::COLUMNS)
    );
    insta::assert_snapshot!(text);
}

#[test]
fn thresholds_read_the_same_in_the_terminal_and_in_html() {
    let (baseline, report, data) = diagnosis();
    let text = fdi_report::render_text(report, baseline, Width::Narrow);
    let html = fdi_report::render_html(&HtmlReport {
        title: "fdi diagnosis",
        report,
        baseline,
        data,
        figures: Vec::new(),
    });
    let limit = fdi_report::limit(report.config.thresholds.a_dis_chg);
    assert_eq!(limit, "1e1");
    let text_row = text.lines().find(|l| l.starts_with("A_dis_chg")).unwrap();
    assert!(text_row.contains(&format!("> {limit}")), "{text_row}");
    let html_row = html.lines().find(|l| l.contains(">A_dis_chg<")).unwrap();
    assert!(
        html_row.contains(&format!("<td>&gt; {limit}</td>")),
        "{html_row}"
    );
    assert!(!html.contains("n_cc / n_cc_healthy"));
}

#[test]
fn json_report_shape() {
    let (baseline, report, data) = diagnosis();
    let value = fdi_report::report_json(report, baseline, data);
    let mut out = String::new();
    shape(&value, 0, &mut out);
    insta::assert_snapshot!(out);
}

/// The text between `open` and `close` tags, for every occurrence after `from`.
fn between<'a>(html: &'a str, open: &str, close: &str) -> Vec<&'a str> {
    html.split(open)
        .skip(1)
        .filter_map(|rest| rest.split_once(close).map(|(inner, _)| inner))
        .collect()
}

#[test]
fn html_report_skeleton() {
    let (baseline, report, data) = diagnosis();
    let html = fdi_report::render_html(&HtmlReport {
        title: "fdi diagnosis",
        report,
        baseline,
        data,
        figures: fdi_report::figures(report).unwrap(),
    });
    assert!(html.starts_with("<!DOCTYPE html>") && html.trim_end().ends_with("</html>"));
    // Phones lay the page out at their own width, not a desktop's shrunk.
    let head = html.split("</head>").next().unwrap();
    assert!(
        head.contains(r#"<meta name="viewport" content="width=device-width, initial-scale=1">"#)
    );
    let mut out = String::new();
    for section in html.split("<h2>").skip(1) {
        let (title, body) = section.split_once("</h2>").unwrap();
        out.push_str(&format!("h2 {title}\n"));
        for table in between(body, "<table>", "</table>") {
            let headers: Vec<&str> = between(table, "<th", "</th>")
                .into_iter()
                .map(|h| h.rsplit('>').next().unwrap_or(h))
                .collect();
            let rows = table.matches("<tr>").count();
            out.push_str(&format!(
                "  table of {rows} rows: {}\n",
                headers.join(" | ")
            ));
        }
        let figures = body.matches("<figure>").count();
        if figures > 0 {
            out.push_str(&format!("  {figures} figures, captions:\n"));
            for caption in between(body, "<figcaption>", "</figcaption>") {
                out.push_str(&format!("    {caption}\n"));
            }
        }
        let items = body.matches("<li>").count();
        if items > 0 {
            out.push_str(&format!("  list of {items}\n"));
        }
    }
    let verdict = between(&html, "<p class=\"verdict ", "\">");
    out.push_str(&format!("verdict class: {}\n", verdict.join(",")));
    // The header names the data, the realizations and the channels.
    let header = between(&html, "<p class=\"data\">", "</p>");
    out.push_str(&format!("header: {}\n", header.join(",")));
    insta::assert_snapshot!(out);
}

#[test]
fn json_report_keys_come_in_the_documented_order() {
    let (baseline, report, data) = diagnosis();
    let value = fdi_report::report_json(report, baseline, data);
    let keys: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        keys,
        [
            "format_version",
            "diagnosis",
            "coefficients",
            "false_alarm",
            "f_chg_median",
            "evidence",
            "rules",
            "c_disrow_peak_row",
            "n_cc_healthy",
            "c_disrow",
            "frequencies_hz",
            "missing_modes",
            "order",
            "settings",
            "warnings",
        ]
    );
    assert_eq!(value["format_version"], fdi_report::REPORT_FORMAT_VERSION);
    let diagnosis: Vec<&str> = value["diagnosis"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        diagnosis,
        ["class", "sensor", "actuator", "detail", "trace"]
    );
    // A sensor failure: the sensor numbered from 1, no actuator.
    assert_eq!(value["diagnosis"]["sensor"], 2);
    assert!(value["diagnosis"]["actuator"].is_null());
    assert_eq!(value["settings"]["healthy"], "healthy");
    assert_eq!(value["settings"]["baseline"], "out/baseline.json");
}
