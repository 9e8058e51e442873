//! The `cdpr` command: see `cdpr help` and `cdpr::cli`. Native only; on wasm32 this binary is
//! an empty stub so that a workspace-wide wasm build still links.

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    use std::io::IsTerminal;
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let terminal = std::io::stderr().is_terminal();
    let code = cdpr::cli::run_with(
        &args,
        &mut std::io::stdin().lock(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
        terminal,
    );
    std::process::exit(code);
}

#[cfg(target_arch = "wasm32")]
fn main() {}
