//! SVG figures with plotters.

use fdi_outlier::Discordances;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::{ReportError, Result};

/// Tableau-like colours; series beyond them cycle.
pub(crate) const PALETTE: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 128),
    RGBColor(128, 0, 0),
];

/// Series beyond this many get no legend entry.
const LEGEND_LIMIT: usize = 12;

/// Font sizes as plotters takes them: it writes `font-size` at the size over 1.24, so 15 gives
/// 12.1 px, the smallest text a figure has (ticks, axis titles, legends, the divider's labels).
pub(crate) const TEXT: u32 = 15;
/// A panel's caption (14.5 px).
pub(crate) const CAPTION: u32 = 18;
/// A figure's title (17.7 px).
const TITLE: u32 = 22;

/// The words either side of the line between the healthy trials and the current ones.
pub(crate) const DIVIDER: [&str; 2] = ["healthy", "current"];

pub(crate) fn plot_error<E: std::fmt::Display>(figure: &str) -> impl Fn(E) -> ReportError + '_ {
    move |e| ReportError::Plot {
        figure: figure.to_string(),
        message: e.to_string(),
    }
}

/// A log panel's coordinates: trials (or indices) across, a log axis up.
type LogChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, LogCoord<f64>>>;

/// One panel: `series[s][k]` is the value of series s at trial k + 1 (`None` leaves a gap), on
/// a log axis, with a vertical line after trial `p.mark`, labelled when it divides two sets, and
/// the horizontal line of `p.limit` when given.
fn log_panel(area: &DrawingArea<SVGBackend<'_>, Shift>, p: &LogPanel<'_>) -> Result<()> {
    let LogPanel {
        title,
        labels,
        series,
        mark: boundary,
        x_label: x_desc,
        y_label: y_desc,
        divides_sets,
        limit,
        legend_right,
    } = *p;
    let err = plot_error(title);
    let trials = series.iter().map(Vec::len).max().unwrap_or(0).max(1);
    let (lo, hi) = log_range(series, limit.map(|l| l.value));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", CAPTION))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.5f64..trials as f64 + 0.5, (lo..hi).log_scale())
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(("sans-serif", TEXT))
        .axis_desc_style(("sans-serif", TEXT))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(&err)?;
    for (s, values) in series.iter().enumerate() {
        draw_runs(&mut chart, title, s, labels, present_runs(values, lo, hi))?;
    }
    if boundary > 0 && boundary < trials {
        draw_boundary(&mut chart, title, boundary as f64 + 0.5, lo, hi)?;
        if divides_sets {
            label_divider(&mut chart, title, boundary as f64 + 0.5, hi)?;
        }
    }
    if let Some(Limit { value, label }) = limit {
        let red = LIMIT_COLOUR;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.5, value), (trials as f64 + 0.5, value)],
                red.stroke_width(2),
            )))
            .map_err(&err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], red.stroke_width(2)));
    }
    if !labels.is_empty() {
        let corner = if legend_right {
            SeriesLabelPosition::UpperRight
        } else {
            SeriesLabelPosition::UpperLeft
        };
        draw_legend(&mut chart, corner, TEXT).map_err(&err)?;
    }
    Ok(())
}

/// The legend of every figure: on a translucent white box with a light border, in `corner`,
/// its text `size` (as plotters takes it, see [`TEXT`]).
pub(crate) fn draw_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    corner: SeriesLabelPosition,
    size: u32,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", size))
        .position(corner)
        .draw()
}

/// The limit line's colour, outside the palette so that it is never taken for a series.
pub(crate) const LIMIT_COLOUR: RGBColor = RGBColor(220, 0, 0);

/// A horizontal line across a log panel, with its legend entry.
#[derive(Clone, Copy)]
struct Limit<'a> {
    value: f64,
    label: &'a str,
}

/// The log axis's range: a factor 2 beyond the smallest and largest positive finite values (and
/// `also`), and at least a decade, so every point sits inside the frame; 1e-2..1e2 when there
/// is none.
fn log_range(series: &[Vec<Option<f64>>], also: Option<f64>) -> (f64, f64) {
    let positive: Vec<f64> = series
        .iter()
        .flatten()
        .flatten()
        .copied()
        .chain(also)
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    let (lo, hi) = positive
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    if positive.is_empty() {
        (1e-2, 1e2)
    } else {
        (lo / 2.0, (hi * 2.0).max(lo * 10.0))
    }
}

