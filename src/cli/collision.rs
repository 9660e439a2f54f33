//! `cgda robot collision`: the body the obstacle check tests, per link.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use cgda::robot::Preset;
use cgda::robot::collision::{self, FitOptions, PackagePath, file::BodyFile};

use super::robot::RobotArgs;

#[derive(Args)]
pub(crate) struct CollisionArgs {
    #[command(flatten)]
    pub(crate) robot: RobotArgs,
    /// Folders to look for `package://` meshes in (a folder holding the
    /// package, or the package itself), after the URDF's folder and its
    /// parent; repeat it or join folders with `:`. `ROS_PACKAGE_PATH` is
    /// searched after these when set.
    #[arg(long, value_delimiter = ':')]
    package_path: Vec<PathBuf>,
    /// The most capsules fitted per link.
    #[arg(long, default_value_t = FitOptions::default().max_capsules)]
    max_capsules: usize,
    /// Of the fits with 1 to --max-capsules capsules, the fewest whose
    /// volume exceeds the least by at most this fraction is taken.
    #[arg(long, default_value_t = FitOptions::default().tolerance)]
    tolerance: f64,
    /// Write the fitted capsules as a body file (TOML), as a preset
    /// carries them.
    #[arg(short, long)]
    write: Option<PathBuf>,
}

fn xyz(p: [f64; 3]) -> String {
    format!("({:.4}, {:.4}, {:.4})", p[0], p[1], p[2])
}

pub(crate) fn collision(args: &CollisionArgs) -> Result<()> {
    let Some(path) = &args.robot.robot else {
        return preset_body(args);
    };
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let mut search = args.package_path.clone();
    if let Ok(ros) = std::env::var("ROS_PACKAGE_PATH") {
        search.extend(PackagePath::parse_list(&ros).0);
    }
    let (chain, links) = collision::read(
        &text,
        &path.display().to_string(),
        args.robot.base.as_deref(),
        args.robot.tip.as_deref(),
        path.parent(),
        &PackagePath(search),
    )?;
    let options = FitOptions {
        max_capsules: args.max_capsules,
        tolerance: args.tolerance,
    };
    let fits = collision::fit::fit(&links, &options);
    println!(
        "robot `{}`: chain `{}` → `{}`; capsules per link in the chain's frame after the link's joints, metres",
        chain.robot(),
        chain.base(),
        chain.tip()
    );
    println!(
        "{:<28} {:>6} {:>8} {:>10} {:>10}  capsules (a → b, radius)",
        "link", "joints", "points", "beyond mm", "slack mm"
    );
    for (fit, link) in fits.iter().zip(&links) {
        let shapes = if fit.capsules.is_empty() {
            "none: no <collision> geometry".to_owned()
        } else {
            fit.capsules
                .iter()
                .map(|c| format!("{} → {}, r {:.4}", xyz(c.a), xyz(c.b), c.radius))
                .collect::<Vec<_>>()
                .join("; ")
        };
        println!(
            "{:<28} {:>6} {:>8} {:>10.3} {:>10.1}  {shapes}",
            fit.link,
            link.joints,
            fit.points,
            1000.0 * fit.beyond.max(0.0),
            1000.0 * fit.slack,
        );
    }
    if fits.iter().all(|f| f.capsules.is_empty()) {
        eprintln!(
            "warning: {} has no <collision> geometry on these links; scenes fall back to their link_radius",
            path.display()
        );
    }
    println!(
        "beyond: how far the geometry reaches past its capsules (0: every vertex inside); slack: the largest distance from a capsule's surface to the nearest vertex; joints 0: the fixed body, not checked"
    );
    if let Some(out) = &args.write {
        let capsules: Vec<_> = fits.into_iter().flat_map(|f| f.capsules).collect();
        let body = BodyFile::new(chain.robot(), None, &capsules);
        cgda::output::write_atomic(out, body.to_toml()?.as_bytes())?;
        println!("wrote {}", out.display());
    }
    Ok(())
}

fn preset_body(args: &CollisionArgs) -> Result<()> {
    let preset = Preset::named(&args.robot.preset)?;
    let chain = super::robot::load_chain(&args.robot)?;
    let capsules = preset.capsules(&chain)?;
    let Some(text) = preset.body else {
        println!(
            "preset `{}` has no body: scenes use their link_radius",
            preset.name
        );
        return Ok(());
    };
    let file = BodyFile::parse(text, "the preset's body")?;
    if let Some(s) = &file.source {
        println!(
            "preset `{}`: capsules fitted to {} at {} ({}; {} files)",
            preset.name,
            s.repository,
            &s.commit[..s.commit.len().min(12)],
            s.licence,
            s.files.len()
        );
    }
    println!(
        "{:<28} {:>6}  capsule (a → b, radius), metres",
        "link", "joints"
    );
    for c in &capsules {
        println!(
            "{:<28} {:>6}  {} → {}, r {:.4}",
            c.link,
            c.joints,
            xyz(c.a),
            xyz(c.b),
            c.radius
        );
    }
    println!(
        "every vertex of the meshes lies inside (beyond = 0 mm), as the tests check; `--robot URDF` fits a URDF's own geometry and reports beyond and slack"
    );
    Ok(())
}
