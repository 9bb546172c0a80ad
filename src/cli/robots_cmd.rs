//! `pfaff robots [--json]`: the registered robots.

use clap::Args;

use crate::Error;
use crate::registry::Registry;

/// Arguments of `pfaff robots`.
#[derive(Debug, Args)]
pub struct RobotsArgs {
    /// Print JSON: per robot `name`, `N`, `M`, `K`, `P`, `state_names`, `input_names`,
    /// `output_names`, `options`, `default_scenario`, `scenarios` (a family also
    /// `instances` and `sizes_of`).
    #[arg(long)]
    pub json: bool,
}

/// Runs `pfaff robots`.
pub fn run(args: &RobotsArgs, registry: &Registry) -> Result<(), Error> {
    let list = registry.list()?;
    if args.json {
        let text = serde_json::to_string_pretty(&list).map_err(|e| Error::InvalidArgument {
            what: "robots".into(),
            reason: e.to_string(),
        })?;
        crate::outln!("{text}");
        return Ok(());
    }
    for r in &list {
        crate::outln!(
            "{}  (N = {}, M = {}, K = {}, P = {}){}",
            r.name,
            r.n,
            r.m,
            r.k,
            r.p,
            r.sizes_of
                .as_ref()
                .map(|s| format!(" sizes of {s}"))
                .unwrap_or_default()
        );
        if !r.description.is_empty() {
            crate::outln!("    {}", r.description);
        }
        crate::outln!("    state:    {}", r.state_names.join(", "));
        crate::outln!("    inputs:   {}", r.input_names.join(", "));
        crate::outln!("    outputs:  {}", r.output_names.join(", "));
        let opts: Vec<&str> = r.options.iter().map(|o| o.name.as_str()).collect();
        crate::outln!(
            "    options:  {}",
            if opts.is_empty() {
                "none".to_string()
            } else {
                opts.join(", ")
            }
        );
        crate::outln!(
            "    scenarios: {} (default {})",
            r.scenarios.join(", "),
            r.default_scenario
        );
        if let Some(i) = &r.instances {
            crate::outln!("    names:    {}", i.join(", "));
        }
    }
    Ok(())
}
