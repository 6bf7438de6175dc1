//! The self-contained HTML report: one file, inline CSS and SVG, no scripts, nothing fetched.

use std::fmt::Write as _;

use fdi_expert::{Class, RuleTests, Thresholds};
use fdi_pipeline::Report;

/// What goes into a report besides the pipeline's result.
#[derive(Debug, Clone)]
pub struct HtmlReport<'a> {
    /// Page title.
    pub title: &'a str,
    /// The diagnosis and everything behind it.
    pub report: &'a Report,
    /// The thresholds the expert system applied.
    pub thresholds: &'a Thresholds,
    /// The data set, as label/value pairs (directories, file counts, channels, dt, ...).
    pub dataset: Vec<(String, String)>,
    /// The settings that produced the result, as text (shown verbatim).
    pub settings: String,
    /// Figures, with their captions.
    pub figures: Vec<crate::Figure>,
}

/// Escapes text for HTML.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            other => out.push(other),
        }
    }
    out
}

const STYLE: &str = "body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;\
margin:2em auto;max-width:1150px;color:#222;line-height:1.4}\
h1{font-size:1.6em}h2{font-size:1.2em;margin-top:1.8em;border-bottom:1px solid #ddd}\
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #ccc;padding:3px 9px;text-align:right}\
th{background:#f4f4f4}td.l,th.l{text-align:left}.verdict{font-size:1.3em;padding:0.6em 1em;border-radius:6px}\
.healthy{background:#e6f4ea;border:1px solid #8c8}.fault{background:#fdecea;border:1px solid #e99}\
.hit{font-weight:bold;color:#b00}pre{background:#f7f7f7;padding:0.8em;overflow:auto;font-size:0.85em}\
figure{margin:1em 0}figcaption{color:#555;font-size:0.9em}svg{max-width:100%;height:auto}";

fn sci(v: f64) -> String {
    format!("{v:.3e}")
}

