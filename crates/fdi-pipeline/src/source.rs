//! Simulated test records, and how progress is reported.

use fdi_data::{RecordSource, TestRecord};
use fdi_structure::Simulator;

/// Tests `first..first + count` of a simulator, generated when asked for.
#[derive(Debug, Clone, Copy)]
pub struct SimulatedSource<'a> {
    simulator: &'a Simulator,
    first: u64,
    count: usize,
}

impl<'a> SimulatedSource<'a> {
    /// Tests with random streams `first..first + count`.
    pub fn new(simulator: &'a Simulator, first: u64, count: usize) -> Self {
        Self {
            simulator,
            first,
            count,
        }
    }
}

impl RecordSource for SimulatedSource<'_> {
    fn len(&self) -> usize {
        self.count
    }
    fn load(&self, index: usize) -> fdi_data::Result<TestRecord> {
        Ok(self.simulator.simulate(self.first + index as u64))
    }
}

/// Progress notifications; the library itself prints nothing.
pub trait Progress: Sync {
    /// A stage with `total` steps begins.
    fn start(&self, _stage: &str, _total: usize) {}
    /// One step of the current stage is done (called from worker threads).
    fn advance(&self) {}
    /// The current stage is done.
    fn finish(&self) {}
}

/// No progress reporting.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
