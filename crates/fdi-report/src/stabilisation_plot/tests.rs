use fdi_era::{OrderPoles, Pole, PoleStatus, StabilisationDiagram, StabilityCriteria};

use super::stabilisation_figure;

fn pole(frequency_hz: f64, status: PoleStatus) -> Pole {
    Pole {
        frequency_hz,
        damping_ratio: 0.02,
        status,
    }
}

fn diagram() -> StabilisationDiagram {
    StabilisationDiagram {
        chosen_order: 4,
        criteria: StabilityCriteria::default(),
        rows: vec![
            OrderPoles {
                order: 2,
                poles: vec![pole(2.5, PoleStatus::New)],
                failed: false,
            },
            OrderPoles {
                order: 4,
                poles: vec![pole(2.5, PoleStatus::Stable), pole(4.0, PoleStatus::New)],
                failed: false,
            },
            OrderPoles {
                order: 6,
                poles: vec![
                    pole(2.5, PoleStatus::Stable),
                    pole(4.0, PoleStatus::FrequencyShape),
                    pole(30.0, PoleStatus::Unphysical),
                ],
                failed: false,
            },
            OrderPoles {
                order: 8,
                poles: Vec::new(),
                failed: true,
            },
        ],
    }
}

/// The circles of one colour, `fill` for filled markers or `stroke` for open ones.
fn circles(svg: &str, attribute: &str, colour: &str) -> usize {
    svg.lines()
        .filter(|l| l.starts_with("<circle") && l.contains(&format!("{attribute}=\"{colour}\"")))
        .count()
}

#[test]
fn every_drawn_pole_is_one_marker_of_its_status_and_unphysical_ones_are_left_out() {
    let svg = stabilisation_figure(&diagram()).unwrap_or_else(|e| unreachable!("{e}"));
    // Each status: its poles and one legend marker.
    assert_eq!(circles(&svg, "fill", "#2CA02C"), 2 + 1, "stable");
    assert_eq!(
        circles(&svg, "stroke", "#1F77B4"),
        1 + 1,
        "frequency and shape"
    );
    assert_eq!(circles(&svg, "stroke", "#AAAAAA"), 2 + 1, "new");
    assert_eq!(
        circles(&svg, "stroke", "#FF7F0E"),
        1,
        "frequency and damping: legend only"
    );
    let all = svg.lines().filter(|l| l.starts_with("<circle")).count();
    assert_eq!(all, 5 + 5, "five poles drawn and five legend markers");
    assert!(svg.contains("chosen order 4"));
    assert!(svg.contains(
        "stable in frequency, damping and shape (within 1.0 % and 5.0 %, MAC at least 0.98)"
    ));
}

#[test]
fn the_frequency_axis_ends_past_the_highest_physical_pole() {
    let svg = stabilisation_figure(&diagram()).unwrap_or_else(|e| unreachable!("{e}"));
    // Frequency ticks have a decimal point, orders none. The axis ends at 1.05 x 4 Hz: the
    // unphysical pole at 30 Hz does not stretch it.
    let ticks: Vec<f64> = svg
        .lines()
        .filter(|l| l.contains('.') && !l.starts_with('<'))
        .filter_map(|l| l.trim().parse().ok())
        .collect();
    assert_eq!(ticks.first(), Some(&0.0));
    assert_eq!(ticks.last(), Some(&4.0), "{ticks:?}");
    // Orders up to 1.45 x 8 + 2, past the highest row (8).
    let orders: Vec<usize> = svg.lines().filter_map(|l| l.trim().parse().ok()).collect();
    assert_eq!(orders.last(), Some(&14), "{orders:?}");
}
