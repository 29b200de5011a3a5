//! `qmep figure scorecard --out DIR [--variants …]`: the paper's claims scored on one ensemble
//! per model variant (docs/scorecard.md), written as `scorecard.json` and `scorecard.md` after
//! every variant, each variant's run resumable from its journal like any figure.

use serde_json::json;

use super::CliError;
use super::figure::{FigureArgs, config_for, figure_error, parse_variant};
use crate::ensemble::Progress;
use crate::io::Interrupt;
use crate::report::figures::scorecard::{self, AMPS};
use crate::report::run::FigureRun;
use crate::report::{ensure_dir, write_atomic, write_json};

/// Glasses when `--realizations` is not given (`--quick`: 64).
const DEFAULT_REALIZATIONS: usize = 200;

/// Runs `qmep figure scorecard`.
pub(super) fn run(
    args: &FigureArgs,
    progress: &dyn Progress,
    stop: &Interrupt,
) -> Result<(), CliError> {
    if args.shard.is_some() {
        return Err(CliError::input(
            "--shard: the scorecard runs whole ensembles (give --realizations instead)",
        ));
    }
    ensure_dir(&args.out).map_err(CliError::input)?;
    let specs: Vec<String> = match &args.variants {
        Some(v) => v
            .split(';')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect(),
        None => vec![String::new()],
    };
    // Every variant is parsed before the first one runs, so a typo fails at once.
    let models = specs
        .iter()
        .map(|s| parse_variant(&args.model, s))
        .collect::<Result<Vec<_>, _>>()?;
    let mut rows = Vec::new();
    let mut js = Vec::new();
    for (spec, model) in specs.iter().zip(models) {
        let mut a = args.clone();
        a.model = model;
        a.amps = Some(args.amps.clone().unwrap_or_else(|| AMPS.to_vec()));
        a.realizations =
            Some(
                args.realizations
                    .unwrap_or(if args.quick { 64 } else { DEFAULT_REALIZATIONS }),
            );
        let mut cfg = config_for(&a, &[])?;
        cfg.needs = scorecard::needs();
        let name = if spec.is_empty() {
            "as given".to_string()
        } else {
            spec.clone()
        };
        errln!(
            "scorecard variant {name}: {} realizations, {} cycles, {} amplitudes",
            cfg.realizations,
            cfg.cycles,
            cfg.amps.len()
        );
        let cpu0 = cpu_seconds();
        let (o, journal) = FigureRun {
            names: Vec::new(),
            label: "scorecard".into(),
            config: cfg,
            shard: None,
            out: args.out.clone(),
            fresh: args.fresh,
        }
        .ensemble(progress, stop, &|m| errln!("{m}"))
        .map_err(figure_error)?;
        let claims = scorecard::score(&o);
        let cpu = cpu_seconds() - cpu0;
        let (p, n) = scorecard::tally(&claims);
        errln!("{name}: {p} of {n} claims pass");
        js.push(scorecard::json_one(&name, &o, &claims, cpu));
        rows.push((name, o, claims));
        // Written after every variant, so a long sweep leaves its finished rows behind.
        let mut md = String::from(
            "# Scorecard (docs/scorecard.md)\n\n\
             Written by `qmep figure scorecard`. ✓ pass, ✗ fail, · not measured.\n\n",
        );
        let summary: Vec<(String, Vec<scorecard::Claim>)> = rows
            .iter()
            .map(|(n, _, c)| (n.clone(), c.clone()))
            .collect();
        md.push_str(&scorecard::markdown_summary(&summary));
        for (n, o, c) in &rows {
            md.push('\n');
            md.push_str(&scorecard::markdown_one(n, o, c));
        }
        let e = |e: crate::report::WriteError| CliError::run(e.to_string());
        write_json(
            &args.out.join("scorecard.json"),
            &json!({"rules": "docs/scorecard.md", "variants": js}),
        )
        .map_err(e)?;
        write_atomic(&args.out.join("scorecard.md"), md.as_bytes()).map_err(e)?;
        journal.remove().map_err(CliError::run)?;
    }
    let summary: Vec<(String, Vec<scorecard::Claim>)> =
        rows.into_iter().map(|(n, _, c)| (n, c)).collect();
    outln!("{}", scorecard::markdown_summary(&summary).trim_end());
    Ok(())
}

/// CPU seconds of this process so far (user + system, all threads), from /proc; 0 where that
/// is not readable.
fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the command name (which is in parentheses and may hold spaces).
    let Some(rest) = s.rsplit_once(')').map(|p| p.1) else {
        return 0.0;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    // utime and stime are fields 14 and 15 of stat, 12 and 13 after the name.
    (ticks(11) + ticks(12)) / 100.0
}
