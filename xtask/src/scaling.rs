//! `cargo xtask bench-scaling`: how each stage's cost grows with the number of sensors m, the
//! model order n, the number of realizations N and the record length L.
//!
//! One factor varies at a time around a base point (m = 16, n = 20, N = 50, L = 4000, two
//! inputs). Each point runs `fdi-pipeline` itself (a baseline of N healthy tests, then a
//! diagnosis of N current ones) on one thread, with records of a random system simulated when
//! the pipeline asks for them, in a fresh process (`cargo xtask bench-scaling-point m n N L`)
//! so that its peak resident memory (VmHWM) can be read. Stage times come from the pipeline's
//! progress callbacks (Markov parameters, less the simulation of the records, which the record
//! source times as it runs;
//! ERA; alignment with modes; statistics), median of three runs; the total excludes the
//! simulation. The task prints a table, the fitted
//! growth exponents (least squares of log time on log size) and writes docs/scaling.svg.

use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use faer::Mat;
use std::sync::Mutex;

use fdi_data::{RecordSource, TestRecord};
use fdi_era::Realization;
use fdi_pipeline::{Pipeline, PipelineConfig, Progress};
use plotters::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, Uniform};

use crate::workspace_root;

const INPUTS: usize = 2;
const BASE: [usize; 4] = [16, 20, 50, 4000];
const STAGES: [&str; 5] = ["markov", "era", "align", "statistics", "total"];

/// A sweep: its variable's name and, per value, the stage times.
type Curve = (String, Vec<(f64, [f64; 5])>);

/// A random stable discrete system of order n with well-separated lightly damped poles.
fn system(n: usize, m: usize, seed: u64) -> Result<Realization> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let uniform = Uniform::new(0.0f64, 1.0).map_err(|e| anyhow::anyhow!("{e}"))?;
    let u: Vec<f64> = (0..4096).map(|_| uniform.sample(&mut rng)).collect();
    let mut r = fdi_era::internals::random_stable_system(n, INPUTS, m, &u)?;
    // Radii 0.5-0.95 decay within a few samples; pull them towards the unit circle so that the
    // records look structural (slowly decaying) without changing the frequencies.
    let evals =
        r.a.eigenvalues()
            .map_err(|_| anyhow::anyhow!("eigenvalues"))?;
    let max = evals.iter().map(|z| z.norm()).fold(0.0f64, f64::max);
    r.a = (0.99 / max) * &r.a;
    r.d = Mat::zeros(m, INPUTS);
    Ok(r)
}

/// Tests of a system, simulated when the pipeline asks for them (nothing is kept).
struct Synthetic {
    system: fdi_structure::DiscreteStateSpace,
    samples: usize,
    seed: u64,
    /// Time spent simulating inside `load` (s), so that it can be taken out of the Markov stage.
    spent: Mutex<f64>,
}

impl RecordSource for Synthetic {
    fn len(&self) -> usize {
        usize::MAX
    }

    fn load(&self, index: usize) -> fdi_data::Result<TestRecord> {
        let clock = Instant::now();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index as u64);
        let u = Mat::from_fn(self.samples, INPUTS, |_, _| {
            let v: f64 = StandardNormal.sample(&mut rng);
            v
        });
        let mut y = self.system.simulate(u.as_ref());
        for i in 0..y.ncols() {
            let rms = fdi_structure::rms(y.as_ref(), i);
            for t in 0..self.samples {
                let e: f64 = StandardNormal.sample(&mut rng);
                y[(t, i)] += 0.05 * rms * e;
            }
        }
        if let Ok(mut spent) = self.spent.lock() {
            *spent += clock.elapsed().as_secs_f64();
        }
        Ok(TestRecord {
            index: index as u64,
            dt: 0.01,
            inputs: u,
            outputs: y,
        })
    }
}

/// The first `count` tests of a source.
struct Take<'a>(&'a Synthetic, usize);

impl RecordSource for Take<'_> {
    fn len(&self) -> usize {
        self.1
    }
    fn load(&self, index: usize) -> fdi_data::Result<TestRecord> {
        self.0.load(index)
    }
}

/// Adds up the time spent in each kind of pipeline stage.
#[derive(Default)]
struct StageClock {
    open: Mutex<Option<(usize, Instant)>>,
    totals: Mutex<[f64; 4]>,
}

