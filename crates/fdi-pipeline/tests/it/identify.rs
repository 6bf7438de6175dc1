//! `Pipeline::identify`: one record on its own, by the baseline's rules.

use fdi_pipeline::{MarkovSource, OrderRule, Pipeline, PipelineConfig};
use fdi_structure::{Excitation, Model, SimulationParams, Simulator};

/// A chain of `n` masses fixed at both ends, with masses and springs drawn from `seed`, forces
/// at the masses `actuators` (1-based) and a displacement sensor on every mass.
fn chain(n: usize, seed: u64, actuators: &[usize]) -> Model {
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut draw = |lo: f64, hi: f64| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
    };
    let masses: Vec<String> = (0..n)
        .map(|_| format!("{:.1}", draw(20.0, 100.0)))
        .collect();
    let springs: Vec<String> = (0..=n).map(|_| format!("{:.0}", draw(2e4, 9e4))).collect();
    let forces: String = actuators
        .iter()
        .map(|d| format!("[[actuators]]\nname = \"f{d}\"\ndof = {d}\n"))
        .collect();
    let sensors: String = (1..=n)
        .map(|d| format!("[[sensors]]\ndof = {d}\nquantity = \"displacement\"\n"))
        .collect();
    let text = format!(
        "name = \"chain-{n}-{seed}\"\n[structure]\nkind = \"chain\"\nmasses = [{}]\n\
         springs = [{}]\ngrounded = \"both\"\n[damping]\nmodal = [{}]\n\
         {forces}{sensors}",
        masses.join(", "),
        springs.join(", "),
        vec!["0.02"; n].join(", "),
    );
    Model::from_toml_str(&text).unwrap()
}

fn record(
    model: &Model,
    excitation: Excitation,
    samples: usize,
    noise: f64,
) -> fdi_data::TestRecord {
    let fastest = model
        .modal()
        .unwrap()
        .natural_frequencies_hz
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    let params = SimulationParams {
        // The fastest mode at a fifth of the Nyquist frequency.
        dt: 1.0 / (10.0 * fastest),
        samples,
        excitation,
        noise_level: noise,
        seed: 7,
    };
    Simulator::new(model, &[], params).unwrap().simulate(0)
}

#[test]
fn a_noisy_record_gives_every_mode_of_chains_it_has_never_seen() {
    let pipeline = Pipeline::new(PipelineConfig::default()).unwrap();
    for (n, seed) in [(2, 1), (3, 2), (4, 3), (5, 4), (3, 5)] {
        let model = chain(n, seed, &[1, n]);
        let truth = model.modal().unwrap().damped_frequencies_hz;
        let id = pipeline
            .identify(&record(&model, Excitation::WhiteNoise, 4000, 0.02))
            .unwrap();
        let case = format!("chain of {n} (seed {seed})");
        assert_eq!(id.order_rule, OrderRule::NoiseMargin, "{case}");
        assert_eq!(id.realization.order(), 2 * n, "{case}");
        assert!(
            matches!(
                id.source,
                MarkovSource::Okid {
                    deficient: None,
                    ..
                }
            ),
            "{case}"
        );
        for f in &truth {
            let nearest = id
                .modes
                .iter()
                .map(|m| (m.frequency_hz - f).abs() / f)
                .fold(f64::INFINITY, f64::min);
            // Measured: at most 4.0e-5.
            assert!(nearest < 2e-3, "{case}: {f} Hz off by {nearest:.2e}");
        }
    }
}

#[test]
fn a_given_order_is_kept_and_an_impulse_record_falls_back_to_the_largest_drop() {
    let model = chain(3, 9, &[1, 3]);
    let noisy = record(&model, Excitation::WhiteNoise, 3000, 0.02);
    let mut config = PipelineConfig::default();
    config.identification.order = Some(4);
    let id = Pipeline::new(config).unwrap().identify(&noisy).unwrap();
    assert_eq!(
        (id.realization.order(), id.order_rule),
        (4, OrderRule::Configured)
    );

    let impulse = record(
        &chain(3, 9, &[2]),
        Excitation::Impulse { actuator: None },
        600,
        0.0,
    );
    assert!(impulse.is_impulse());
    let mut config = PipelineConfig::default();
    config.identification.markov = fdi_pipeline::MarkovMethod::Impulse;
    let id = Pipeline::new(config).unwrap().identify(&impulse).unwrap();
    assert_eq!(id.source, MarkovSource::Impulse);
    assert_eq!(id.order_rule, OrderRule::LargestGap);
    assert_eq!(id.realization.order(), 6);
}

#[test]
fn order_rules_read_as_the_sentences_older_baselines_hold() {
    // The literal sentences of format-2 baselines, written before the rule had a type.
    let stored = [
        ("as configured", OrderRule::Configured),
        (
            "automatic: the Hankel singular directions that stand 3 times above a single test's \
             noise",
            OrderRule::NoiseMargin,
        ),
    ];
    for (text, rule) in stored {
        let json = serde_json::to_string(text).unwrap();
        assert_eq!(serde_json::from_str::<OrderRule>(&json).unwrap(), rule);
        assert_eq!(serde_json::to_string(&rule).unwrap(), json);
    }
    assert!(serde_json::from_str::<OrderRule>("\"largest gap\"").is_err());
}
