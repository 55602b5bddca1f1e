//! `phong-lab grade`: one model file, or every `.wgsl` in a folder, graded
//! ([`crate::bench::grade`]); the report as text or JSON.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;

use super::CliError;
use crate::model::Lobe;
use crate::render::GpuContext;
use crate::scene::quote::quote;
use crate::scene::user_model::UserModel;

/// Reads and validates a model file ([`UserModel::read`]), then spliced
/// into the lab's shader ([`crate::render::shader::check_user`]).
pub fn read_model(path: &std::path::Path) -> Result<Arc<UserModel>, CliError> {
    let model = UserModel::read(path)?;
    crate::render::shader::check_user(&model)?;
    Ok(model)
}

/// `phong-lab grade`'s flags.
#[derive(Args, Debug)]
pub struct GradeArgs {
    /// The model file to grade (docs/your-model.md).
    #[arg(value_name = "FILE.wgsl")]
    pub file: PathBuf,
    /// The built-in model it should reproduce.
    #[arg(long, value_name = "LOBE", default_value = "phong")]
    pub against: Lobe,
    /// The report as JSON (docs/your-model.md#grades-json).
    #[arg(long)]
    pub json: bool,
    /// Let the robustness cases decide too.
    #[arg(long)]
    pub strict: bool,
}

impl super::SceneArgs {
    /// `--param`s set on `choice` (the --model file's).
    pub(super) fn set_params(
        &self,
        choice: &mut crate::scene::user_model::UserChoice,
    ) -> Result<(), CliError> {
        let model = choice.model.clone();
        for p in &self.param {
            let (name, value) = p
                .split_once('=')
                .ok_or_else(|| CliError::Param(format!("{}: expected NAME=VALUE", quote(p))))?;
            let slot = model
                .params
                .iter()
                .position(|q| q.name == name)
                .ok_or_else(|| {
                    CliError::Param(format!(
                        "{}: the model declares no @param {}",
                        quote(p),
                        quote(name)
                    ))
                })?;
            let q = &model.params[slot];
            let v: f32 = value
                .parse()
                .ok()
                .filter(|v: &f32| (q.min..=q.max).contains(v))
                .ok_or_else(|| {
                    CliError::Param(format!("{}: {name} takes {} to {}", quote(p), q.min, q.max))
                })?;
            choice.values[slot] = v;
        }
        Ok(())
    }
}

/// The files `path` names: itself, or a folder's `.wgsl` files in name order.
fn model_files(path: &Path) -> Result<Vec<PathBuf>, CliError> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let io = |source| CliError::ModelFolder {
        path: path.to_path_buf(),
        source,
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "wgsl") && p.is_file())
        .collect();
    files.sort();
    Ok(files)
}

/// Grades what `args` names on `ctx`: the output (text, or JSON: one object
/// for a file, an array for a folder) and whether every file passed. A file
/// that is refused is a failed grade with its error, never a stop.
pub fn grade_text(ctx: &GpuContext, args: &GradeArgs) -> Result<(String, bool), CliError> {
    let files = model_files(&args.file)?;
    let options = crate::bench::grade::Options {
        strict: args.strict,
        time: true,
    };
    let (mut text, mut json, mut all) = (String::new(), Vec::new(), true);
    for f in &files {
        let graded = read_model(f).and_then(|m| {
            crate::bench::grade::grade(ctx, &m, args.against, options).map_err(CliError::from)
        });
        match graded {
            Ok(report) => {
                all &= report.pass;
                text.push_str(&report.text());
                json.push(serde_json::to_value(&report).unwrap_or_default());
            }
            Err(e) => {
                all = false;
                text.push_str(&format!("grade {}: refused: {e}\nFAIL\n", f.display()));
                json.push(
                    serde_json::json!({"file": f.display().to_string(), "pass": false,
                    "error": e.to_string(), "cases": []}),
                );
            }
        }
        text.push('\n');
    }
    if files.is_empty() {
        return Err(CliError::Param(format!(
            "{}: no .wgsl files",
            args.file.display()
        )));
    }
    let out = match (args.json, args.file.is_dir()) {
        (false, _) => text,
        (true, true) => serde_json::to_string_pretty(&json).unwrap_or_default() + "\n",
        (true, false) => serde_json::to_string_pretty(&json[0]).unwrap_or_default() + "\n",
    };
    Ok((out, all))
}
