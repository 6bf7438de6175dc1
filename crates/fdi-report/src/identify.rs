//! The report of `fdi identify`: the realization and modes of one test, as text and as JSON.

use std::fmt::Write as _;

use fdi_data::TestRecord;
use fdi_era::{Mode, PoleStatus, StabilisationDiagram, serde_mat};
use fdi_pipeline::{Identification, MarkovSource};
use serde_json::json;

use crate::layout::{Width, count};

/// The terminal report of one identification: the record, how its Markov parameters, Hankel
/// size and order were chosen, the modes, and the leading Hankel singular values (relative to
/// the first, the order marked). `path_label` names the record in the first line.
/// `Width::Narrow` keeps every line within [`crate::COLUMNS`].
pub fn render_identification(
    path_label: &str,
    record: &TestRecord,
    id: &Identification,
    width: Width,
) -> String {
    let mut s = String::new();
    write_header(&mut s, path_label, record, id, width);
    let _ = writeln!(s);
    write_modes(&mut s, &id.modes);
    let _ = writeln!(s);
    write_singular_values(&mut s, id);
    s
}

/// The record, the source of the Markov parameters, decimation, Hankel size and order.
fn write_header(
    s: &mut String,
    path_label: &str,
    record: &TestRecord,
    id: &Identification,
    width: Width,
) {
    let (sizes, realization) = (&id.sizes, &id.realization);
    let head = format!(
        "{path_label}: {}, {}, {}, dt {} s",
        count(record.inputs.nrows(), "sample"),
        count(record.inputs.ncols(), "input"),
        count(record.outputs.ncols(), "output"),
        record.dt
    );
    s.push_str(&width.paragraph(&head, "  "));
    let mut warnings = Vec::new();
    match id.source {
        MarkovSource::Impulse => {
            let _ = writeln!(s, "Markov parameters: read from the impulse response");
        }
        MarkovSource::Okid {
            condition,
            deficient,
        } => {
            let okid = format!(
                "Markov parameters: OKID, {} (condition {condition:.1e})",
                sizes.describe_observer()
            );
            s.push_str(&width.paragraph(&okid, "  "));
            if let Some((rank, unknowns)) = deficient {
                warnings.push(format!(
                    "the regression has no unique solution (rank {rank} of {unknowns} \
                     unknowns: noise-free data, or more lags than the data support); the \
                     minimum-norm solution was used"
                ));
            }
        }
    }
    for w in &warnings {
        let _ = writeln!(s, "{}", width.wrap("warning: ", w, "  "));
    }
    if let Some(d) = sizes.describe_decimation(record.dt) {
        s.push_str(&width.paragraph(&format!("records {d}"), "  "));
    }
    let era = format!("ERA: {}", sizes.describe_hankel(realization.dt));
    s.push_str(&width.paragraph(&era, "  "));
    let order = format!("order {} ({})", realization.order(), id.order_rule);
    s.push_str(&width.paragraph(&order, "  "));
    if let Some(line) = stabilisation_line(&id.stabilisation) {
        s.push_str(&width.paragraph(&line, "  "));
    }
    for w in &id.warnings {
        let _ = writeln!(s, "{}", width.wrap("warning: ", w, "  "));
    }
}

/// One row per mode: frequency, damping, MPC, EMAC, contribution and notes.
fn write_modes(s: &mut String, modes: &[Mode]) {
    let _ = writeln!(
        s,
        "mode  frequency (Hz)  damping (%)    MPC   EMAC  contribution  notes"
    );
    for (i, m) in modes.iter().enumerate() {
        let mut notes = Vec::new();
        if !m.oscillatory {
            notes.push("real pole");
        }
        if !m.stable {
            notes.push("unstable");
        }
        if m.oscillatory && m.stable && !m.is_consistent(0.5, 0.5) {
            notes.push("low consistency");
        }
        let _ = writeln!(
            s,
            "{:>4}  {:>14.5}  {:>11.3}  {:>5.3}  {:>5}  {:>12.3e}  {}",
            i + 1,
            m.frequency_hz,
            100.0 * m.damping_ratio,
            m.mpc,
            m.emac.map_or("-".to_string(), |e| format!("{e:.3}")),
            m.contribution,
            notes.join(", ")
        );
    }
}

/// The leading Hankel singular values relative to the first, wrapped after 80 characters.
fn write_singular_values(s: &mut String, id: &Identification) {
    let realization = &id.realization;
    let sv = &realization.hankel_singular_values;
    let first = sv.first().copied().unwrap_or(1.0);
    let shown = sv.len().min(2 * realization.order() + 10);
    let _ = writeln!(
        s,
        "Hankel singular values / first ({} of {}; the order is marked |):",
        shown,
        sv.len()
    );
    let mut line = String::from(" ");
    for (i, v) in sv.iter().take(shown).enumerate() {
        if i == realization.order() {
            line.push_str(" |");
        }
        let _ = write!(line, " {:.2e}", v / first);
        if line.len() > 80 {
            let _ = writeln!(s, "{line}");
            line = String::from(" ");
        }
    }
    if !line.trim().is_empty() {
        let _ = writeln!(s, "{line}");
    }
}

/// How many of the chosen order's physical poles are stable against the order below, and the
/// orders the diagram spans; `None` when the chosen order is not one of its rows.
fn stabilisation_line(diagram: &StabilisationDiagram) -> Option<String> {
    let (first, last) = (diagram.rows.first()?, diagram.rows.last()?);
    let row = diagram.row(diagram.chosen_order)?;
    let physical = row
        .poles
        .iter()
        .filter(|p| p.status != PoleStatus::Unphysical)
        .count();
    let stable = row
        .poles
        .iter()
        .filter(|p| p.status == PoleStatus::Stable)
        .count();
    Some(format!(
        "stabilisation (orders {}-{}): {stable} of the {} at order {} stable in frequency, damping \
         and shape against the order below",
        first.order,
        last.order,
        count(physical, "physical pole"),
        row.order
    ))
}

/// The JSON of one identification: sizes and how they were chosen, the modes, the Hankel
/// singular values and the realization's matrices (as rows).
pub fn identification_json(id: &Identification) -> serde_json::Value {
    let (realization, sizes) = (&id.realization, &id.sizes);
    json!({
        "order": realization.order(),
        "dt": realization.dt,
        "observer_order": sizes.observer_order,
        "observer_scan": sizes.observer_scan,
        "hankel": sizes.hankel,
        "hankel_choice": sizes.hankel_choice,
        "order_rule": id.order_rule,
        "warnings": id.warnings,
        "modes": id.modes.iter().map(mode_json).collect::<Vec<_>>(),
        "hankel_singular_values": realization.hankel_singular_values,
        "stabilisation": id.stabilisation,
        "a": serde_mat::to_rows(&realization.a),
        "b": serde_mat::to_rows(&realization.b),
        "c": serde_mat::to_rows(&realization.c),
        "d": serde_mat::to_rows(&realization.d),
    })
}

/// One mode as JSON; complex numbers as `[re, im]`.
fn mode_json(m: &Mode) -> serde_json::Value {
    json!({
        "frequency_hz": m.frequency_hz,
        "natural_frequency_hz": m.natural_frequency_hz,
        "damping_ratio": m.damping_ratio,
        "oscillatory": m.oscillatory,
        "stable": m.stable,
        "mpc": m.mpc,
        "emac": m.emac,
        "emac_output": m.emac_output,
        "emac_input": m.emac_input,
        "contribution": m.contribution,
        "eigenvalue": [m.eigenvalue.re, m.eigenvalue.im],
        "shape": m.shape.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
    })
}
