//! The test record: what one vibration test recorded.

use faer::Mat;

/// One test: the recorded commands and the measured outputs, sampled uniformly.
#[derive(Debug, Clone)]
pub struct TestRecord {
    /// Index of the test (its position in a data set, or the random stream a simulated test
    /// was drawn from).
    pub index: u64,
    /// Sample interval (s).
    pub dt: f64,
    /// Recorded commands, samples x actuators.
    pub inputs: Mat<f64>,
    /// Measured outputs, samples x sensors.
    pub outputs: Mat<f64>,
}

impl TestRecord {
    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.outputs.nrows()
    }
}
