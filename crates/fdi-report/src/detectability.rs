//! The figures of the detectability sweep: probability of detection against severity, and ROC
//! curves.

use fdi_pipeline::detectability::{Curve, Family, PointResult, StructureResult};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::plots::draw_legend;
use crate::{ReportError, Result};

/// Type sizes (px) of titles, axis labels and legends: readable at a glance.
const TITLE: u32 = 18;
const LABEL: u32 = 14;

const FAMILIES: [(Family, &str); 5] = [
    (Family::Stiffness, "stiffness loss (%)"),
    (Family::SensorGain, "sensor gain loss (%)"),
    (Family::ActuatorGain, "actuator gain loss (%)"),
    (Family::SensorBias, "sensor bias (% of its RMS)"),
    (Family::SensorDrift, "drift over the record (% of RMS)"),
];

/// Panels per row of the POD figure, and the size of one.
const PANELS_PER_ROW: usize = 3;
const PANEL: (u32, u32) = (420, 440);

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

/// One panel per fault family swept, three to a row: detection against severity for every
/// place, with the calibrated thresholds (solid, with points) and the paper's (faint), and the
/// 90 % line.
pub fn pod_figure(structure: &str, curves: &[Curve]) -> Result<String> {
    let name = format!("{structure} POD");
    let e = err(&name);
    let families: Vec<(Family, &str)> = FAMILIES
        .into_iter()
        .filter(|(f, _)| curves.iter().any(|c| c.family == *f))
        .collect();
    let rows = families.len().div_ceil(PANELS_PER_ROW).max(1);
    let mut svg = String::new();
    {
        let size = (PANEL.0 * PANELS_PER_ROW as u32, PANEL.1 * rows as u32);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(&e)?;
        let panels = root.split_evenly((rows, PANELS_PER_ROW));
        for (area, (family, axis)) in panels.iter().zip(families) {
            let mine: Vec<&Curve> = curves.iter().filter(|c| c.family == family).collect();
            let severities = mine.iter().flat_map(|c| c.severities.iter().copied());
            let (low, top) = severities
                .filter(|s| *s > 0.0)
                .fold((f64::INFINITY, 0.0f64), |(l, h), s| (l.min(s), h.max(s)));
            let (low, top) = if top > 0.0 {
                (100.0 * low / 1.5, 150.0 * top)
            } else {
                (0.1, 100.0)
            };
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{structure}: {axis}"), ("sans-serif", TITLE))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(56)
                .build_cartesian_2d((low..top).log_scale(), 0.0..1.02)
                .map_err(&e)?;
            chart
                .configure_mesh()
                .x_desc(axis)
                .y_desc("probability of detection")
                .x_labels(4)
                .x_label_formatter(&|v| format!("{v} %"))
                .label_style(("sans-serif", LABEL))
                .axis_desc_style(("sans-serif", LABEL))
                .draw()
                .map_err(&e)?;
            chart
                .draw_series(LineSeries::new([(low, 0.9), (top, 0.9)], BLACK.mix(0.4)))
                .map_err(&e)?
                .label("90 %")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK.mix(0.4)));
            let mut places: Vec<&str> = Vec::new();
            for c in &mine {
                if !places.contains(&c.place.as_str()) {
                    places.push(&c.place);
                }
            }
            let solid = labels_second(&mine);
            for (k, place) in places.iter().enumerate() {
                let colour = COLOURS[k % COLOURS.len()];
                for c in mine.iter().filter(|c| c.place == *place) {
                    draw_pod(&mut chart, c, colour, c.thresholds == solid).map_err(&e)?;
                }
            }
            draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 12).map_err(&e)?;
        }
        root.present().map_err(&e)?;
    }
    Ok(svg)
}

/// A POD chart's coordinates: severity (%) on a log axis, probability up.
type Linear = Cartesian2d<LogCoord<f64>, RangedCoordf64>;

/// One POD curve: solid with points for the first calibrated thresholds, faint for the
/// paper's, and none for the others (they are in the JSON and the text).
fn draw_pod<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Linear>,
    c: &Curve,
    colour: RGBColor,
    solid: bool,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let points: Vec<(f64, f64)> = c
        .severities
        .iter()
        .zip(&c.pod)
        .map(|(s, p)| (100.0 * s, *p))
        .collect();
    let place = c.place.clone();
    if solid {
        let label = format!("{place} ({})", c.thresholds);
        chart
            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
        chart.draw_series(points.iter().map(|p| Circle::new(*p, 3, colour.filled())))?;
    } else if c.thresholds == "paper" {
        chart
            .draw_series(LineSeries::new(points, colour.mix(0.35)))?
            .label(format!("{place} (paper's)"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.mix(0.35)));
    }
    Ok(())
}

/// The first calibrated set of thresholds among the curves (drawn solid; the paper's faint).
fn labels_second(curves: &[&Curve]) -> String {
    curves
        .iter()
        .map(|c| c.thresholds.clone())
        .find(|t| t != "paper")
        .unwrap_or_default()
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
        .filter(|p| p.point.family == family && p.tallies[0].trials > 0)
        .min_by(|a, b| {
            let gap = |p: &PointResult| {
                (p.tallies[0].detected as f64 / p.tallies[0].trials as f64 - 0.5).abs()
            };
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
            let curve = roc_points(&r.healthy[0].scores, &case.tallies[0].scores);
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
            let point = |k: usize| {
                (
                    rate(r.healthy[k].detected, r.healthy[k].trials),
                    rate(case.tallies[k].detected, case.tallies[k].trials),
                )
            };
            let (paper, calibrated) = (point(0), point(1.min(r.healthy.len() - 1)));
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
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 12).map_err(&e)?;
        root.present().map_err(&e)?;
    }
    Ok(svg)
}
