//! The command line's own consistency: every subcommand in the help, one name and one value
//! name for each option wherever it appears.

use std::collections::BTreeMap;

use clap::{CommandFactory, Parser};

use crate::Cli;

#[test]
fn the_top_level_help_lists_every_subcommand() {
    let mut cli = Cli::command();
    let help = cli.render_help().to_string();
    let names: Vec<String> = Cli::command()
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    assert!(names.len() >= 8, "{names:?}");
    for name in &names {
        assert!(
            help.lines()
                .any(|l| l.trim_start().starts_with(name.as_str())),
            "{name} missing from:\n{help}"
        );
    }
    assert!(help.contains("modal") && help.contains("completions"));
}

#[test]
fn an_option_has_one_value_name_in_every_subcommand() {
    let cli = Cli::command();
    let mut seen: BTreeMap<String, (String, Vec<String>)> = BTreeMap::new();
    for sub in cli.get_subcommands() {
        for arg in sub.get_arguments() {
            let (Some(long), Some(values)) = (arg.get_long(), arg.get_value_names()) else {
                continue;
            };
            let values: Vec<String> = values.iter().map(ToString::to_string).collect();
            let here = sub.get_name().to_string();
            match seen.get(long) {
                Some((first, v)) => assert_eq!(
                    v, &values,
                    "--{long}: {values:?} in {here}, {v:?} in {first}"
                ),
                None => {
                    seen.insert(long.to_string(), (here, values));
                }
            }
        }
    }
    assert_eq!(seen["json"].1, ["FILE.json"]);
    assert_eq!(seen["inputs"].1, ["LIST"]);
}

#[test]
fn every_json_output_is_named_json_and_old_names_still_parse() {
    let cli = Cli::command();
    for name in ["baseline", "diagnose", "identify", "classify"] {
        let sub = cli.find_subcommand(name).unwrap();
        assert!(
            sub.get_arguments().any(|a| a.get_long() == Some("json")),
            "{name} has no --json"
        );
    }
    let parse = |args: &[&str]| {
        Cli::try_parse_from(std::iter::once("fdi").chain(args.iter().copied())).map(|_| ())
    };
    parse(&["baseline", "--healthy", "h", "--out", "b.json"]).unwrap();
    parse(&["baseline", "--healthy", "h", "--json", "b.json"]).unwrap();
    parse(&["classify", "--coefficients", "c.json", "--inputs", "3"]).unwrap();
    parse(&["classify", "--coefficients", "c.json", "--input-count", "3"]).unwrap();
    // The old spellings are accepted but not advertised.
    let baseline = cli
        .find_subcommand("baseline")
        .unwrap()
        .clone()
        .render_help();
    assert!(!baseline.to_string().contains("--out <"), "{baseline}");
}

#[test]
fn completions_are_generated_for_every_subcommand() {
    let mut script = Vec::new();
    clap_complete::generate(
        clap_complete::Shell::Bash,
        &mut Cli::command(),
        "fdi",
        &mut script,
    );
    let script = String::from_utf8(script).unwrap();
    for name in ["diagnose", "modal", "completions", "--input-count"] {
        assert!(script.contains(name), "{name}");
    }
}
