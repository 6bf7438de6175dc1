//! The figures of the detectability sweep: probability of detection against severity, and ROC
//! curves.

use fdi_pipeline::detectability::{Curve, Family, PointResult, StructureResult};
use plotters::prelude::*;

use crate::{ReportError, Result};

/// Type sizes (px) of titles, axis labels and legends: readable at a glance.
const TITLE: u32 = 18;
const LABEL: u32 = 14;

const FAMILIES: [(Family, &str); 3] = [
    (Family::Stiffness, "stiffness loss (%)"),
    (Family::SensorGain, "sensor gain loss (%)"),
    (Family::ActuatorGain, "actuator gain loss (%)"),
];

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn err<E: std::fmt::Display>(figure: &str) -> impl Fn(E) -> ReportError + '_ {
    move |e| ReportError::Plot {
        figure: figure.to_string(),
        message: e.to_string(),
    }
}

/// One panel per fault family: detection against severity for every place, with the
/// calibrated thresholds (solid, with points) and the paper's (faint), and the 90 % line.
pub fn pod_figure(structure: &str, curves: &[Curve]) -> Result<String> {
    let name = format!("{structure} POD");
    let e = err(&name);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1260, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        let panels = root.split_evenly((1, FAMILIES.len()));
        for (area, (family, axis)) in panels.iter().zip(FAMILIES) {
            let mine: Vec<&Curve> = curves.iter().filter(|c| c.family == family).collect();
            let top = mine
                .iter()
                .flat_map(|c| c.severities.iter())
                .fold(0.0f64, |a, s| a.max(*s))
                .max(0.01);
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{structure}: {axis}"), ("sans-serif", TITLE))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0..100.0 * top, 0.0..1.02)
                .map_err(&e)?;
            chart
                .configure_mesh()
                .x_desc(axis)
                .y_desc("probability of detection")
                .label_style(("sans-serif", LABEL))
                .axis_desc_style(("sans-serif", LABEL))
                .draw()
                .map_err(&e)?;
            chart
                .draw_series(LineSeries::new(
                    [(0.0, 0.9), (100.0 * top, 0.9)],
                    BLACK.mix(0.4),
                ))
                .map_err(&e)?
                .label("90 %")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK.mix(0.4)));
            let places: Vec<&str> =
                mine.iter()
                    .map(|c| c.place.as_str())
                    .fold(Vec::new(), |mut v, p| {
                        if !v.contains(&p) {
                            v.push(p);
                        }
                        v
                    });
            for (k, place) in places.iter().enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                for c in mine.iter().filter(|c| c.place == *place) {
                    let points: Vec<(f64, f64)> = c
                        .severities
                        .iter()
                        .zip(&c.pod)
                        .map(|(s, p)| (100.0 * s, *p))
                        .collect();
                    if c.thresholds == "calibrated" {
                        chart
                            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))
                            .map_err(&e)?
                            .label(format!("{place} (calibrated)"))
                            .legend(move |(x, y)| {
                                PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2))
                            });
                        chart
                            .draw_series(points.iter().map(|p| Circle::new(*p, 3, colour.filled())))
                            .map_err(&e)?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(points, colour.mix(0.35)))
                            .map_err(&e)?
                            .label(format!("{place} (paper's)"))
                            .legend(move |(x, y)| {
                                PathElement::new([(x, y), (x + 16, y)], colour.mix(0.35))
                            });
                    }
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(&e)?;
        }
        root.present().map_err(&e)?;
    }
    Ok(svg)
}

/// The (false-alarm rate, detection rate) pairs as every limit is scaled by one factor: the
/// healthy sets' and the faulty sets' failure-test scores against the paper's thresholds.
pub fn roc_points(healthy: &[f64], faulty: &[f64]) -> Vec<(f64, f64)> {
    let mut cuts: Vec<f64> = healthy.iter().chain(faulty).copied().collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let share =
        |v: &[f64], cut: f64| v.iter().filter(|s| **s > cut).count() as f64 / v.len().max(1) as f64;
    let mut out = vec![(1.0, 1.0)];
    out.extend(cuts.iter().map(|&c| (share(healthy, c), share(faulty, c))));
    out.push((0.0, 0.0));
    out
}

/// For each fault family, the point whose detection with the paper's thresholds is nearest
/// 50 %: where the thresholds matter most.
fn roc_case(points: &[PointResult], family: Family) -> Option<&PointResult> {
    points
        .iter()
        .filter(|p| p.point.family == family && p.paper.trials > 0)
        .min_by(|a, b| {
            let gap =
                |p: &PointResult| (p.paper.detected as f64 / p.paper.trials as f64 - 0.5).abs();
            gap(a).total_cmp(&gap(b))
        })
}

/// ROC curves of each fault family at its most telling severity, with the operating points
/// of the paper's (circle) and the calibrated (square) thresholds.
pub fn roc_figure(structure: &str, r: &StructureResult) -> Result<String> {
    let name = format!("{structure} ROC");
    let e = err(&name);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (620, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{structure}: ROC"), ("sans-serif", TITLE))
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, 0.0..1.02)
            .map_err(&e)?;
        chart
            .configure_mesh()
            .x_desc("false-alarm rate (healthy sets)")
            .y_desc("probability of detection")
            .label_style(("sans-serif", LABEL))
            .axis_desc_style(("sans-serif", LABEL))
            .draw()
            .map_err(&e)?;
        chart
            .draw_series(LineSeries::new([(0.0, 0.0), (1.0, 1.0)], BLACK.mix(0.2)))
            .map_err(&e)?;
        for (k, (family, _)) in FAMILIES.iter().enumerate() {
            let Some(case) = roc_case(&r.points, *family) else {
                continue;
            };
            let colour = COLOURS[k];
            let curve = roc_points(&r.healthy.scores, &case.paper.scores);
            chart
                .draw_series(LineSeries::new(curve, colour.stroke_width(2)))
                .map_err(&e)?
                .label(format!(
                    "{}, {:.1} %",
                    case.point.place,
                    100.0 * case.point.severity
                ))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2))
                });
            let rate = |x: usize, n: usize| x as f64 / n.max(1) as f64;
            let paper = (
                rate(r.healthy.detected, r.healthy.trials),
                rate(case.paper.detected, case.paper.trials),
            );
            let calibrated = (
                rate(r.healthy_calibrated.detected, r.healthy_calibrated.trials),
                rate(case.calibrated.detected, case.calibrated.trials),
            );
            chart
                .draw_series([Circle::new(paper, 5, colour.filled())])
                .map_err(&e)?;
            chart
                .draw_series([Rectangle::new(
                    [
                        (calibrated.0 - 0.01, calibrated.1 - 0.012),
                        (calibrated.0 + 0.01, calibrated.1 + 0.012),
                    ],
                    colour.filled(),
                )])
                .map_err(&e)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 12))
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(&e)?;
        root.present().map_err(&e)?;
    }
    Ok(svg)
}