impl Progress for StageClock {
    fn start(&self, stage: &str, _total: usize) {
        let kind = if stage.contains("Markov") {
            0
        } else if stage.contains("ERA") {
            1
        } else if stage.contains("alignment") {
            2
        } else {
            3
        };
        if let Ok(mut open) = self.open.lock() {
            *open = Some((kind, Instant::now()));
        }
    }

    fn finish(&self) {
        if let (Ok(mut open), Ok(mut totals)) = (self.open.lock(), self.totals.lock())
            && let Some((kind, since)) = open.take()
        {
            totals[kind] += since.elapsed().as_secs_f64();
        }
    }
}

/// Times of the stages (s) for one point, and the peak memory (MB).
fn measure(m: usize, n: usize, count: usize, samples: usize) -> Result<([f64; 5], f64)> {
    let sys = system(n, m, 7)?;
    let system = fdi_structure::DiscreteStateSpace {
        a: sys.a,
        b: sys.b,
        c: sys.c,
        d: sys.d,
        dt: 0.01,
    };
    let blocks = (n.div_ceil(INPUTS) + 10).max(20);
    let mut config = PipelineConfig::default();
    config.identification.alpha = Some(blocks);
    config.identification.beta = Some(blocks);
    config.identification.order = Some(n);
    let pipeline = Pipeline::new(config)?;
    let mut runs: Vec<[f64; 5]> = Vec::new();
    for repeat in 0..3u64 {
        let healthy = Synthetic {
            system: system.clone(),
            samples,
            seed: 11 + 100 * repeat,
            spent: Mutex::new(0.0),
        };
        let current = Synthetic {
            system: system.clone(),
            samples,
            seed: 12 + 100 * repeat,
            spent: Mutex::new(0.0),
        };
        let clock = StageClock::default();
        let start = Instant::now();
        let baseline = pipeline.baseline(&Take(&healthy, count), &clock)?;
        pipeline.diagnose(&baseline, &Take(&current, count), &clock)?;
        let simulation = [&healthy, &current]
            .iter()
            .map(|s| s.spent.lock().map_or(0.0, |v| *v))
            .sum::<f64>();
        let total = start.elapsed().as_secs_f64() - simulation;
        let t = clock.totals.lock().map(|t| *t).unwrap_or([0.0; 4]);
        let markov = (t[0] - simulation).max(0.0);
        runs.push([markov, t[1], t[2], t[3], total]);
    }
    let mut median = [0.0; 5];
    for (s, m) in median.iter_mut().enumerate() {
        let mut v: Vec<f64> = runs.iter().map(|r| r[s]).collect();
        v.sort_by(f64::total_cmp);
        *m = v[v.len() / 2];
    }
    Ok((median, peak_memory_mb()))
}

/// Peak resident set size of this process (VmHWM), MB.
pub(crate) fn peak_memory_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb / 1024.0)
}

/// `bench-scaling-point m n N L`: one point, printed as a line of numbers.
pub fn point(sizes: &[usize]) -> Result<()> {
    let [m, n, count, samples] = sizes[..] else {
        bail!("usage: bench-scaling-point M N REALIZATIONS SAMPLES");
    };
    let (t, mem) = measure(m, n, count, samples)?;
    println!("{} {} {} {} {} {}", t[0], t[1], t[2], t[3], t[4], mem);
    Ok(())
}

