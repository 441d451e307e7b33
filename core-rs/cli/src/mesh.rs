//! `gelenk mesh`: a triangle mesh generated from an image's alpha, as JSON.

use crate::args::Args;
use crate::commands::{read, write, CliError};
use gelenk_mesh::generate::{generate, Alpha, Params};
use gelenk_model::ImageAsset;

pub fn mesh(args: &Args) -> Result<(), CliError> {
    let input = args.input()?;
    let out = args.get("-o").ok_or_else(|| CliError::Usage("mesh needs -o MESH.json".into()))?;
    let defaults = Params::default();
    let threshold: u32 = args.number("--alpha-threshold", u32::from(defaults.alpha_threshold))?;
    let params = Params {
        alpha_threshold: u8::try_from(threshold)
            .map_err(|_| CliError::Usage(format!("--alpha-threshold must be 0–255, got {threshold}")))?,
        padding: args.number("--padding", defaults.padding)?,
        detail: args.number("--detail", defaults.detail)?,
        density: args.number("--density", defaults.density)?,
    };
    params.validate().map_err(|e| CliError::Usage(e.to_string()))?;
    let image =
        ImageAsset::from_png(input, &read(input)?).map_err(|source| CliError::Load { path: input.into(), source })?;
    let alpha: Vec<u8> = image.premultiplied_rgba.chunks_exact(4).map(|p| p[3]).collect();
    let mesh = generate(Alpha { width: image.width, height: image.height, alpha: &alpha }, &params)
        .map_err(|e| CliError::Input(format!("{input}: {e}")))?;
    let json = gelenk_mesh::json::generated_mesh(&mesh);
    write(out, format!("{json}\n").as_bytes())?;
    println!("{out}: {} vertices, {} triangles", mesh.vertices.len(), mesh.triangles.len());
    Ok(())
}
