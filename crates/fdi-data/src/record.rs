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

    /// True when some input is a single pulse and no input has more than one nonzero sample:
    /// an impulse test (which must then pulse every input, as the identification checks).
    pub fn is_impulse(&self) -> bool {
        let counts: Vec<usize> = (0..self.inputs.ncols())
            .map(|j| self.inputs.col(j).iter().filter(|x| **x != 0.0).count())
            .collect();
        counts.iter().all(|&c| c <= 1) && counts.contains(&1)
    }
}