fn run_point(exe: &Path, sizes: [usize; 4]) -> Result<([f64; 5], f64)> {
    let out = Command::new(exe)
        .arg("bench-scaling-point")
        .args(sizes.iter().map(|s| s.to_string()))
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .context("cannot run a sweep point")?;
    if !out.status.success() {
        bail!(
            "sweep point {sizes:?} failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let v: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()?;
    Ok(([v[0], v[1], v[2], v[3], v[4]], v[5]))
}

/// Least-squares slope of log y on log x.
fn exponent(points: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(_, y)| *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = pts.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    if sxx > 0.0 { sxy / sxx } else { 0.0 }
}

pub fn run() -> Result<()> {
    let exe = std::env::current_exe()?;
    let sweeps: [(&str, usize, Vec<usize>); 4] = [
        ("sensors m", 0, vec![4, 8, 16, 32, 64]),
        ("order n", 1, vec![10, 20, 40, 80]),
        ("realizations N", 2, vec![20, 50, 100, 200, 400]),
        ("samples L", 3, vec![1000, 2000, 4000, 8000, 16000, 32000]),
    ];
    let mut report = String::new();
    let _ = writeln!(
        report,
        "base point: m = {}, n = {}, N = {}, L = {}, {INPUTS} inputs; one thread; fdi-pipeline baseline of N + diagnosis of N;",
        BASE[0], BASE[1], BASE[2], BASE[3]
    );
    let _ = writeln!(
        report,
        "stage times are totals over the 2N realizations (s), median of 3; records simulated on demand, simulation excluded"
    );
    let mut curves: Vec<Curve> = Vec::new();
    let mut exponents = Vec::new();
    for (name, slot, values) in &sweeps {
        let _ = writeln!(
            report,
            "\n{name:>15} {:>10} {:>10} {:>10} {:>11} {:>10} {:>12}",
            "markov", "era", "align", "statistics", "total", "peak MB"
        );
        let mut curve = Vec::new();
        for &v in values {
            let mut sizes = BASE;
            sizes[*slot] = v;
            let (t, mem) = run_point(&exe, sizes)?;
            let _ = writeln!(
                report,
                "{v:>15} {:>10.4} {:>10.4} {:>10.4} {:>11.4} {:>10.4} {:>12.1}",
                t[0], t[1], t[2], t[3], t[4], mem
            );
            curve.push((v as f64, t));
        }
        let fitted: Vec<f64> = (0..5)
            .map(|s| exponent(&curve.iter().map(|(x, t)| (*x, t[s])).collect::<Vec<_>>()))
            .collect();
        let _ = writeln!(
            report,
            "{:>15} {:>10.2} {:>10.2} {:>10.2} {:>11.2} {:>10.2}",
            "exponent", fitted[0], fitted[1], fitted[2], fitted[3], fitted[4]
        );
        exponents.push((name.to_string(), fitted));
        curves.push((name.to_string(), curve));
    }
    print!("{report}");
    let dir = workspace_root().join("target/bench-scaling");
    std::fs::create_dir_all(&dir)?;
    std::fs::write(dir.join("report.txt"), &report)?;
    let svg = plot(&curves)?;
    let path = workspace_root().join("docs/scaling.svg");
    std::fs::write(&path, svg)?;
    println!("\nplot written to {}", path.display());
    Ok(())
}

fn plot(curves: &[Curve]) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
        let colors = [
            RGBColor(31, 119, 180),
            RGBColor(255, 127, 14),
            RGBColor(44, 160, 44),
            RGBColor(214, 39, 40),
            BLACK,
        ];
        for (panel, (name, curve)) in root.split_evenly((2, 2)).iter().zip(curves) {
            let xs: Vec<f64> = curve.iter().map(|p| p.0).collect();
            let ys: Vec<f64> = curve
                .iter()
                .flat_map(|p| p.1)
                .filter(|v| *v > 0.0)
                .collect();
            let (x0, x1) = (xs[0] / 1.3, xs[xs.len() - 1] * 1.3);
            let (y0, y1) = (
                ys.iter().cloned().fold(f64::INFINITY, f64::min) / 2.0,
                ys.iter().cloned().fold(0.0, f64::max) * 2.0,
            );
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("time against {name}"), ("sans-serif", 16))
                .margin(10)
                .x_label_area_size(32)
                .y_label_area_size(58)
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            chart
                .configure_mesh()
                .x_desc(name.as_str())
                .y_desc("seconds")
                .x_labels(5)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
            for (s, stage) in STAGES.iter().enumerate() {
                let color = colors[s];
                chart
                    .draw_series(LineSeries::new(
                        curve.iter().map(|(x, t)| (*x, t[s].max(y0))),
                        color.stroke_width(2),
                    ))
                    .map_err(|e| anyhow::anyhow!("{e:?}"))?
                    .label(*stage)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(|e| anyhow::anyhow!("{e:?}"))?;
        }
        root.present().map_err(|e| anyhow::anyhow!("{e:?}"))?;
    }
    Ok(svg)
}
