//! Where the commands' test data come from: the options that say how to read test files of
//! any format, a directory of them, and the baseline file that remembers how they were read.

use std::io::{Read as _, Write as _};
use std::path::Path;

use anyhow::{Context, Result, bail};
use clap::Args;
use fdi_data::{DataDirectory, Delimiter, Format, ReadOptions, RecordSource, TestRecord};

/// How test files are read, shared by every command that reads them.
#[derive(Debug, Args)]
pub struct ReadArgs {
    /// Input channels, comma-separated, in input order: column names in text files (default
    /// u1, u2, ...), node and direction such as 1+Z in Universal Files (default: the
    /// excitation forces), array names in .npz/.mat (default: u), column numbers from 1 in .npy.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    inputs: Option<Vec<String>>,
    /// Output channels, in the same words (defaults y1, y2, ...; the other time responses; y;
    /// the other columns). Sensor numbers in every result are positions in this list.
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    outputs: Option<Vec<String>>,
    /// Sample rate (Hz) of files without a time column or interval (text without `time`,
    /// .npy, .npz/.mat without `dt` or `t`); where a file has one, the two must agree.
    #[arg(long, value_name = "HZ", conflicts_with = "dt")]
    sample_rate: Option<f64>,
    /// The sample interval (s) instead of --sample-rate.
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    /// Delimiter of text files: comma, semicolon, tab or whitespace. Default: the one that
    /// splits the header line. With any but comma, a decimal comma is read (1,5 is 1.5).
    #[arg(long, value_name = "DELIMITER")]
    delimiter: Option<Delimiter>,
    /// Lines of text files to skip before the header line (a logger's preamble).
    #[arg(long, value_name = "N", default_value_t = 0)]
    skip_rows: usize,
}

impl ReadArgs {
    /// The read options, the sample rate turned into an interval.
    pub fn options(&self) -> Result<ReadOptions> {
        let dt = match (self.sample_rate, self.dt) {
            (Some(rate), _) if !(rate.is_finite() && rate > 0.0) => {
                bail!("--sample-rate must be a positive number of hertz, not {rate}")
            }
            (Some(rate), _) => Some(1.0 / rate),
            (None, dt) => dt,
        };
        let options = ReadOptions {
            columns: fdi_data::Columns {
                inputs: self.inputs.clone(),
                outputs: self.outputs.clone(),
            },
            dt,
            delimiter: self.delimiter,
            skip_rows: self.skip_rows,
        };
        options.check().context("--dt")?;
        Ok(options)
    }
}

/// The test files of `dir`, saying how many hidden ones were skipped and, for Universal
/// Files, the channels and units the first one holds.
pub fn open(dir: &Path, options: &ReadOptions) -> Result<DataDirectory> {
    let source = DataDirectory::open(dir, options.clone())?;
    let hidden = source.hidden_skipped();
    if hidden > 0 {
        eprintln!(
            "note: {hidden} hidden test file{} skipped in {} (names starting with '.', such as \
             macOS ._ files)",
            if hidden == 1 { " was" } else { "s were" },
            dir.display()
        );
    }
    if source.formats().contains(&Format::Uff) {
        describe_uff_channels(&source)?;
    }
    Ok(source)
}

/// Prints the channels of the first Universal File of `source`: node and direction, what each
/// measures and its units, as the file's header gives them.
fn describe_uff_channels(source: &DataDirectory) -> Result<()> {
    let Some(first) = (0..source.len()).find(|&k| source.format(k) == Some(Format::Uff)) else {
        return Ok(());
    };
    let (_, info) = source.load_with_info(first)?;
    let Some(info) = info else { return Ok(()) };
    let describe = |c: &fdi_data::UffChannel| {
        let what = c.ordinate.data_type_name().unwrap_or("data type unknown");
        let units = c.ordinate.units.as_deref().unwrap_or("no units given");
        format!("{} ({what}, {units})", c.dof)
    };
    let list = |it: Vec<String>| it.join(", ");
    eprintln!(
        "channels of {}: inputs {}; outputs {}",
        source.name(first),
        list(info.inputs().map(describe).collect()),
        list(info.outputs().map(describe).collect())
    );
    Ok(())
}

/// Reads one test record from `path`, or from standard input for `-` (its format told by its
/// first bytes: a binary signature, a Universal File's `-1` line, else delimited text).
pub fn read_record(path: &Path, options: &ReadOptions) -> Result<TestRecord> {
    if !crate::output::is_std(path) {
        return Ok(fdi_data::read_file(path, options, 0)?);
    }
    let mut bytes = Vec::new();
    std::io::stdin()
        .read_to_end(&mut bytes)
        .context("cannot read standard input")?;
    let uff = bytes
        .split(|b| *b == b'\n')
        .map(|l| l.trim_ascii())
        .find(|l| !l.is_empty())
        .is_some_and(|l| l == b"-1");
    let staged = Staged::new(if uff { "uff" } else { "csv" }, &bytes)?;
    fdi_data::read_file(&staged.path, options, 0).map_err(|e| {
        // The staging file is an implementation detail: errors name standard input.
        let text = e.to_string();
        anyhow::anyhow!(text.replace(&staged.path.display().to_string(), "standard input"))
    })
}

/// Standard input staged in a private temporary file for the format readers, removed when
/// dropped.
struct Staged {
    path: std::path::PathBuf,
}

impl Staged {
    fn new(extension: &str, bytes: &[u8]) -> Result<Self> {
        let path =
            std::env::temp_dir().join(format!("fdi-stdin-{}.{extension}", std::process::id()));
        let failed = |path: &Path| format!("cannot stage standard input in {}", path.display());
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .with_context(|| failed(&path))?;
        // From here the file is ours, and removed however the rest goes.
        let staged = Self { path };
        file.write_all(bytes)
            .with_context(|| failed(&staged.path))?;
        Ok(staged)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

pub use fdi_pipeline::BaselineFile;

/// Reads and checks a baseline file (`-`: standard input).
pub fn load_baseline(path: &Path) -> Result<BaselineFile> {
    let text = crate::output::read_text(path)?;
    Ok(BaselineFile::from_json(&text, &path.display().to_string())?)
}

/// Refuses current tests read otherwise than the baseline's healthy ones were.
pub fn check_same_reading(path: &Path, file: &BaselineFile, options: &ReadOptions) -> Result<()> {
    if file.reading.columns != options.columns {
        bail!(
            "the baseline {} was built from {}, not {}; give the same --inputs and --outputs, \
             or build a new baseline",
            path.display(),
            file.reading.columns,
            options.columns
        );
    }
    Ok(())
}
