//! Integration tests of `fdi-report`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use fdi_outlier::Discordances;

fn discordances(scale: f64, len: usize) -> Discordances {
    let series = |slots: usize| -> Vec<Vec<f64>> {
        (0..slots)
            .map(|s| {
                (0..len)
                    .map(|k| scale * (1.0 + ((k * 7 + s * 3) % 5) as f64))
                    .collect()
            })
            .collect()
    };
    Discordances {
        a: series(4),
        b: series(2),
        c: series(3),
        f: (0..2)
            .map(|i| (0..len).map(|k| (k % 3 != i).then_some(scale)).collect())
            .collect(),
    }
}

#[test]
fn discordance_figure_has_four_labelled_panels_and_every_series() {
    let svg = fdi_report::discordance_figure(
        "case <x>",
        &discordances(1.0, 20),
        &discordances(100.0, 20),
        None,
    )
    .unwrap();
    for title in [
        "rows of A",
        "columns of B",
        "rows of C",
        "modal frequencies",
    ] {
        assert!(svg.contains(title), "{title}");
    }
    for label in ["row 4", "column 2", "row 3", "mode 2"] {
        assert!(svg.contains(label), "{label}");
    }
    // Titles are escaped, so the SVG stays well formed.
    assert!(svg.contains("case &lt;x&gt;"));
    // 4 + 2 + 3 series of one line each, the two mode series broken into runs, 4 boundaries.
    let lines = svg.matches("<polyline").count();
    assert!(lines >= 4 + 2 + 3 + 2 + 4, "{lines} polylines");
}

#[test]
fn zeros_and_empty_sets_do_not_break_the_log_axes() {
    let mut healthy = discordances(1.0, 5);
    healthy.a[0] = vec![0.0; 5];
    let svg =
        fdi_report::discordance_figure("zeros", &healthy, &discordances(0.0, 5), Some([10.0; 3]))
            .unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    let svg = fdi_report::hankel_figure(&[3.0, 2.0, 1e-3, 1e-12, 0.0], 2, "reference").unwrap();
    assert!(svg.contains("order 2"));
    let svg =
        fdi_report::frequency_figure(&[vec![Some(2.5), None]], &[vec![None, Some(2.6)]]).unwrap();
    assert!(svg.contains("identified frequencies"));
}

mod identify;
mod shape;
mod snapshots;

/// The content of every text element of an SVG, trimmed.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|rest| {
            let body = rest.split_once('>')?.1;
            Some(body.split("</text>").next()?.trim().to_string())
        })
        .collect()
}

/// Every `font-size` an SVG sets, in px.
fn font_sizes(svg: &str) -> Vec<f64> {
    svg.split("font-size=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next())
        .map(|v| v.trim_end_matches("px").parse::<f64>().unwrap())
        .collect()
}

#[test]
fn figure_text_is_at_least_12_px_and_the_divider_is_labelled() {
    let healthy = discordances(1.0, 10);
    let figures = [
        fdi_report::discordance_figure("case", &healthy, &discordances(3.0, 5), Some([10.0; 3]))
            .unwrap(),
        fdi_report::hankel_figure(&[3.0, 2.0, 1e-3, 1e-6], 2, "reference").unwrap(),
        fdi_report::frequency_figure(&[vec![Some(2.5), Some(2.51)]], &[vec![Some(2.6)]]).unwrap(),
    ];
    for svg in &figures {
        let sizes = font_sizes(svg);
        assert!(!sizes.is_empty());
        let smallest = sizes.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(smallest >= 12.0, "text of {smallest} px");
    }
    // The healthy trials and the current ones, either side of the line between them: in each
    // of the four discordance panels and in the frequency figure.
    let count = |svg: &str, word: &str| texts(svg).iter().filter(|t| *t == word).count();
    assert_eq!(count(&figures[0], "healthy"), 4);
    assert_eq!(count(&figures[0], "current"), 4);
    // The frequency figure sets healthy against current per mode instead.
    assert_eq!(count(&figures[2], "healthy mean +- 1 sd"), 1);
    assert_eq!(count(&figures[2], "current mean +- 1 sd"), 1);
    assert_eq!(
        count(&figures[1], "healthy"),
        0,
        "the Hankel figure has no sets"
    );
}

#[test]
fn the_limit_line_is_drawn_on_the_panels_of_a_b_and_c_only_when_given() {
    let healthy = discordances(1.0, 10);
    let with = fdi_report::discordance_figure("case", &healthy, &healthy, Some([10.0; 3])).unwrap();
    let labels = |svg: &str| {
        texts(svg)
            .iter()
            .filter(|t| t.starts_with("limit ("))
            .cloned()
            .collect::<Vec<_>>()
    };
    assert_eq!(labels(&with), vec!["limit (10 x healthy mean)"; 3]);
    let without = fdi_report::discordance_figure("case", &healthy, &healthy, None).unwrap();
    assert!(labels(&without).is_empty());
    // A line in its own colour (#DC0000) in each of the three panels, and its legend sample.
    let lines = |svg: &str| {
        svg.split("<polyline")
            .skip(1)
            .filter(|p| p.split("/>").next().unwrap_or("").contains("#DC0000"))
            .count()
    };
    assert_eq!(lines(&with), 3 * 2);
    assert_eq!(lines(&without), 0);
}

#[test]
fn the_frequency_figure_has_a_linear_axis_in_hz_and_one_tick_per_mode() {
    let healthy = [
        vec![Some(2.5), Some(2.6), None],
        vec![Some(9.5), Some(9.7), Some(9.6)],
    ];
    let current = [vec![Some(2.4)], vec![Some(9.6)]];
    let svg = fdi_report::frequency_figure(&healthy, &current).unwrap();
    let all = texts(&svg);
    // The frequency ticks (two decimals) lie within the bars' span with its margin (2.4 - 9.7
    // Hz, plus a tenth either way) and are evenly spaced: a linear axis, ticked in Hz.
    let hz: Vec<f64> = all
        .iter()
        .filter(|t| t.split_once('.').is_some_and(|(_, d)| d.len() == 2))
        .filter_map(|t| t.parse().ok())
        .collect();
    assert!(hz.len() >= 4, "{all:?}");
    assert!(hz.iter().all(|v| (1.6..=10.5).contains(v)), "{hz:?}");
    let steps: Vec<f64> = hz.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    assert!(steps.iter().all(|d| (d - steps[0]).abs() < 1e-9), "{hz:?}");
    // Modes 1 and 2 are ticked on both panels.
    for mode in ["1", "2"] {
        assert!(all.iter().filter(|t| *t == mode).count() >= 2, "{all:?}");
    }
    assert!(
        texts(&svg)
            .iter()
            .any(|t| t == "current shift (healthy sd)")
    );
}
