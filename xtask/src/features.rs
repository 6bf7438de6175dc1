//! `cargo xtask features`: the main command, the test suite and the walk-through's `fdi` build
//! every dependency they share with the same features, so that none is built twice (see
//! "Feature unification" in the workspace Cargo.toml).

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::workspace_root;

/// Package ("name vX.Y.Z") to the feature sets it is built with in one build.
type Features = BTreeMap<String, BTreeSet<String>>;

/// The builds compared: `cargo xtask` (dev), `cargo run -p fdi-cli`, and `cargo test
/// --workspace`, whose dev-dependencies turn features on.
const BUILDS: [(&str, &[&str]); 3] = [
    ("cargo xtask", &["-p", "xtask", "-e", "normal,build"]),
    (
        "cargo run -p fdi-cli",
        &["-p", "fdi-cli", "-e", "normal,build"],
    ),
    (
        "cargo test --workspace",
        &["--workspace", "-e", "normal,build,dev"],
    ),
];

/// Fails, naming each package and its features, when a dependency the builds share is built
/// with other features in one of them.
pub fn run() -> Result<()> {
    let graphs = BUILDS
        .iter()
        .map(|(name, args)| Ok((*name, features(args)?)))
        .collect::<Result<Vec<_>>>()?;
    let (test_name, test) = &graphs[graphs.len() - 1];
    let mut differ = Vec::new();
    for (name, graph) in &graphs[..graphs.len() - 1] {
        for (package, sets) in graph {
            if let Some(other) = test.get(package)
                && other != sets
            {
                differ.push(format!(
                    "{package}: {name} builds it with {sets:?}, {test_name} with {other:?}"
                ));
            }
        }
    }
    if differ.is_empty() {
        println!(
            "every dependency shared by {} is built with the same features",
            BUILDS.map(|b| b.0).join(", ")
        );
        return Ok(());
    }
    bail!(
        "dependencies built twice, with other features:\n  {}\nname them with those features \
         in the binaries (\"Feature unification\" in Cargo.toml)",
        differ.join("\n  ")
    )
}

/// The packages of one build and their features, from `cargo tree`.
fn features(args: &[&str]) -> Result<Features> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = Command::new(cargo)
        .arg("tree")
        .args(args)
        .args(["--prefix", "none", "--format", "{p}|{f}"])
        .current_dir(workspace_root())
        .output()
        .context("cannot run cargo tree")?;
    if !out.status.success() {
        bail!(
            "cargo tree {} failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(parse(&String::from_utf8_lossy(&out.stdout)))
}

/// Lines "name vX.Y.Z (path) (*)|feature,feature": the workspace's own packages are left out
/// (their features are the command line's).
fn parse(text: &str) -> Features {
    let mut out = Features::new();
    for line in text.lines() {
        let Some((package, features)) = line.split_once('|') else {
            continue;
        };
        if package.contains(" (/") {
            continue;
        }
        let mut words = package.split_whitespace();
        let (Some(name), Some(version)) = (words.next(), words.next()) else {
            continue;
        };
        // cargo tree marks a package it has shown before with " (*)" at the end of the line.
        let features = features.trim().trim_end_matches("(*)").trim_end();
        out.entry(format!("{name} {version}"))
            .or_default()
            .insert(features.to_string());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::parse;

    #[test]
    fn lines_give_each_package_its_feature_sets_without_the_workspace() {
        let text = "xtask v0.1.0 (/w/xtask)|\nserde v1.0.230|alloc,derive,std\n\
                    serde v1.0.230|alloc,derive,std (*)\nsyn v2.0.1 (proc-macro)|full\n\
                    syn v2.0.1|default\nfdi-era v0.1.0 (/w/crates/fdi-era) (*)|default\n";
        let f = parse(text);
        assert_eq!(f.len(), 2);
        assert_eq!(f["serde v1.0.230"].len(), 1);
        assert!(f["serde v1.0.230"].contains("alloc,derive,std"));
        assert_eq!(f["syn v2.0.1"].len(), 2);
    }
}
