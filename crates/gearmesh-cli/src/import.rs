//! `gearmesh import UNIT.rexs -o DIR`: one commented gearmesh input per cylindrical stage of a
//! REXS file and one `[planetary]` set file per planetary stage (the mapping is `gearmesh-rexs`,
//! docs/rexs.md), written into `DIR` by the rules of
//! the output folder (docs/input.md §5, [`gearmesh_report::output_dir`]). Every generated input is
//! validated by the engine before anything is written: a file that cannot be imported, or a
//! stage gearmesh cannot model, exits 2 and writes nothing.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use gearmesh::Analysis;
use gearmesh_rexs::toml_out::{
    notes_text, planetary_file_name, planetary_toml, stage_file_name, stage_toml, unit_toml,
    UNIT_FILE,
};

use crate::Failure;
use gearmesh_report::output_dir::Staging;

/// The command named in the manifest and lock of an import folder.
const COMMAND: &str = "gearmesh import";

/// The file listing every note of the import (defaults, placeholders, skipped components).
pub const NOTES_FILE: &str = "import_notes.txt";

/// Arguments of `gearmesh import`.
#[derive(Debug, Clone, clap::Args)]
pub struct ImportArgs {
    /// REXS file: XML (`.rexs`) or JSON (`.rexsj`), REXS 1.0 to 1.5.
    pub file: PathBuf,
    /// Output folder for the stage inputs (`stage1_rexs<ID>.toml`, …) and `import_notes.txt`;
    /// the rules of `gearmesh run --out` apply (a folder holding anything else is refused).
    #[arg(long, short, default_value = "gearmesh-import")]
    pub out: PathBuf,
    /// Also write `unit.toml`: the gear unit as one input (`gearmesh run DIR/unit.toml`), its
    /// `[[stage]]`s referencing the stage files, the input torque and speed from the file's
    /// loads where given (docs/rexs.md).
    #[arg(long)]
    pub unit: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `unit.toml` for `--unit`, validated by the engine against the stage files about to be
/// written (nothing is written when it is refused).
fn unit_file(
    unit: &gearmesh_rexs::Unit,
    source: &str,
    files: &[(String, String, Analysis)],
) -> Result<(String, String), Failure> {
    let text = unit_toml(unit, source).map_err(|m| Failure::input("--unit", "", m))?;
    let mut read = |name: &str| {
        files
            .iter()
            .find(|f| f.0 == name)
            .map(|f| f.1.clone())
            .ok_or_else(|| format!("{name} is not a stage file of this import"))
    };
    gearmesh::unit::Unit::parse(&text, &mut read).map_err(|mut e| {
        for p in &mut e.problems {
            p.key = format!("{UNIT_FILE}: {}", p.key);
        }
        Failure::Input(e)
    })?;
    Ok((UNIT_FILE.to_string(), text))
}

/// The planetary set files of `unit`, each validated by the engine's set parser (its problems
/// named by the file, into `problems`).
fn planetary_files(
    unit: &gearmesh_rexs::Unit,
    source: &str,
    problems: &mut Vec<gearmesh::InputProblem>,
) -> Vec<(String, String)> {
    let mut sets = Vec::new();
    for k in 1..=unit.planetary.len() {
        let text = planetary_toml(unit, k, source);
        let name = planetary_file_name(unit, k);
        match gearmesh::planetary::PlanetarySet::parse_named(&name, &text) {
            Ok(_) => sets.push((name, text)),
            Err(e) => problems.extend(e),
        }
    }
    sets
}

/// One line per planetary set file: teeth, planets, module, fixed member, sun torque.
fn set_summary(unit: &gearmesh_rexs::Unit, sets: &[(String, String)]) -> String {
    let mut t = String::new();
    for ((name, _), p) in sets.iter().zip(&unit.planetary) {
        t.push_str(&format!(
            "  {name}: planetary set, z = {}/{}/{}, {} planets, m_n = {} mm, fixed {}, T_sun = {} N·m\n",
            p.sun.teeth,
            p.planet.teeth,
            p.ring.teeth,
            p.planet_ids.len(),
            p.normal_module_mm,
            p.fixed,
            (p.torque_nm * 1e6).round() / 1e6
        ));
    }
    t
}

/// The note of `--unit` on the planetary sets, which a `[unit]` cannot chain (empty without).
fn unit_note(unit: &gearmesh_rexs::Unit, sets: &[(String, String)]) -> String {
    if sets.is_empty() {
        return String::new();
    }
    let names: Vec<&str> = sets.iter().map(|s| s.0.as_str()).collect();
    format!(
        "\nunit.toml: a gearmesh [unit] chains cylindrical stages only (docs/input.md §7); the planetary set file(s) {} are written alone: run them with `gearmesh run FILE`{}\n",
        names.join(", "),
        if unit.stages.is_empty() {
            ", and no unit.toml is written (no cylindrical stage)"
        } else {
            ""
        }
    )
}

/// Runs `gearmesh import`.
pub fn run(args: &ImportArgs, out: &mut dyn Write) -> Result<(), Failure> {
    let shown = args.file.display().to_string();
    let unit = gearmesh_rexs::read_file(&args.file)
        .map_err(|e| Failure::input("input file", &shown, e.to_string()))?;
    let source = args
        .file
        .file_name()
        .map_or(shown.clone(), |n| n.to_string_lossy().into_owned());
    let mut files = Vec::new();
    let mut problems = Vec::new();
    for k in 1..=unit.stages.len() {
        let text = stage_toml(&unit, k, &source);
        let name = stage_file_name(k, &unit.stages[k - 1]);
        match Analysis::from_toml(&text) {
            Ok(a) => files.push((name, text, a)),
            Err(e) => problems.extend(e.problems.into_iter().map(|mut p| {
                p.key = format!("{name}: {}", p.key);
                p
            })),
        }
    }
    let sets = planetary_files(&unit, &source, &mut problems);
    if !problems.is_empty() {
        return Err(Failure::Input(gearmesh::InputError { problems }));
    }
    let unit_input = match args.unit && !unit.stages.is_empty() {
        true => Some(unit_file(&unit, &source, &files)?),
        false => None,
    };
    let staging = Staging::new(&args.out, COMMAND)?;
    let written = files
        .iter()
        .map(|(n, t, _)| (n, t))
        .chain(sets.iter().map(|(n, t)| (n, t)))
        .chain(unit_input.iter().map(|(n, t)| (n, t)));
    for (name, text) in written {
        let mut w = staging.create(name)?;
        w.write_all(text.as_bytes())
            .and_then(|()| w.flush())
            .with_context(|| format!("writing {name}"))?;
    }
    let mut notes = notes_text(&unit, &source);
    if args.unit {
        notes.push_str(&unit_note(&unit, &sets));
    }
    let mut w = staging.create(NOTES_FILE)?;
    w.write_all(notes.as_bytes())
        .and_then(|()| w.flush())
        .with_context(|| format!("writing {NOTES_FILE}"))?;
    drop(w);
    for n in staging.commit(COMMAND)? {
        eprintln!("warning: {n}");
    }
    if !args.quiet {
        crate::term::print(out, &summary(&unit, &files, &args.out))?;
        crate::term::print(out, &set_summary(&unit, &sets))?;
        if unit_input.is_some() {
            crate::term::print(
                out,
                &format!(
                    "  the unit as one input: {} (gearmesh run {})\n",
                    UNIT_FILE,
                    args.out.join(UNIT_FILE).display()
                ),
            )?;
        }
        for s in &unit.stages {
            for n in &s.notes {
                eprintln!("{n}");
            }
        }
    }
    Ok(())
}

/// One line per stage: file, teeth, module, helix, centre distance, contact ratios, torque.
fn summary(
    unit: &gearmesh_rexs::Unit,
    files: &[(String, String, Analysis)],
    dir: &std::path::Path,
) -> String {
    let mut t = format!(
        "imported {} cylindrical stage(s) from REXS {} into {}:\n",
        files.len(),
        unit.version,
        dir.display()
    );
    for ((name, _, a), s) in files.iter().zip(&unit.stages) {
        let p = a.pair();
        t.push_str(&format!(
            "  {name}: z = {}/{}, m_n = {} mm, β = {}°, a = {}, ε_α = {:.4}, ε_β = {:.4}, T_pinion = {} N·m{}\n",
            s.pinion.teeth,
            s.gear.teeth,
            s.normal_module_mm,
            s.helix_angle_deg,
            match p.rounded_center_distance {
                Some(given) => format!(
                    "{} mm (within rounding of a0: taken as {:.6} mm)",
                    given * 1e3,
                    p.center_distance * 1e3
                ),
                None => format!("{:.4} mm", p.center_distance * 1e3),
            },
            p.contact_ratio,
            p.helix.overlap_ratio,
            (s.torque_nm * 1e6).round() / 1e6,
            if s.notes.is_empty() {
                String::new()
            } else {
                format!(" ({} note(s))", s.notes.len())
            }
        ));
    }
    let skipped = unit.notes.len();
    if skipped > 0 {
        t.push_str(&format!(
            "  {skipped} note(s) on skipped components and stages: {}\n",
            dir.join(NOTES_FILE).display()
        ));
    }
    t
}
