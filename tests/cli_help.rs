//! `--help` of every command that builds a sample lists the values of every model option, in
//! the model's own words (each type's `Words::CHOICES`, the words its `FromStr` reads).

use qmep::model::{
    AvalancheRule, Bulk, Choice, Discretization, PrepChoice, Preset, Strength, Words,
};

use crate::common::command;

#[test]
fn help_lists_the_choices_of_every_model_option() {
    let options: [(&str, &[Choice]); 6] = [
        ("--preset", Preset::CHOICES),
        ("--strength", Strength::CHOICES),
        ("--discretization", Discretization::CHOICES),
        ("--bulk", Bulk::CHOICES),
        ("--rule", AvalancheRule::CHOICES),
        ("--prep", PrepChoice::CHOICES),
    ];
    for sub in ["train", "state", "figure", "graph"] {
        let out = command().args([sub, "--help"]).output().expect("qmep runs");
        assert!(out.status.success(), "qmep {sub} --help");
        let help = String::from_utf8(out.stdout).unwrap();
        for (flag, choices) in options {
            // The flag's own paragraph: from its line to the next flag.
            let at = help
                .find(&format!("{flag} <"))
                .unwrap_or_else(|| panic!("qmep {sub} --help has no {flag}"));
            let para = &help[at..];
            let end = para[2..].find("\n      --").map_or(para.len(), |k| k + 2);
            for c in choices {
                assert!(
                    para[..end].contains(&format!("- {}:", c.word)),
                    "qmep {sub} --help: {flag} does not list {}:\n{}",
                    c.word,
                    &para[..end]
                );
            }
        }
    }
}
