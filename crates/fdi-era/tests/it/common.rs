use std::path::PathBuf;

use faer::Mat;
use fdi_era::{EraError, MarkovParameters, Record};
use fdi_structure::{
    DiscreteStateSpace, Excitation, Model, SimulationParams, Simulator, TestRecord,
};

pub fn five_dof() -> Model {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/models/five-dof.toml");
    Model::from_file(path).unwrap()
}

/// The 5-DOF model with accelerometers instead of displacement sensors (D nonzero).
pub fn five_dof_accelerometers() -> Model {
    let model = five_dof();
    let sensors = model
        .sensors()
        .iter()
        .map(|s| fdi_structure::Sensor {
            quantity: fdi_structure::Quantity::Acceleration,
            ..s.clone()
        })
        .collect();
    model.with_sensors(sensors).unwrap()
}

pub fn simulate(model: &Model, samples: usize, noise: f64, seed: u64, index: u64) -> TestRecord {
    let params = SimulationParams {
        dt: 0.02,
        samples,
        excitation: Excitation::WhiteNoise,
        noise_level: noise,
        seed,
    };
    Simulator::new(model, &[], params).unwrap().simulate(index)
}

pub fn record(test: &TestRecord) -> Record<'_> {
    Record::new(test.dt, test.inputs.as_ref(), test.outputs.as_ref()).unwrap()
}

/// A change to sample k of a record, for [`edit_samples`] to make at every sample.
pub type Edit = fn(&mut TestRecord, usize);

/// `test` with `edit(test, k)` applied at every sample k: a channel silenced, copied, scaled
/// or stuck, to see what the estimators make of it.
pub fn edit_samples(
    mut test: TestRecord,
    mut edit: impl FnMut(&mut TestRecord, usize),
) -> TestRecord {
    for k in 0..test.samples() {
        edit(&mut test, k);
    }
    test
}

/// A record of `test` with only its first `outputs` outputs: one that differs in its channels
/// from a record of the whole test.
pub fn first_outputs(test: &TestRecord, outputs: usize) -> Record<'_> {
    Record::new(
        test.dt,
        test.inputs.as_ref(),
        test.outputs.as_ref().subcols(0, outputs),
    )
    .unwrap()
}

/// Asserts that `err` finds the second record with `outputs` outputs where the first has 5 (3
/// inputs each): records that must share their channels do not.
pub fn assert_second_record_differs(err: EraError, outputs: usize) {
    assert!(
        matches!(err, EraError::RecordsDiffer { record: 2, channels: (3, o), first: (3, 5) } if o == outputs),
        "{err}"
    );
}

pub fn true_markov(model: &Model, count: usize) -> (DiscreteStateSpace, MarkovParameters) {
    let d = model.state_space().unwrap().discretize(0.02).unwrap();
    let blocks: Vec<Mat<f64>> = d.markov_parameters(count);
    (d, MarkovParameters::new(0.02, blocks).unwrap())
}

/// Exact damped frequencies of the model (Hz), ascending.
pub fn damped_frequencies(model: &Model) -> Vec<f64> {
    model.modal().unwrap().damped_frequencies_hz
}

pub const F_D_TABLE: [f64; 5] = include!("../../../../fixtures/reference/five-dof-damped-hz.json");
