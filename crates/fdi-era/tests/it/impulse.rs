use faer::Mat;
use fdi_era::{EraError, MarkovParameters, Record};
use fdi_structure::{Excitation, SimulationParams, Simulator};

use crate::common::*;

fn impulse_test(actuator: Option<usize>, samples: usize) -> fdi_structure::TestRecord {
    let params = SimulationParams {
        dt: 0.02,
        samples,
        excitation: Excitation::Impulse { actuator },
        noise_level: 0.0,
        seed: 0,
    };
    Simulator::new(&five_dof(), &[], params)
        .unwrap()
        .simulate(0)
}

#[test]
fn one_record_per_input_gives_the_markov_parameters() {
    let tests: Vec<_> = (0..3).map(|j| impulse_test(Some(j), 100)).collect();
    let records: Vec<Record<'_>> = tests.iter().map(record).collect();
    let markov = MarkovParameters::from_impulse_records(&records, 60).unwrap();
    let (_, truth) = true_markov(&five_dof(), 60);
    assert!(markov.relative_difference(&truth) < 1e-12);
    // Each input pulsed twice (in two records each): the two responses are averaged.
    let twice: Vec<Record<'_>> = records.iter().chain(&records).copied().collect();
    let markov = MarkovParameters::from_impulse_records(&twice, 60).unwrap();
    assert!(markov.relative_difference(&truth) < 1e-12);
}

#[test]
fn staggered_pulses_in_one_record_are_separated() {
    // Pulses of amplitude 2 on inputs 3, 1, 2, 30 s apart: the slowest decay, exp(-zeta w t)
    // of mode 1, is below 1e-6 by the next pulse.
    let n = 4500;
    let mut u = Mat::<f64>::zeros(n, 3);
    u[(0, 2)] = 2.0;
    u[(1500, 0)] = 2.0;
    u[(3000, 1)] = 2.0;
    let d = five_dof().state_space().unwrap().discretize(0.02).unwrap();
    let y = d.simulate(u.as_ref());
    let rec = Record::new(0.02, u.as_ref(), y.as_ref()).unwrap();
    let markov = MarkovParameters::from_impulse_records(&[rec], 50).unwrap();
    let (_, truth) = true_markov(&five_dof(), 50);
    let err = markov.relative_difference(&truth);
    assert!(err < 1e-5, "separation error {err:e}");
}

#[test]
fn simultaneous_pulses_cannot_be_separated() {
    let test = impulse_test(None, 100);
    let err = MarkovParameters::from_impulse_records(&[record(&test)], 40).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::SimultaneousPulses {
                record: 1,
                inputs: (1, 2),
                sample: 0
            }
        ),
        "{err}"
    );
}

#[test]
fn non_impulse_inputs_and_missing_inputs_are_errors() {
    let white = simulate(&five_dof(), 100, 0.0, 1, 0);
    let err = MarkovParameters::from_impulse_records(&[record(&white)], 40).unwrap_err();
    assert!(
        matches!(err, EraError::NotImpulse { record: 1, input: 1, nonzero } if nonzero > 1),
        "{err}"
    );
    let only_first = impulse_test(Some(0), 100);
    let err = MarkovParameters::from_impulse_records(&[record(&only_first)], 40).unwrap_err();
    assert!(matches!(err, EraError::NeverPulsed { input: 2 }), "{err}");
    let tests: Vec<_> = (0..3).map(|j| impulse_test(Some(j), 30)).collect();
    let records: Vec<Record<'_>> = tests.iter().map(record).collect();
    let err = MarkovParameters::from_impulse_records(&records, 40).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::ImpulseTooShort {
                record: Some(1),
                input: 1,
                samples: 30,
                needed: 40
            }
        ),
        "{err}"
    );
    let responses: Vec<_> = tests.iter().map(|t| t.outputs.as_ref()).collect();
    let err = MarkovParameters::from_impulse_responses(0.02, &responses, 40).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::ImpulseTooShort {
                record: None,
                input: 1,
                samples: 30,
                needed: 40
            }
        ),
        "{err}"
    );
}

#[test]
fn a_late_pulse_needs_as_many_samples_after_it_as_markov_parameters() {
    // Unit pulses at sample 10 of each input: 50 samples leave exactly the 40 asked for, and
    // the responses are those of a pulse at 0; 45 samples leave 35.
    let d = five_dof().state_space().unwrap().discretize(0.02).unwrap();
    let delayed = |samples: usize, j: usize| {
        let mut u = Mat::<f64>::zeros(samples, 3);
        u[(10, j)] = 1.0;
        let y = d.simulate(u.as_ref());
        (u, y)
    };
    let run = |samples: usize| {
        let data: Vec<_> = (0..3).map(|j| delayed(samples, j)).collect();
        let records: Vec<Record<'_>> = data
            .iter()
            .map(|(u, y)| Record::new(0.02, u.as_ref(), y.as_ref()).unwrap())
            .collect();
        MarkovParameters::from_impulse_records(&records, 40)
    };
    let (_, truth) = true_markov(&five_dof(), 40);
    assert!(run(50).unwrap().relative_difference(&truth) < 1e-12);
    let err = run(45).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::ImpulseTooShort {
                record: Some(1),
                input: 1,
                samples: 35,
                needed: 40
            }
        ),
        "{err}"
    );
}

#[test]
fn measured_impulse_responses_map_to_columns() {
    let tests: Vec<_> = (0..3).map(|j| impulse_test(Some(j), 80)).collect();
    let responses: Vec<_> = tests.iter().map(|t| t.outputs.as_ref()).collect();
    let markov = MarkovParameters::from_impulse_responses(0.02, &responses, 80).unwrap();
    let (_, truth) = true_markov(&five_dof(), 80);
    assert!(markov.relative_difference(&truth) < 1e-12);
}

#[test]
fn inconsistent_impulse_inputs_are_named() {
    let (a, b) = (Mat::<f64>::zeros(50, 5), Mat::<f64>::zeros(50, 4));
    let err =
        MarkovParameters::from_impulse_responses(0.02, &[a.as_ref(), b.as_ref()], 10).unwrap_err();
    assert!(
        matches!(
            err,
            EraError::ResponsesDiffer {
                response: 2,
                outputs: 4,
                first: 5
            }
        ),
        "{err}"
    );
    assert!(matches!(
        MarkovParameters::from_impulse_responses(0.02, &[], 10),
        Err(EraError::Empty { .. })
    ));
    let test = impulse_test(Some(0), 100);
    assert!(matches!(
        MarkovParameters::from_impulse_records(&[record(&test)], 0),
        Err(EraError::CountSetting { value: 0, .. })
    ));
    let fewer = first_outputs(&test, 2);
    let err = MarkovParameters::from_impulse_records(&[record(&test), fewer], 10).unwrap_err();
    assert_second_record_differs(err, 2);
}