/// The (trial, value) points of one series, split at its gaps so that a missing trial breaks
/// the line instead of bridging it; zero and non-finite values sit on the bottom of the axis
/// rather than vanish, and values are clamped into `lo..=hi`.
fn present_runs(values: &[Option<f64>], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let clamp = |v: f64| {
        if v.is_finite() && v > lo {
            v.min(hi)
        } else {
            lo
        }
    };
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (k, v) in values.iter().enumerate() {
        match v {
            Some(v) => runs
                .last_mut()
                .map_or((), |r| r.push(((k + 1) as f64, clamp(*v)))),
            None => runs.push(Vec::new()),
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Series `s` as one line per run, in its palette colour; only its first line carries the
/// legend entry, so a series broken by gaps is listed once, and series past `LEGEND_LIMIT` are
/// not listed at all.
fn draw_runs(
    chart: &mut LogChart<'_, '_>,
    title: &str,
    s: usize,
    labels: &[String],
    runs: Vec<Vec<(f64, f64)>>,
) -> Result<()> {
    let color = PALETTE[s % PALETTE.len()];
    let mut first = true;
    for run in runs {
        let drawn = chart
            .draw_series(LineSeries::new(run, color.stroke_width(1)))
            .map_err(plot_error(title))?;
        if first && s < LEGEND_LIMIT {
            let label = labels.get(s).cloned().unwrap_or_default();
            drawn.label(label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(2))
            });
        }
        first = false;
    }
    Ok(())
}

/// The vertical line at `x` that separates the healthy trials from the current ones (or marks
/// the chosen order), across the whole log axis.
fn draw_boundary(
    chart: &mut LogChart<'_, '_>,
    title: &str,
    x: f64,
    lo: f64,
    hi: f64,
) -> Result<()> {
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(x, lo), (x, hi)],
            BLACK.stroke_width(1),
        )))
        .map_err(plot_error(title))?;
    Ok(())
}

/// "healthy" and "current" at the top of the line at `x`, each on its side.
fn label_divider(chart: &mut LogChart<'_, '_>, title: &str, x: f64, hi: f64) -> Result<()> {
    let grey = BLACK.mix(0.7);
    let style = |h| {
        TextStyle::from(("sans-serif", TEXT).into_font())
            .color(&grey)
            .pos(Pos::new(h, VPos::Top))
    };
    let [left, right] = DIVIDER;
    for (text, at, h) in [(left, x - 0.3, HPos::Right), (right, x + 0.3, HPos::Left)] {
        chart
            .draw_series(std::iter::once(Text::new(text, (at, hi), style(h))))
            .map_err(plot_error(title))?;
    }
    Ok(())
}

/// A panel's title, series labels and series.
type Panel<'a> = (&'a str, Vec<String>, Vec<Vec<Option<f64>>>);

fn join(healthy: &[Vec<f64>], current: &[Vec<f64>]) -> Vec<Vec<Option<f64>>> {
    healthy
        .iter()
        .zip(current)
        .map(|(h, c)| h.iter().chain(c).map(|v| Some(*v)).collect())
        .collect()
}

