//! Project automation, run as `cargo xtask <command>` (alias in `.cargo/config.toml`).
//!
//! * `codegen [--check]`: derive the equations of motion of every model symbolically and write
//!   `crates/biped-model/src/generated/`; with `--check`, fail if the committed files are stale.
//! * `design-gaits`: design the three subjects' periodic gaits, single-support and two-domain,
//!   and write `fixtures/gaits/`
//!   (runs `biped gait design` in release mode, so the xtask itself stays dependency-free).
//! * `reproduce-table-1 [ARGS]`: the paper's Table I study (`biped table1 --preset paper`,
//!   docs/presets.md; `--preset adult` among ARGS runs the default preset instead).
#![allow(missing_docs)]

mod codegen;
mod emit;
mod glue;
mod mechanics;
mod models;
mod spec;
mod sym;

use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  codegen [--check]   regenerate crates/biped-model/src/generated/ (with --check: only verify it is fresh)
  design-gaits        design the periodic gaits of the three subjects into fixtures/gaits/
  reproduce-table-1   run the paper's study (3 versions x 3 subjects x 10 x 100 steps) with the
                      paper preset into target/reproduction/ (extra arguments go to
                      `biped table1`, e.g. --out DIR or --preset adult)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    match args.as_slice() {
        ["codegen"] => codegen_cmd(false),
        ["codegen", "--check"] => codegen_cmd(true),
        ["design-gaits"] => {
            // The single-support gaits, then the two-domain ones (fixtures/gaits/double_support/).
            let single = run_biped(&["gait", "design", "--out", "fixtures/gaits"]);
            if single != ExitCode::SUCCESS {
                return single;
            }
            run_biped(&[
                "gait",
                "design",
                "--double-support",
                "--out",
                "fixtures/gaits",
            ])
        }
        ["reproduce-table-1", rest @ ..] => {
            let mut args = vec!["table1"];
            args.extend_from_slice(rest);
            // A reproduction replaces the previous one (its own files only: `--force` still
            // refuses a folder holding anything else), unless it continues one.
            if !rest.iter().any(|a| *a == "--resume" || *a == "--force") {
                args.push("--force");
            }
            // The reproduction runs the settings the paper objective chose (docs/presets.md),
            // unless a preset is asked for.
            if !rest
                .iter()
                .any(|a| *a == "--preset" || a.starts_with("--preset="))
            {
                args.extend_from_slice(&["--preset", "paper"]);
            }
            // report.md sets both presets side by side (docs/presets.md).
            if !rest.contains(&"--compare-presets")
                && !rest.iter().any(|a| a.starts_with("--shard"))
            {
                args.push("--compare-presets");
            }
            // And both models of double support (docs/double-support.md).
            if !rest.contains(&"--compare-double-support")
                && !rest.iter().any(|a| a.starts_with("--shard"))
            {
                args.push("--compare-double-support");
            }
            run_biped(&args)
        }
        ["help" | "--help" | "-h"] => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}

/// Run the `biped` program (release build) from the workspace root.
fn run_biped(args: &[&str]) -> ExitCode {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // Build first, without `--quiet`, so a first run shows cargo's own progress (the release
    // build takes minutes) instead of silence; then run the program quietly.
    let build = std::process::Command::new(&cargo)
        .current_dir(codegen::workspace_root())
        .args(["build", "--release", "-p", "biped-cli", "--bin", "biped"])
        .status();
    match build {
        Ok(s) if s.success() => {}
        Ok(s) => {
            eprintln!("building biped failed ({s})");
            return ExitCode::FAILURE;
        }
        Err(e) => {
            eprintln!("cannot run cargo: {e}");
            return ExitCode::FAILURE;
        }
    }
    let status = std::process::Command::new(cargo)
        .current_dir(codegen::workspace_root())
        .args([
            "run",
            "--release",
            "--quiet",
            "-p",
            "biped-cli",
            "--bin",
            "biped",
            "--",
        ])
        .args(args)
        .status();
    match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(s) => {
            eprintln!("biped {} failed ({s})", args.join(" "));
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("cannot run cargo: {e}");
            ExitCode::FAILURE
        }
    }
}

fn codegen_cmd(check: bool) -> ExitCode {
    let start = Instant::now();
    match codegen::run(check) {
        Ok(stale) if check && !stale.is_empty() => {
            for p in &stale {
                eprintln!("stale: {}", p.display());
            }
            eprintln!("generated code is out of date: run `cargo xtask codegen`");
            ExitCode::FAILURE
        }
        Ok(stale) => {
            let verb = if check { "fresh" } else { "written" };
            println!(
                "codegen: {} files {verb} ({} changed) in {:.2} s",
                codegen::generate().len(),
                stale.len(),
                start.elapsed().as_secs_f64()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("codegen failed: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    /// A plain `cargo test` fails when the committed generated code is stale.
    #[test]
    fn generated_code_is_fresh() {
        let stale = super::codegen::run(true).expect("codegen runs");
        assert!(
            stale.is_empty(),
            "stale generated files {stale:?}: run `cargo xtask codegen`"
        );
    }
}