/// Renders the report as a complete HTML document.
pub fn render_html(input: &HtmlReport<'_>) -> String {
    let r = input.report;
    let d = &r.diagnosis;
    let k = &r.comparison.coefficients;
    let t = input.thresholds;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title><style>{STYLE}</style></head><body>\n",
        escape(input.title)
    );
    let _ = writeln!(h, "<h1>{}</h1>", escape(input.title));
    let class = if d.class == Class::Healthy {
        "healthy"
    } else {
        "fault"
    };
    let _ = writeln!(
        h,
        "<p class=\"verdict {class}\">Diagnosis: <b>{}</b></p>",
        escape(&d.to_string())
    );

    let _ = writeln!(
        h,
        "<h2>Coefficients</h2><table><tr><th class=\"l\">coefficient</th><th>value</th><th>rule</th><th class=\"l\">used for</th></tr>"
    );
    for test in RuleTests::new(k, &r.evidence, t, r.rules).all() {
        let _ = writeln!(
            h,
            "<tr><td class=\"l\">{}</td><td{}>{}</td><td>{} {}</td><td class=\"l\">{}</td></tr>",
            escape(test.name),
            if test.exceeded { " class=\"hit\"" } else { "" },
            sci(test.value),
            if test.above { "&gt;" } else { "&lt;" },
            sci(test.limit),
            escape(test.role)
        );
    }
    let _ = writeln!(
        h,
        "</table><p>n_cc = {} (healthy {}); peak row of C: {}.</p>",
        sci(k.n_cc),
        k.n_cc_healthy.map_or("unknown".into(), sci),
        k.c_disrow_peak_row
            .map_or("none".into(), |r| format!("sensor {}", r + 1))
    );

    let _ = writeln!(h, "<h2>Rule trace</h2><ol>");
    for line in &d.trace {
        let _ = writeln!(h, "<li>{}</li>", escape(line));
    }
    let _ = writeln!(h, "</ol>");

    let _ = writeln!(
        h,
        "<h2>Sensors: mean current discordance of each row of C</h2><table><tr><th>sensor</th><th>C_disrow</th><th>response gain</th><th>gain deviation</th></tr>"
    );
    for (i, v) in r.comparison.c_disrow.iter().enumerate() {
        let gain = r
            .evidence
            .output_gains
            .get(i)
            .map_or("-".into(), |g| format!("{g:.3}"));
        let deviation = r
            .evidence
            .output_deviations
            .get(i)
            .map_or("-".into(), |z| sci(*z));
        let mark = if k.c_disrow_peak_row == Some(i) {
            " class=\"hit\""
        } else {
            ""
        };
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td{mark}>{}</td><td>{gain}</td><td>{deviation}</td></tr>",
            i + 1,
            sci(*v)
        );
    }
    let _ = writeln!(h, "</table>");
    if !r.evidence.input_gains.is_empty() {
        let _ = writeln!(
            h,
            "<table><tr><th>input</th><th>response gain</th><th>gain deviation</th></tr>"
        );
        for (j, g) in r.evidence.input_gains.iter().enumerate() {
            let deviation = r
                .evidence
                .input_deviations
                .get(j)
                .map_or("-".into(), |z| sci(*z));
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{g:.3}</td><td>{deviation}</td></tr>",
                j + 1
            );
        }
        let _ = writeln!(h, "</table>");
    }

    let _ = writeln!(
        h,
        "<h2>Identified frequencies</h2><table><tr><th>mode</th><th>reference (Hz)</th><th>healthy mean (Hz)</th><th>healthy sd (Hz)</th><th>current mean (Hz)</th><th>current sd (Hz)</th><th>found in</th><th>discordance ratio</th><th class=\"l\">status</th></tr>"
    );
    for (i, m) in r.comparison.modes.iter().enumerate() {
        let opt =
            |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |x| format!("{x:.digits$}"));
        let status = m.status.label();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{:.4}</td><td>{:.5}</td><td>{:.2e}</td><td>{}</td><td>{}</td><td>{:.0} %</td><td>{}</td><td class=\"l\">{status}</td></tr>",
            i + 1,
            r.reference_frequencies_hz.get(i).copied().unwrap_or(0.0),
            m.healthy_mean_hz,
            m.healthy_std_hz,
            opt(m.current_mean_hz, 5),
            m.current_std_hz.map_or("-".into(), |v| format!("{v:.2e}")),
            100.0 * m.present_fraction,
            m.discordance_ratio.map_or("-".into(), sci),
        );
    }
    let _ = writeln!(h, "</table>");

    if !r.warnings.is_empty() || !r.comparison.notes.is_empty() {
        let _ = writeln!(h, "<h2>Warnings and notes</h2><ul>");
        for w in r.warnings.iter().chain(&r.comparison.notes) {
            let _ = writeln!(h, "<li>{}</li>", escape(w));
        }
        let _ = writeln!(h, "</ul>");
    }

    if !input.figures.is_empty() {
        let _ = writeln!(h, "<h2>Figures</h2>");
        for crate::Figure { caption, svg, .. } in &input.figures {
            let body = svg.trim_start_matches(|c: char| c != '<');
            let body = body
                .strip_prefix("<?xml")
                .map_or(body, |rest| rest.split_once("?>").map_or(rest, |(_, b)| b));
            let _ = writeln!(
                h,
                "<figure>{body}<figcaption>{}</figcaption></figure>",
                escape(caption)
            );
        }
    }

    let _ = writeln!(h, "<h2>Data set</h2><table>");
    for (label, value) in &input.dataset {
        let _ = writeln!(
            h,
            "<tr><th class=\"l\">{}</th><td class=\"l\">{}</td></tr>",
            escape(label),
            escape(value)
        );
    }
    let _ = writeln!(
        h,
        "</table><h2>Settings</h2><pre>{}</pre>",
        escape(&input.settings)
    );
    let _ = writeln!(
        h,
        "<p style=\"color:#777;font-size:0.85em\">Generated by fdi {}.</p></body></html>",
        env!("CARGO_PKG_VERSION")
    );
    h
}
