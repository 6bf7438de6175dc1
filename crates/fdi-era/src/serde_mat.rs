//! Serde support for faer matrices (faer 0.24 has no serde feature): a matrix is written as
//! row-major nested arrays, `[[a11, a12], [a21, a22]]`.
//!
//! Use with `#[serde(with = "fdi_era::serde_mat")]` on a `Mat<f64>` field, or
//! `fdi_era::serde_mat::vec` on a `Vec<Mat<f64>>`.

use faer::Mat;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Row-major nested arrays of a matrix.
pub fn to_rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// A matrix from row-major nested arrays; every row must have the same length.
pub fn from_rows(rows: &[Vec<f64>]) -> Result<Mat<f64>, String> {
    let ncols = rows.first().map_or(0, Vec::len);
    if let Some(i) = rows.iter().position(|r| r.len() != ncols) {
        return Err(format!(
            "matrix row {} has {} entries, expected {ncols}",
            i + 1,
            rows[i].len()
        ));
    }
    Ok(Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
}

/// Serialises a matrix as nested arrays.
pub fn serialize<S: Serializer>(m: &Mat<f64>, s: S) -> Result<S::Ok, S::Error> {
    to_rows(m).serialize(s)
}

/// Deserialises a matrix from nested arrays.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Mat<f64>, D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    from_rows(&rows).map_err(D::Error::custom)
}

/// The same for a list of matrices.
pub mod vec {
    use super::*;

    /// Serialises a list of matrices.
    pub fn serialize<S: Serializer>(ms: &[Mat<f64>], s: S) -> Result<S::Ok, S::Error> {
        ms.iter().map(to_rows).collect::<Vec<_>>().serialize(s)
    }

    /// Deserialises a list of matrices.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Mat<f64>>, D::Error> {
        let all = Vec::<Vec<Vec<f64>>>::deserialize(d)?;
        all.iter()
            .map(|rows| from_rows(rows).map_err(D::Error::custom))
            .collect()
    }
}
