//! `irlsim mass …` and `irlsim mesh …`: mass properties and evaluated meshes of the
//! objects of an objects file (format in docs/simulator-geometry.md).
//!
//! Exit codes: 0 success, 1 the objects file (or an output) has errors, 2 usage errors
//! (clap). Diagnostics go to stderr, rendered for people, or as JSON lines with `--json`.

use irl_diagnostics::{Diagnostic, SourceMap, render};
use irl_geometry::{MassProperties, ObjectsFile};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct MassArgs {
    /// Objects file (TOML).
    pub file: PathBuf,
    /// Only this object (default: every object of the file).
    #[arg(long)]
    pub object: Option<String>,
    /// Print JSON: keys `volume`, `mass`, `com`, `inertia` (3×3, about the COM).
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args, Debug)]
pub struct MeshArgs {
    /// Objects file (TOML).
    pub file: PathBuf,
    /// The object to evaluate.
    #[arg(long)]
    pub object: String,
    /// Output STL file (binary).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
}

fn report(map: &SourceMap, diags: &[Diagnostic], json: bool) {
    if diags.is_empty() {
        return;
    }
    if json {
        crate::out::stderr(&render::json_lines(map, diags));
    } else {
        let color = std::io::stderr().is_terminal();
        crate::out::stderr(&render::human(map, diags, color));
    }
}

/// Load the file; on errors report them and give the exit code.
fn load(file: &std::path::Path, json: bool) -> Result<(SourceMap, ObjectsFile), ExitCode> {
    let mut map = SourceMap::new();
    let (objects, diags) = ObjectsFile::load(&mut map, file);
    report(&map, &diags, json);
    match objects {
        Some(o) if !irl_diagnostics::has_errors(&diags) => Ok((map, o)),
        _ => Err(ExitCode::from(1)),
    }
}

fn json_value(name: &str, m: &MassProperties) -> serde_json::Value {
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| m.inertia[(i, j)]).collect())
        .collect();
    serde_json::json!({
        "object": name,
        "volume": m.volume,
        "mass": m.mass,
        "com": [m.com.x, m.com.y, m.com.z],
        "inertia": rows,
    })
}

fn human(name: &str, m: &MassProperties) -> String {
    let mut s = format!("object {name}\n");
    s.push_str(&format!("  volume   {:.9e} m^3\n", m.volume));
    s.push_str(&format!("  mass     {:.9e} kg\n", m.mass));
    s.push_str(&format!(
        "  com      [{:.9e}, {:.9e}, {:.9e}] m\n",
        m.com.x, m.com.y, m.com.z
    ));
    s.push_str("  inertia about the com (kg m^2)\n");
    for i in 0..3 {
        s.push_str(&format!(
            "    [{:>16.9e}, {:>16.9e}, {:>16.9e}]\n",
            m.inertia[(i, 0)],
            m.inertia[(i, 1)],
            m.inertia[(i, 2)]
        ));
    }
    s
}

pub fn run_mass(args: MassArgs) -> ExitCode {
    let (map, objects) = match load(&args.file, args.json) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let names: Vec<String> = match &args.object {
        Some(n) => vec![n.clone()],
        None => objects.names().map(str::to_string).collect(),
    };
    let mut results = Vec::new();
    let mut diags = Vec::new();
    for name in &names {
        match objects.mass_properties(name) {
            Ok(m) => results.push((name.clone(), m)),
            Err(d) => diags.push(d),
        }
    }
    report(&map, &diags, args.json);
    if !diags.is_empty() {
        return ExitCode::from(1);
    }
    if args.json {
        let out = if args.object.is_some() {
            results
                .first()
                .map(|(n, m)| json_value(n, m))
                .unwrap_or(serde_json::Value::Null)
        } else {
            serde_json::Value::Array(results.iter().map(|(n, m)| json_value(n, m)).collect())
        };
        crate::out::stdout(&format!("{out}\n"));
    } else {
        for (n, m) in &results {
            crate::out::stdout(&human(n, m));
        }
    }
    ExitCode::SUCCESS
}

pub fn run_mesh(args: MeshArgs) -> ExitCode {
    let (map, objects) = match load(&args.file, false) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let mesh = match objects.mesh(&args.object) {
        Ok(m) => m,
        Err(d) => {
            report(&map, &[d], false);
            return ExitCode::from(1);
        }
    };
    let bytes = irl_geometry::io::write_stl(&mesh);
    if let Err(e) = irl_diagnostics::output::write_atomic(&args.output, &bytes) {
        let d = Diagnostic::error(
            irl_geometry::objects::codes::E3210_MESH_UNREADABLE,
            format!("cannot write `{}`: {e}", args.output.display()),
        )
        .with_help("check that the folder exists and is writable");
        report(&map, &[d], false);
        return ExitCode::from(1);
    }
    crate::out::stdout(&format!(
        "wrote {}: {} triangles, volume {:.9e} m^3\n",
        args.output.display(),
        mesh.triangles().len(),
        mesh.signed_volume()
    ));
    ExitCode::SUCCESS
}
