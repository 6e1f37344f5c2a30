//! The published JSON Schema of each command's `--format json` output (docs/schema/),
//! generated from the report types' `schemars` derives so it cannot drift from them.

use schemars::JsonSchema;

// The JSON envelope as a schema: `schema_version`, `command`, then the report's fields (the
// shape `report::output::to_json` writes). Plain comments: doc comments become the schema's
// descriptions.
/// The output of one flightmech command: the envelope, then the command's report.
#[derive(JsonSchema)]
#[allow(dead_code)] // only its schema is used
struct Envelope<R> {
    /// Version of the output contract, bumped when a key is renamed or removed.
    schema_version: u32,
    /// The command that wrote this.
    command: String,
    #[serde(flatten)]
    report: R,
}

/// The commands whose output has a published schema.
/// `trim_moments` is the output of `trim --moments-only`.
pub const COMMANDS: [&str; 9] = [
    "atmosphere",
    "check",
    "turn",
    "climb",
    "range",
    "trim",
    "trim_moments",
    "verify",
    "modes",
];

fn pretty<R: JsonSchema>(command: &str) -> String {
    let mut schema = schemars::schema_for!(Envelope<R>);
    schema.insert(
        "title".into(),
        format!("flightmech {command} --format json").into(),
    );
    let mut s = serde_json::to_string_pretty(&schema).unwrap_or_default();
    s.push('\n');
    s
}

/// The JSON Schema of `command`'s JSON output, pretty-printed; `None` for a command without
/// one.
pub fn schema_json(command: &str) -> Option<String> {
    use crate::analysis::{atmosphere, performance};
    Some(match command {
        "atmosphere" => pretty::<atmosphere::AtmosphereTable>(command),
        "check" => pretty::<crate::analysis::check::CheckReport>(command),
        "turn" => pretty::<performance::turn::TurnReport>(command),
        "climb" => pretty::<performance::climb::ClimbReport>(command),
        "range" => pretty::<performance::range::RangeReport>(command),
        "trim" => pretty::<crate::analysis::trim_report::TrimReport>(command),
        "trim_moments" => pretty::<crate::analysis::trim_report::MomentsReport>("trim"),
        "verify" => pretty::<crate::verify::report::VerifyReport>(command),
        "modes" => pretty::<crate::analysis::modes::report::ModesReport>(command),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_has_a_schema_with_the_envelope() {
        for c in COMMANDS {
            let v: serde_json::Value = serde_json::from_str(&schema_json(c).unwrap()).unwrap();
            let props = &v["properties"];
            assert!(props["schema_version"].is_object(), "{c}");
            assert!(props["command"].is_object(), "{c}");
            assert!(props["version"].is_object(), "{c}");
        }
        assert!(schema_json("nope").is_none());
    }
}
