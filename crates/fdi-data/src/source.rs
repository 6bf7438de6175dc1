//! Where test records come from.

use crate::TestRecord;
use crate::error::{DataError, Result};

/// Where test records come from: loaded one at a time, by index, so that a data set never
/// needs to be in memory at once.
pub trait RecordSource: Sync {
    /// Number of tests.
    fn len(&self) -> usize;
    /// True when there are no tests.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Test `index` (0-based).
    fn load(&self, index: usize) -> Result<TestRecord>;
    /// How test `index` is named in messages (1-based, or its file).
    fn name(&self, index: usize) -> String {
        format!("test {}", index + 1)
    }
}

impl RecordSource for [TestRecord] {
    fn len(&self) -> usize {
        <[TestRecord]>::len(self)
    }
    fn load(&self, index: usize) -> Result<TestRecord> {
        self.get(index).cloned().ok_or(DataError::NoTest {
            index,
            count: <[TestRecord]>::len(self),
        })
    }
}

impl RecordSource for Vec<TestRecord> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn load(&self, index: usize) -> Result<TestRecord> {
        self.as_slice().load(index)
    }
}
