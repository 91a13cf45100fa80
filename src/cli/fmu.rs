//! `wetmodes fmu MODEL.json -o NAME.fmu [--model-identifier ID] [--library PATH]`.

use std::path::PathBuf;

use anyhow::anyhow;

use wetmodes::packaging;

#[derive(clap::Args)]
pub struct FmuArgs {
    /// The model file (wetmodes-model JSON); its bytes go into the FMU unchanged.
    model: PathBuf,
    /// The FMU to write.
    #[arg(short, long)]
    output: PathBuf,
    /// The modelIdentifier (a C identifier; names binaries/linux64/ID.so). Default: the name of
    /// the output file without .fmu.
    #[arg(long)]
    model_identifier: Option<String>,
    /// The FMU's shared library. Default: libwetmodes.so next to this executable.
    #[arg(long)]
    library: Option<PathBuf>,
}

pub fn run(args: &FmuArgs) -> anyhow::Result<()> {
    let identifier = match &args.model_identifier {
        Some(id) => id.clone(),
        None => args
            .output
            .file_stem()
            .and_then(|s| s.to_str())
            .map(str::to_string)
            .ok_or_else(|| {
                anyhow!(
                    "{}: no file name to take the model identifier from",
                    args.output.display()
                )
            })?,
    };
    let library = match &args.library {
        Some(path) => path.clone(),
        None => packaging::default_library()?,
    };
    packaging::write_fmu(&args.model, &args.output, &identifier, &library)?;
    eprintln!(
        "wrote {} (model identifier {identifier})",
        args.output.display()
    );
    Ok(())
}
