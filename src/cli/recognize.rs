//! `cgda recognize`: which action a demonstration is, by DTW.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;

use cgda::recognize::{
    Action, Confusion, DemonstrationSet, Options, Recognition, Recognizer, Scale, Scaling,
};
use cgda::series::{self, Column, ReadOptions, TimeSeries, Units};

#[derive(Args)]
pub(crate) struct RecognizeArgs {
    /// Demonstrations to recognize (CSV or YARP logs); with
    /// --leave-one-out, directories: one per action, named by the
    /// directory, every file in it (but `.json` sidecars and hidden files) a
    /// repetition.
    #[arg(required = true, value_name = "QUERY|DIR")]
    pub(crate) inputs: Vec<PathBuf>,
    /// An action to compare with: `NAME=FILE`, FILE a generalized
    /// trajectory (`cgda generalize`'s CSV), or a directory whose every
    /// `*.csv` is one, named by its file stem. Repeat for each action.
    #[arg(long = "action", value_name = "NAME=FILE|DIR")]
    pub(crate) actions: Vec<String>,
    /// Evaluate recognition over demonstration sets instead: generalize
    /// each action without one repetition, recognize that repetition, and
    /// print the confusion matrix.
    #[arg(long, conflicts_with = "actions")]
    pub(crate) leave_one_out: bool,
    /// Feature columns of the queries and demonstrations to keep, by name
    /// or 0-based index, comma-separated. Default: all.
    #[arg(long)]
    pub(crate) columns: Option<String>,
    /// Names for the value columns of YARP logs, comma-separated.
    #[arg(long, value_delimiter = ',')]
    pub(crate) names: Option<Vec<String>>,
    /// Convert columns on read to these units, by their name's suffix (as
    /// `cgda generalize --units`).
    #[arg(long)]
    pub(crate) units: Option<String>,
    /// Samples each trajectory is resampled to over rescaled time [0, 1].
    #[arg(long, default_value_t = cgda::recognize::DEFAULT_SAMPLES)]
    pub(crate) samples: usize,
    /// Sakoe-Chiba band: how far the DTW may warp, as a fraction of the
    /// rescaled duration (0 to 1). Default: no band, as the paper's DTW.
    #[arg(long, value_name = "FRACTION")]
    pub(crate) window: Option<f64>,
    /// How features are put on comparable scales: `unit` (the columns
    /// sharing a unit share one scale, their spread over every action's
    /// trajectory), `feature` (one scale per column, likewise), `raw` (none,
    /// each in its own unit).
    #[arg(long, default_value = "unit")]
    pub(crate) scaling: String,
    /// With --leave-one-out: temporal interval of the generalizations,
    /// seconds of the mean duration.
    #[arg(long, default_value_t = 1.0)]
    pub(crate) interval: f64,
    /// Print the results as JSON (for tools) instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

struct Reader {
    options: ReadOptions,
    columns: Option<Vec<Column>>,
    units: Option<Units>,
}

impl Reader {
    fn read(&self, path: &Path, select: bool) -> Result<TimeSeries> {
        let mut s = series::read(path, &self.options)?;
        if let Some(units) = &self.units {
            s = units.convert(&s)?;
        }
        Ok(match (&self.columns, select) {
            (Some(c), true) => s.select(c)?,
            _ => s,
        })
    }
}

fn scaling(name: &str) -> Result<Scaling> {
    Scaling::ALL
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
        .with_context(|| {
            format!(
                "--scaling: no scaling `{name}`; available: {}",
                Scaling::ALL
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
}

/// The files of a directory, sorted by name: every regular file but
/// hidden ones and those ending in `extension`-less sidecars (`.json`),
/// or only those ending in `only`.
fn files(dir: &Path, only: Option<&str>) -> Result<Vec<PathBuf>> {
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("{}: cannot list it", dir.display()))?;
    let mut out = Vec::new();
    for entry in entries {
        let path = entry
            .with_context(|| format!("{}: cannot list it", dir.display()))?
            .path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
        let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
        let wanted = match only {
            Some(only) => ext.as_deref() == Some(only),
            None => ext.as_deref() != Some("json"),
        };
        if path.is_file() && wanted && !name.is_some_and(|n| n.starts_with('.')) {
            out.push(path);
        }
    }
    out.sort();
    Ok(out)
}

fn name_of(path: &Path) -> String {
    path.file_stem().or_else(|| path.file_name()).map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

fn actions(args: &RecognizeArgs, reader: &Reader) -> Result<Vec<Action>> {
    if args.actions.is_empty() {
        bail!(
            "no action to compare with: give --action NAME=FILE (or a directory of generalizations) for each, or --leave-one-out with directories of demonstrations"
        );
    }
    let mut out = Vec::new();
    for spec in &args.actions {
        let as_path = Path::new(spec);
        if as_path.is_dir() {
            let found = files(as_path, Some("csv"))?;
            if found.is_empty() {
                bail!("--action {spec}: the directory holds no `*.csv` generalization");
            }
            for path in found {
                out.push(Action {
                    name: name_of(&path),
                    trajectory: reader
                        .read(&path, false)
                        .with_context(|| format!("--action {spec}"))?,
                });
            }
            continue;
        }
        let Some((name, file)) = spec
            .split_once('=')
            .filter(|(n, f)| !n.is_empty() && !f.is_empty())
        else {
            bail!(
                "--action {spec}: expected NAME=FILE (a generalized trajectory) or a directory of them"
            );
        };
        out.push(Action {
            name: name.to_owned(),
            trajectory: reader
                .read(Path::new(file), false)
                .with_context(|| format!("--action {spec}"))?,
        });
    }
    Ok(out)
}

pub(crate) fn run(args: &RecognizeArgs) -> Result<()> {
    let options = Options {
        samples: args.samples,
        window: args.window,
        scaling: scaling(&args.scaling)?,
    };
    let reader = Reader {
        options: ReadOptions {
            names: args.names.clone(),
        },
        columns: args.columns.as_deref().map(Column::parse_list),
        units: args.units.as_deref().map(Units::parse).transpose()?,
    };
    if args.leave_one_out {
        return leave_one_out(args, &reader, &options);
    }
    let actions = actions(args, &reader)?;
    let recognizer = Recognizer::new(&actions, &options)?;
    let recognitions = args
        .inputs
        .iter()
        .map(|path| {
            recognizer
                .recognize(&reader.read(path, true)?)
                .map_err(Into::into)
        })
        .collect::<Result<Vec<_>>>()?;
    if args.json {
        let json = serde_json::json!({
            "settings": settings_json(&options),
            "scales": scales_json(recognizer.scales()),
            "queries": recognitions.iter().map(recognition_json).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&json)?);
        return Ok(());
    }
    print!("{}", scales_text(recognizer.scales(), &options));
    for r in &recognitions {
        print!("{}", recognition_text(r));
    }
    Ok(())
}

fn leave_one_out(args: &RecognizeArgs, reader: &Reader, options: &Options) -> Result<()> {
    let sets = args
        .inputs
        .iter()
        .map(|dir| {
            if !dir.is_dir() {
                bail!(
                    "{}: --leave-one-out takes directories, one per action, each holding its repetitions",
                    dir.display()
                );
            }
            let repetitions = files(dir, None)?
                .iter()
                .map(|path| reader.read(path, true))
                .collect::<Result<Vec<_>>>()?;
            for warning in series::identical(&repetitions) {
                eprintln!("warning: {warning}");
            }
            Ok(DemonstrationSet {
                name: dir
                    .file_name()
                    .map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into_owned()),
                repetitions,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let confusion = cgda::recognize::leave_one_out(&sets, args.interval, options)?;
    let features: Vec<(String, Vec<String>)> = sets
        .iter()
        .map(|s| (s.name.clone(), s.repetitions[0].names().to_vec()))
        .collect();
    if args.json {
        let json = serde_json::json!({
            "settings": settings_json(options),
            "interval_s": args.interval,
            "features": features.iter().map(|(n, f)| serde_json::json!({"action": n, "features": f})).collect::<Vec<_>>(),
            "actions": confusion.actions,
            "confusion": confusion.counts,
            "correct": confusion.correct(),
            "total": confusion.total(),
            "trials": confusion.trials.iter().map(|t| serde_json::json!({
                "action": confusion.actions[t.action],
                "repetition": t.repetition,
                "recognized": confusion.actions[t.predicted],
                "scores": t.scores,
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&json)?);
        return Ok(());
    }
    print!("{}", confusion_text(&confusion, &features, options));
    Ok(())
}

fn settings_json(options: &Options) -> serde_json::Value {
    serde_json::json!({
        "samples": options.samples,
        "window": options.window,
        "scaling": options.scaling.name(),
        "cost": "euclidean",
        "score": "DTW / (samples * sqrt(features))",
    })
}

fn scales_json(scales: &[Scale]) -> serde_json::Value {
    scales
        .iter()
        .map(|s| {
            serde_json::json!({
                "feature": s.feature,
                "scale": s.scale,
                "group": s.group,
                "constant": s.constant,
            })
        })
        .collect()
}

fn recognition_json(r: &Recognition) -> serde_json::Value {
    serde_json::json!({
        "query": r.query,
        "best": r.best().action,
        "scores": r.scores.iter().map(|s| serde_json::json!({
            "action": s.action,
            "features": s.features,
            "distance": s.distance,
            "score": s.score,
        })).collect::<Vec<_>>(),
        "skipped": r.skipped.iter().map(|s| serde_json::json!({
            "action": s.action,
            "missing": s.missing,
        })).collect::<Vec<_>>(),
    })
}

fn scales_text(scales: &[Scale], options: &Options) -> String {
    let mut out = format!(
        "DTW over {} samples of rescaled time{}; score = DTW / (samples × √features), lower is closer\n",
        options.samples,
        options
            .window
            .map_or_else(String::new, |w| format!(", band ±{w} of the duration"))
    );
    if options.scaling == Scaling::Raw {
        out.push_str("features in their own units (--scaling raw)\n");
        return out;
    }
    out.push_str("scales (spread over the actions' trajectories):");
    let mut groups: Vec<&str> = Vec::new();
    for s in scales {
        if !groups.contains(&s.group.as_str()) {
            groups.push(&s.group);
        }
    }
    for g in groups {
        let members: Vec<&Scale> = scales.iter().filter(|s| s.group == g).collect();
        let m = members[0];
        let _ = write!(
            out,
            " {} {}{} ({});",
            g,
            sig(m.scale),
            if m.constant { " (constant)" } else { "" },
            members
                .iter()
                .map(|s| s.feature.as_str())
                .collect::<Vec<_>>()
                .join(",")
        );
    }
    out.pop();
    out.push('\n');
    out
}

fn recognition_text(r: &Recognition) -> String {
    let width = r
        .scores
        .iter()
        .map(|s| s.action.len())
        .chain(r.skipped.iter().map(|s| s.action.len()))
        .max()
        .unwrap_or(6)
        .max(6);
    let mut out = format!(
        "\n{}\n  {:width$}  {:>10}  features\n",
        r.query, "action", "score"
    );
    for (i, s) in r.scores.iter().enumerate() {
        let _ = writeln!(
            out,
            "  {:width$}  {:>10.4}  {}{}",
            s.action,
            s.score,
            s.features.join(","),
            if i == r.best { "   <- best" } else { "" }
        );
    }
    for s in &r.skipped {
        let _ = writeln!(
            out,
            "  {:width$}  {:>10}  not compared: the query lacks {}",
            s.action,
            "-",
            s.missing.join(",")
        );
    }
    let _ = writeln!(out, "best match: {}", r.best().action);
    out
}

fn confusion_text(c: &Confusion, features: &[(String, Vec<String>)], options: &Options) -> String {
    let mut out = format!(
        "leave-one-out: {} actions, {} repetitions; DTW over {} samples of rescaled time, scaling: {}\n",
        c.actions.len(),
        c.total(),
        options.samples,
        options.scaling.name()
    );
    for (name, f) in features {
        let _ = writeln!(out, "  {name}: {}", f.join(","));
    }
    let width = c.actions.iter().map(String::len).max().unwrap_or(4).max(4);
    let _ = write!(out, "\n{:width$}  recognized as\n{:width$}", "true", "");
    for a in &c.actions {
        let _ = write!(out, "  {a:>width$}");
    }
    out.push('\n');
    for (a, row) in c.actions.iter().zip(&c.counts) {
        let _ = write!(out, "{a:width$}");
        for n in row {
            let _ = write!(out, "  {n:>width$}");
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "\ncorrect: {}/{} ({:.1} %)",
        c.correct(),
        c.total(),
        100.0 * c.correct() as f64 / c.total().max(1) as f64
    );
    out.push_str("\nscores (lower is closer):\n");
    for t in &c.trials {
        let scores: Vec<String> = c
            .actions
            .iter()
            .zip(&t.scores)
            .filter_map(|(a, s)| s.map(|s| format!("{a} {s:.4}")))
            .collect();
        let _ = writeln!(
            out,
            "  {} ({}): {}{}",
            t.repetition,
            c.actions[t.action],
            scores.join(", "),
            if t.action == t.predicted {
                String::new()
            } else {
                format!("   <- recognized as {}", c.actions[t.predicted])
            }
        );
    }
    out
}

/// `v` to 4 significant digits.
fn sig(v: f64) -> String {
    format!("{v:.4e}")
        .parse::<f64>()
        .map_or_else(|_| v.to_string(), |r| r.to_string())
}