/// The four discordance panels (rows of A, columns of B, rows of C, modes) of a healthy and a
/// current set: trials 1..N healthy, N+1.. current. With `limits` (the A_dis_chg, B_dis_chg
/// and C_dis_chg thresholds), the panels of A, B and C draw the level where the mean current
/// discordance of a row (or column) would reach its limit: the limit times the healthy mean.
pub fn discordance_figure(
    title: &str,
    healthy: &Discordances,
    current: &Discordances,
    limits: Option<[f64; 3]>,
) -> Result<String> {
    let boundary = healthy.len();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 860)).into_drawing_area();
        let err = plot_error(title);
        root.fill(&WHITE).map_err(&err)?;
        let (top, body) = root.split_vertically(34);
        top.titled(title, ("sans-serif", TITLE)).map_err(&err)?;
        let panels = body.split_evenly((2, 2));
        let names = |prefix: &str, count: usize| -> Vec<String> {
            (1..=count).map(|i| format!("{prefix} {i}")).collect()
        };
        let f: Vec<Vec<Option<f64>>> = healthy
            .f
            .iter()
            .zip(&current.f)
            .map(|(h, c)| h.iter().chain(c).copied().collect())
            .collect();
        let specs: [Panel<'_>; 4] = [
            (
                "rows of A",
                names("row", healthy.a.len()),
                join(&healthy.a, &current.a),
            ),
            (
                "columns of B",
                names("column", healthy.b.len()),
                join(&healthy.b, &current.b),
            ),
            (
                "rows of C",
                names("row", healthy.c.len()),
                join(&healthy.c, &current.c),
            ),
            ("modal frequencies", names("mode", healthy.f.len()), f),
        ];
        let groups = [&healthy.a, &healthy.b, &healthy.c];
        let lines: Vec<Option<(f64, String)>> = (0..4)
            .map(|g| {
                let limit = limits?.get(g).copied()?;
                let level = limit * mean_of(groups.get(g)?)?;
                Some((level, format!("limit ({limit} x healthy mean)")))
            })
            .collect();
        for ((panel, (name, labels, series)), line) in panels.iter().zip(specs.iter()).zip(&lines) {
            log_panel(
                panel,
                &LogPanel {
                    title: name,
                    labels,
                    series,
                    mark: boundary,
                    x_label: "trial",
                    y_label: "discordance",
                    divides_sets: true,
                    limit: line.as_ref().map(|(value, label)| Limit {
                        value: *value,
                        label,
                    }),
                    legend_right: false,
                },
            )?;
        }
        root.present().map_err(&err)?;
    }
    Ok(svg)
}

/// The mean of every finite value of a group's series; `None` when there is none or it is not
/// positive (no line can be drawn on a log axis).
fn mean_of(series: &[Vec<f64>]) -> Option<f64> {
    let values: Vec<f64> = series
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
    (!values.is_empty() && mean > 0.0).then_some(mean)
}

/// The Hankel singular values normalised to the first, the chosen order marked; `of` names
/// whose they are in the title ("reference", "record").
pub fn hankel_figure(singular_values: &[f64], order: usize, of: &str) -> Result<String> {
    let title = &format!("Hankel singular values ({of})");
    let first = singular_values
        .first()
        .copied()
        .filter(|v| *v > 0.0)
        .unwrap_or(1.0);
    let values: Vec<Option<f64>> = singular_values.iter().map(|v| Some(v / first)).collect();
    single_panel(
        (760, 420),
        LogPanel {
            title,
            labels: &[format!("sigma_k / sigma_1 (order {order} marked)")],
            series: &[values],
            mark: order,
            x_label: "index k",
            y_label: "normalised singular value",
            divides_sets: false,
            limit: None,
            // The values fall from the upper left: the legend would cover the first.
            legend_right: true,
        },
    )
}

/// What one log panel shows.
#[derive(Clone, Copy)]
struct LogPanel<'a> {
    title: &'a str,
    labels: &'a [String],
    series: &'a [Vec<Option<f64>>],
    /// The trial (or index) after which a vertical line is drawn.
    mark: usize,
    x_label: &'a str,
    y_label: &'a str,
    /// The line divides the healthy trials from the current ones (not an order).
    divides_sets: bool,
    /// A horizontal line to draw.
    limit: Option<Limit<'a>>,
    /// The legend in the upper right corner (else the upper left).
    legend_right: bool,
}

/// A figure of one log panel, `size` pixels.
fn single_panel(size: (u32, u32), p: LogPanel<'_>) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error(p.title))?;
        log_panel(&root, &p)?;
        root.present().map_err(plot_error(p.title))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::{log_range, mean_of};

    #[test]
    fn the_log_axis_takes_the_limit_line_in() {
        let values = [vec![Some(1.0), Some(5.0)]];
        assert_eq!(log_range(&values, None), (0.5, 10.0));
        // A limit of 10 x a healthy mean of 3 stretches the axis to twice it.
        assert_eq!(log_range(&values, Some(30.0)), (0.5, 60.0));
        assert_eq!(log_range(&values, Some(0.1)), (0.05, 10.0));
    }

    #[test]
    fn a_groups_mean_skips_nothing_finite_and_needs_a_positive_one() {
        assert_eq!(mean_of(&[vec![1.0, 2.0], vec![6.0]]), Some(3.0));
        assert_eq!(mean_of(&[vec![0.0]]), None);
    }
}
