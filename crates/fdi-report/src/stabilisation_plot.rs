//! The stabilisation diagram: each order's poles against frequency, marked by how they moved
//! from the order below, the chosen order drawn across.

use fdi_era::{PoleStatus, StabilisationDiagram};
use plotters::prelude::*;

use crate::Result;
use crate::layout::percent;
use crate::plots::{CAPTION, LIMIT_COLOUR, PALETTE, TEXT, draw_legend, plot_error};

/// The statuses drawn, most settled last so that it is drawn on top, with their legend text
/// and colour. Unphysical poles (unstable, or negatively damped) are not drawn.
const DRAWN: [(PoleStatus, &str, RGBColor); 5] = [
    (PoleStatus::New, "new", RGBColor(170, 170, 170)),
    (PoleStatus::Frequency, "frequency", PALETTE[4]),
    (
        PoleStatus::FrequencyDamping,
        "frequency and damping",
        PALETTE[1],
    ),
    (
        PoleStatus::FrequencyShape,
        "frequency and shape",
        PALETTE[0],
    ),
    (
        PoleStatus::Stable,
        "stable in frequency, damping and shape",
        PALETTE[2],
    ),
];

/// The poles of each order (up) against damped frequency in Hz (across), coloured by the
/// criteria they meet against the order below, with the diagram's chosen order drawn across.
pub fn stabilisation_figure(diagram: &StabilisationDiagram) -> Result<String> {
    let title = "stabilisation diagram";
    let err = plot_error(title);
    let c = diagram.criteria;
    let top_order = diagram
        .rows
        .last()
        .map_or(diagram.chosen_order, |r| r.order)
        .max(diagram.chosen_order);
    let top_frequency = diagram
        .rows
        .iter()
        .flat_map(|r| &r.poles)
        .filter(|p| p.status != PoleStatus::Unphysical)
        .map(|p| p.frequency_hz)
        .fold(0.0, f64::max);
    let x_max = if top_frequency > 0.0 {
        1.05 * top_frequency
    } else {
        1.0
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (980, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", CAPTION))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            // Headroom above the highest order keeps the legend off the poles.
            .build_cartesian_2d(0.0..x_max, 0.0..(top_order as f64 * 1.45).ceil() + 2.0)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc("damped frequency (Hz)")
            .y_desc("model order")
            .y_label_formatter(&|v| format!("{v:.0}"))
            .label_style(("sans-serif", TEXT))
            .axis_desc_style(("sans-serif", TEXT))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(&err)?;
        let chosen = diagram.chosen_order as f64;
        chart
            .draw_series(DashedLineSeries::new(
                [(0.0, chosen), (x_max, chosen)],
                6,
                4,
                LIMIT_COLOUR.stroke_width(1),
            ))
            .map_err(&err)?
            .label(format!("chosen order {}", diagram.chosen_order))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], LIMIT_COLOUR));
        for (status, name, colour) in DRAWN {
            let points: Vec<(f64, f64)> = diagram
                .rows
                .iter()
                .flat_map(|r| {
                    r.poles
                        .iter()
                        .filter(move |p| p.status == status)
                        .map(move |p| (p.frequency_hz, r.order as f64))
                })
                .collect();
            let size = if status == PoleStatus::Stable { 4 } else { 3 };
            let style = if status == PoleStatus::Stable {
                colour.filled()
            } else {
                colour.stroke_width(1)
            };
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, size, style)))
                .map_err(&err)?
                .label(if status == PoleStatus::Stable {
                    format!(
                        "{name} (within {} and {}, MAC at least {})",
                        percent(c.frequency),
                        percent(c.damping),
                        c.mac
                    )
                } else {
                    name.to_string()
                })
                .legend(move |(x, y)| Circle::new((x + 8, y), size, style));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, TEXT).map_err(&err)?;
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests;
