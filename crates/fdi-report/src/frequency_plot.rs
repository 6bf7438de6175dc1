//! The frequency figure: each reference mode's identified frequency, healthy against current,
//! on a linear axis in Hz, and the current shift in healthy standard deviations.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::Result;
use crate::plots::{CAPTION, DIVIDER, PALETTE, TEXT, draw_legend, plot_error};

/// The identified frequency of each reference mode, healthy against current: the mean of each
/// set with a bar of one standard deviation either way, on a linear axis in Hz, and beside it
/// the current mean's shift in healthy standard deviations. `healthy[m][k]` is mode m's
/// frequency in trial k (`None`: not found).
pub fn frequency_figure(
    healthy: &[Vec<Option<f64>>],
    current: &[Vec<Option<f64>>],
) -> Result<String> {
    let title = "identified frequencies (Hz)";
    let err = plot_error(title);
    let h: Vec<Option<(f64, f64)>> = healthy.iter().map(|m| mean_sd(m)).collect();
    let c: Vec<Option<(f64, f64)>> = current.iter().map(|m| mean_sd(m)).collect();
    let modes = h.len().max(c.len()).max(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (980, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let (left, right) = root.split_horizontally(600);
        let span = frequency_span(h.iter().chain(&c));
        let mut chart = ChartBuilder::on(&left)
            .caption(title, ("sans-serif", CAPTION))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.5f64..modes as f64 + 0.5, span.0..span.1)
            .map_err(&err)?;
        mode_mesh(&mut chart, modes, ("frequency (Hz)", 2), title)?;
        for (k, (set, offset)) in [(&h, -0.12), (&c, 0.12)].into_iter().enumerate() {
            let colour = PALETTE[k];
            let points: Vec<(f64, f64, f64)> = set
                .iter()
                .enumerate()
                .filter_map(|(m, v)| v.map(|(mean, sd)| (m as f64 + 1.0 + offset, mean, sd)))
                .collect();
            draw_bars(&mut chart, &points, colour, title)?
                .label(format!("{} mean +- 1 sd", DIVIDER[k]))
                .legend(move |(x, y)| Circle::new((x + 7, y), 4, colour.filled()));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, TEXT).map_err(&err)?;
        shift_panel(&right, &h, &c, modes)?;
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

/// The mean and sample standard deviation (0 for one value) of the values present.
fn mean_sd(values: &[Option<f64>]) -> Option<(f64, f64)> {
    let present: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let n = present.len();
    if n == 0 {
        return None;
    }
    let mean = present.iter().sum::<f64>() / n as f64;
    let var = present.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
    Some((mean, var.sqrt()))
}

/// The frequency axis: every mean and its bar inside, with a tenth of the span to spare (1 Hz
/// around a single frequency).
fn frequency_span<'a>(sets: impl Iterator<Item = &'a Option<(f64, f64)>>) -> (f64, f64) {
    let (lo, hi) = sets
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (m, sd)| {
            (lo.min(m - sd), hi.max(m + sd))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.1 * (hi - lo) } else { 0.5 };
    (lo - pad, hi + pad)
}

/// A linear chart's coordinates: the modes across, a linear axis up.
type ModeChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The mesh of a per-mode chart: one tick per mode, numbered from 1, and values with `digits`
/// decimals up.
fn mode_mesh(
    chart: &mut ModeChart<'_, '_>,
    modes: usize,
    (y, digits): (&str, usize),
    title: &str,
) -> Result<()> {
    chart
        .configure_mesh()
        .x_desc("mode")
        .y_desc(y)
        .y_label_formatter(&|v| format!("{v:.digits$}"))
        .x_labels(modes + 2)
        .x_label_formatter(&|v| {
            let k = v.round();
            if (v - k).abs() < 1e-6 && k >= 1.0 {
                format!("{k:.0}")
            } else {
                String::new()
            }
        })
        .label_style(("sans-serif", TEXT))
        .axis_desc_style(("sans-serif", TEXT))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(plot_error(title))?;
    Ok(())
}

/// Points (x, mean, sd) as filled circles with a vertical bar of one sd either way; returns the
/// circles' series for its legend entry.
fn draw_bars<'c, 'a, 'b>(
    chart: &'c mut ModeChart<'a, 'b>,
    points: &[(f64, f64, f64)],
    colour: RGBColor,
    title: &str,
) -> Result<&'c mut plotters::chart::SeriesAnno<'a, SVGBackend<'b>>> {
    chart
        .draw_series(points.iter().map(|&(x, m, sd)| {
            PathElement::new(vec![(x, m - sd), (x, m + sd)], colour.stroke_width(2))
        }))
        .map_err(plot_error(title))?;
    chart
        .draw_series(
            points
                .iter()
                .map(|&(x, m, _)| Circle::new((x, m), 4, colour.filled())),
        )
        .map_err(plot_error(title))
}

/// Each mode's current mean minus its healthy mean, in healthy standard deviations (modes with
/// no spread or not found in one of the sets are left out), with the zero line.
fn shift_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    healthy: &[Option<(f64, f64)>],
    current: &[Option<(f64, f64)>],
    modes: usize,
) -> Result<()> {
    let title = "current shift (healthy sd)";
    let err = plot_error(title);
    let shifts: Vec<(f64, f64)> = healthy
        .iter()
        .zip(current)
        .enumerate()
        .filter_map(|(m, (h, c))| match (h, c) {
            (Some((hm, hs)), Some((cm, _))) if *hs > 0.0 => Some((m as f64 + 1.0, (cm - hm) / hs)),
            _ => None,
        })
        .collect();
    let reach = shifts.iter().map(|(_, z)| z.abs()).fold(3.0f64, f64::max) * 1.15;
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", CAPTION))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.5f64..modes as f64 + 0.5, -reach..reach)
        .map_err(&err)?;
    mode_mesh(&mut chart, modes, ("shift (sd)", 0), title)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.5, 0.0), (modes as f64 + 0.5, 0.0)],
            BLACK.stroke_width(1),
        )))
        .map_err(&err)?;
    chart
        .draw_series(
            shifts.iter().map(|&(x, z)| {
                PathElement::new(vec![(x, 0.0), (x, z)], PALETTE[1].stroke_width(8))
            }),
        )
        .map_err(&err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::mean_sd;

    #[test]
    fn set_means_and_spreads_are_the_sample_ones() {
        let (mean, sd) = mean_sd(&[Some(2.5), None, Some(2.51)]).unwrap_or_default();
        assert!((mean - 2.505).abs() < 1e-15);
        // Two values 0.01 apart: sd = 0.01 / sqrt(2).
        assert!((sd - 0.01 / 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(mean_sd(&[Some(4.0)]), Some((4.0, 0.0)));
        assert_eq!(mean_sd(&[None, Some(f64::NAN)]), None);
    }
}
