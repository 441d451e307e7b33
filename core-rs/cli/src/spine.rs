//! `gelenk import-spine SKELETON.json [--atlas FILE.atlas] -o OUT.gelenk`: a Spine 4.2 JSON
//! skeleton into a `.gelenk` file; the import report goes to stderr.

use crate::args::Args;
use crate::commands::{read, write, CliError};
use gelenk_spine::BundleError;
use std::path::Path;

pub fn import_spine(args: &Args) -> Result<(), CliError> {
    let path = args.input()?;
    let out = args.get("-o").ok_or_else(|| CliError::Usage("import-spine needs -o OUT.gelenk".into()))?;
    let json = String::from_utf8(read(path)?)
        .map_err(|_| CliError::Input(format!("{path}: not UTF-8 text (expected Spine JSON)")))?;
    let beside = Path::new(path).parent().unwrap_or(Path::new("")).to_path_buf();
    let result = match args.get("--atlas") {
        Some(atlas_path) => {
            let text = String::from_utf8(read(atlas_path)?)
                .map_err(|_| CliError::Input(format!("{atlas_path}: not UTF-8 text (expected a .atlas)")))?;
            let dir = Path::new(atlas_path).parent().unwrap_or(Path::new("")).to_path_buf();
            match gelenk_spine::import_with_atlas(&json, &text, |page| {
                std::fs::read(dir.join(page)).map_err(|e| e.to_string())
            }) {
                Ok(import) => Ok(import),
                Err(BundleError::Import(e)) => Err(e),
                Err(BundleError::Atlas(e)) => return Err(CliError::Input(format!("{atlas_path}: {e}"))),
            }
        }
        None => {
            // Spine's "images" export: NAME.png under the skeleton's images path (default `images/`).
            let images_dir = serde_json::from_str::<serde_json::Value>(&json)
                .ok()
                .and_then(|v| v["skeleton"]["images"].as_str().map(str::to_string))
                .filter(|s| !s.is_empty())
                .unwrap_or_else(|| "images".into());
            // The path Spine wrote may be the artist's own (absolute, elsewhere): then `images/`.
            let dir = Some(beside.join(images_dir)).filter(|d| d.is_dir()).unwrap_or_else(|| beside.join("images"));
            gelenk_spine::import(&json, &|name| std::fs::read(dir.join(format!("{name}.png"))).ok())
        }
    };
    let import = result.map_err(|e| CliError::Input(format!("{path}: {e}")))?;
    let bytes = import.pack().map_err(|source| CliError::Load { path: out.into(), source })?;
    write(out, &bytes)?;
    eprintln!(
        "{path}: imported {} bones, {} slots, {} skins, {} animations into {out}",
        import.file.bones.len(),
        import.file.slots.len(),
        import.file.skins.len(),
        import.file.animations.len()
    );
    if import.report.is_empty() {
        eprintln!("import report: everything was imported exactly");
    } else {
        eprint!("import report (not imported, or approximated):\n{}", import.report);
    }
    Ok(())
}
