//! What a diagnosis says beyond its class: which sensor or actuator, dead or damaged.

use crate::{Evidence, Thresholds};

/// "dead (response 2.0 % of healthy)", "damaged (gain 0.20)" or "offset (its zero 25 standard
/// errors off)" for output `row`, when its gain is known.
pub(crate) fn sensor_detail(
    evidence: &Evidence,
    row: Option<usize>,
    t: &Thresholds,
) -> Option<String> {
    if let Some(r) = row
        && evidence.offset_dominates(r)
        && evidence.output_offsets[r].abs() > t.gain_deviation
    {
        return Some(format!(
            "offset (its zero {:.3e} standard errors off: a bias or a drift)",
            evidence.output_offsets[r]
        ));
    }
    row.and_then(|r| evidence.output_gains.get(r)).map(|g| {
        if *g < t.dead_gain {
            format!("dead (response {:.1} % of healthy)", 100.0 * g.max(0.0))
        } else {
            format!("damaged (gain {})", gain_text(*g))
        }
    })
}

/// "actuator J dead/damaged" with J (0-based): input `chosen` when the rules singled it out,
/// else the input whose gain is farthest from 1 on a log scale when that is more than a factor
/// 2^(1/4).
pub(crate) fn actuator_detail(
    evidence: &Evidence,
    chosen: Option<usize>,
    t: &Thresholds,
) -> Option<(usize, String)> {
    let gains = &evidence.input_gains;
    let (j, g) = match chosen {
        Some(j) => (j, *gains.get(j)?),
        None => {
            let (j, g) = gains
                .iter()
                .copied()
                .enumerate()
                .filter(|(_, g)| g.is_finite())
                .max_by(|a, b| factor_off(a.1).total_cmp(&factor_off(b.1)))?;
            if factor_off(g) < QUARTER_OCTAVE {
                return None;
            }
            (j, g)
        }
    };
    let which = if evidence.inputs > 1 {
        format!("actuator {}", j + 1)
    } else {
        "the actuator".to_string()
    };
    let detail = if g < t.dead_gain {
        format!(
            "{which} dead (response {:.1} % of healthy)",
            100.0 * g.max(0.0)
        )
    } else {
        format!("{which} damaged (gain {})", gain_text(g))
    };
    Some((j, detail))
}

/// Two decimals for ordinary gains, scientific notation once they stop being readable.
fn gain_text(g: f64) -> String {
    if g < 1e4 {
        format!("{g:.2}")
    } else {
        format!("{g:.2e}")
    }
}

/// The factor 2^(1/4) a gain must be off 1 before the actuator is named from it.
const QUARTER_OCTAVE: f64 = 1.189_207_115_002_721;

/// How far a gain is off 1 as a factor: max(g, 1/g), infinite for a gain that is not positive.
/// A factor rather than |ln g| so that the limit is a value a gain can take exactly.
fn factor_off(g: f64) -> f64 {
    if g <= 0.0 {
        f64::INFINITY
    } else {
        g.max(1.0 / g)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_quarter_octave_is_the_fourth_root_of_two() {
        assert_eq!(super::QUARTER_OCTAVE, 2f64.powf(0.25));
    }
}
