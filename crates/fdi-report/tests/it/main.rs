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
    let svg = fdi_report::discordance_figure("zeros", &healthy, &discordances(0.0, 5)).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    let svg = fdi_report::hankel_figure(&[3.0, 2.0, 1e-3, 1e-12, 0.0], 2).unwrap();
    assert!(svg.contains("order 2"));
    let svg =
        fdi_report::frequency_figure(&[vec![Some(2.5), None]], &[vec![None, Some(2.6)]]).unwrap();
    assert!(svg.contains("identified frequencies"));
}

mod identify;
mod shape;
mod snapshots;
