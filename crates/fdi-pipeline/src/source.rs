//! Where test records come from, and how progress is reported.

use fdi_structure::{Simulator, TestRecord};

/// Where test records come from: loaded one at a time, by index.
pub trait RecordSource: Sync {
    /// Number of tests.
    fn len(&self) -> usize;
    /// True when there are no tests.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Test `index` (0-based); an error message names what went wrong (and the file).
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String>;
    /// How test `index` is named in messages.
    fn name(&self, index: usize) -> String {
        format!("test {}", index + 1)
    }
}

impl RecordSource for [TestRecord] {
    fn len(&self) -> usize {
        <[TestRecord]>::len(self)
    }
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String> {
        self.get(index)
            .cloned()
            .ok_or_else(|| format!("no test {}", index + 1))
    }
}

impl RecordSource for Vec<TestRecord> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String> {
        self.as_slice().load(index)
    }
}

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
    fn load(&self, index: usize) -> std::result::Result<TestRecord, String> {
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
