//! docs/tutorial.md is executable: every ```` ```console ```` block in it is run here and its
//! output compared with the text shown, so the tutorial cannot drift from the binary.
//!
//! The block format (documented again in the tutorial's footer):
//!
//! ````text
//! ```console
//! $ flightmech check aircraft/aerosonde.toml --format "table"
//! ...the exact stdout...
//! $ flightmech ...another command, same block...
//! ...its stdout...
//! ```
//! ````
//!
//! * Each line starting with `$ flightmech ` is a command, run with the built binary in the
//!   repository root; the lines up to the next `$ ` line or the closing fence are its
//!   expected **stdout** (stderr — warnings, progress — is not shown and not compared).
//!   Lines are compared exactly except trailing whitespace and floating-point noise: a line
//!   that differs is still equal when its whitespace-separated words are, numbers compared
//!   as numbers to |a − b| ≤ 1e-9 (round-off residuals and zeros such as `6.8e-15` may print
//!   differently on another CPU or libm) or to 1e-5 relative (a last printed digit that
//!   rounds the other way); trailing blank lines are ignored.
//! * The arguments are split like a POSIX shell would for the quoting the tutorial uses:
//!   words separated by spaces, `"double"` and `'single'` quotes (no escapes inside). Any
//!   other shell syntax (`$`, `` ` ``, `\`, `|`, `>`, `<`, `;`, `&`, `*`, `?`, `#`, an
//!   unclosed quote) is refused, so a command is never silently run differently from how a
//!   reader's shell would run it.
//! * The exit code must be 0 unless the fence says otherwise: ```` ```console exit=1 ````.
//! * ```` ```console nocompare ```` runs the commands (exit code checked) but does not
//!   compare their output — for output with machine-dependent noise (timings, paths).
//!   Any other word after `console` is an error.
//!
//! Regenerate the outputs after a deliberate change of the binary's output:
//!
//! ```sh
//! FLIGHTMECH_BLESS=1 cargo test tutorial
//! ```
//!
//! rewrites the expected output of every compared command in docs/tutorial.md with what the
//! binary prints now (review the diff before committing it).

use std::path::Path;
use std::process::Command;

const TUTORIAL: &str = "docs/tutorial.md";

/// One `$ flightmech ARGS` line and the output shown after it.
#[derive(Debug)]
struct Example {
    /// 1-based line number of the `$` line in the tutorial.
    line: usize,
    command: String,
    args: Vec<String>,
    expected_exit: i32,
    compare: bool,
    /// 0-based line range [start, end) of the expected output in the tutorial.
    output: (usize, usize),
}

/// Splits a command line the way a POSIX shell does for plain words and quotes; anything
/// else is an error naming the character.
fn split_args(text: &str) -> Result<Vec<String>, String> {
    let mut args = Vec::new();
    let mut word = String::new();
    let mut in_word = false;
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        match c {
            ' ' | '\t' => {
                if in_word {
                    args.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            '"' | '\'' => {
                in_word = true;
                loop {
                    match chars.next() {
                        Some(q) if q == c => break,
                        Some(q) if c == '"' && matches!(q, '$' | '`' | '\\') => {
                            return Err(format!(
                                "`{q}` inside double quotes is not supported in `{text}`"
                            ));
                        }
                        Some(q) => word.push(q),
                        None => return Err(format!("unclosed {c} quote in `{text}`")),
                    }
                }
            }
            '$' | '`' | '\\' | '|' | '>' | '<' | ';' | '&' | '*' | '?' | '#' | '(' | ')' | '['
            | ']' | '{' | '}' | '~' | '!' => {
                return Err(format!(
                    "shell syntax `{c}` is not supported in `{text}` (quote it, or leave it out)"
                ));
            }
            _ => {
                word.push(c);
                in_word = true;
            }
        }
    }
    if in_word {
        args.push(word);
    }
    Ok(args)
}

/// Every console example in the tutorial, in order.
fn examples(text: &str) -> Result<Vec<Example>, String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let Some(info) = lines[i].trim_start().strip_prefix("```") else {
            i += 1;
            continue;
        };
        let mut words = info.split_whitespace();
        if words.next() != Some("console") {
            // another fenced block: skip to its end
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with("```") {
                i += 1;
            }
            i += 1;
            continue;
        }
        let (mut expected_exit, mut compare) = (0, true);
        for w in words {
            if let Some(code) = w.strip_prefix("exit=") {
                expected_exit = code
                    .parse()
                    .map_err(|_| format!("{TUTORIAL}:{}: bad exit code `{w}`", i + 1))?;
            } else if w == "nocompare" {
                compare = false;
            } else {
                return Err(format!(
                    "{TUTORIAL}:{}: unknown console fence option `{w}` (exit=N or nocompare)",
                    i + 1
                ));
            }
        }
        i += 1;
        let mut current: Option<Example> = None;
        loop {
            if i >= lines.len() {
                return Err(format!("{TUTORIAL}: console block not closed at the end"));
            }
            let line = lines[i];
            let closing = line.trim_start().starts_with("```");
            if closing || line.starts_with("$ ") {
                if let Some(mut ex) = current.take() {
                    ex.output.1 = i;
                    out.push(ex);
                }
            }
            if closing {
                i += 1;
                break;
            }
            if let Some(cmd) = line.strip_prefix("$ ") {
                let cmd = cmd.trim_end();
                let args = split_args(cmd).map_err(|e| format!("{TUTORIAL}:{}: {e}", i + 1))?;
                if args.first().map(String::as_str) != Some("flightmech") {
                    return Err(format!(
                        "{TUTORIAL}:{}: only `flightmech` commands can be run, not `{cmd}`",
                        i + 1
                    ));
                }
                current = Some(Example {
                    line: i + 1,
                    command: cmd.to_string(),
                    args: args[1..].to_vec(),
                    expected_exit,
                    compare,
                    output: (i + 1, i + 1),
                });
            } else if current.is_none() && !line.trim().is_empty() {
                return Err(format!(
                    "{TUTORIAL}:{}: text before the first `$ flightmech` line of a console block",
                    i + 1
                ));
            }
            i += 1;
        }
    }
    Ok(out)
}

/// Lines with trailing whitespace removed, trailing blank lines dropped.
fn normalise<'a>(lines: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = lines.map(str::trim_end).collect();
    while v.last().is_some_and(|l| l.is_empty()) {
        v.pop();
    }
    v
}

/// A number word of a table, with surrounding punctuation removed.
fn number(word: &str) -> Option<f64> {
    word.trim_matches(|c: char| matches!(c, ',' | ';' | '(' | ')' | '%' | '[' | ']'))
        .replace('−', "-")
        .parse()
        .ok()
}

/// Equal lines, up to floating-point noise (see the module documentation).
fn same_line(got: &str, want: &str) -> bool {
    if got == want {
        return true;
    }
    let (g, w): (Vec<&str>, Vec<&str>) = (
        got.split_whitespace().collect(),
        want.split_whitespace().collect(),
    );
    g.len() == w.len()
        && g.iter().zip(&w).all(|(a, b)| {
            a == b
                || match (number(a), number(b)) {
                    (Some(x), Some(y)) => {
                        (x - y).abs() <= 1e-9 || (x - y).abs() <= 1e-5 * x.abs().max(y.abs())
                    }
                    _ => false,
                }
        })
}

fn same_output(got: &[&str], want: &[&str]) -> bool {
    got.len() == want.len() && got.iter().zip(want).all(|(g, w)| same_line(g, w))
}

#[test]
fn tutorial_commands_give_the_outputs_shown() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join(TUTORIAL);
    let text = std::fs::read_to_string(&path).expect("docs/tutorial.md is readable");
    let lines: Vec<&str> = text.lines().collect();
    let examples = examples(&text).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        examples.len() >= 8,
        "the tutorial should show check, trim, modes, range, climb and turn; found {} commands",
        examples.len()
    );
    let bless = std::env::var_os("FLIGHTMECH_BLESS").is_some_and(|v| v != "0");
    let mut failures = Vec::new();
    let mut replacements: Vec<((usize, usize), Vec<String>)> = Vec::new();
    for ex in &examples {
        let run = Command::new(env!("CARGO_BIN_EXE_flightmech"))
            .args(&ex.args)
            .current_dir(root)
            .env("NO_COLOR", "1")
            .output()
            .unwrap_or_else(|e| panic!("cannot run flightmech: {e}"));
        let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
        let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
        let code = run.status.code().unwrap_or(-1);
        let head = format!("{TUTORIAL}:{}: `$ {}`", ex.line, ex.command);
        if code != ex.expected_exit {
            failures.push(format!(
                "{head}\n  exit code {code}, the tutorial expects {} \
                 (write ```console exit={code} if that is intended)\n  stderr:\n{stderr}",
                ex.expected_exit
            ));
            continue;
        }
        if !ex.compare {
            continue;
        }
        let got = normalise(stdout.lines());
        let want = normalise(lines[ex.output.0..ex.output.1].iter().copied());
        if same_output(&got, &want) {
            continue;
        }
        if bless {
            replacements.push((ex.output, got.iter().map(|s| s.to_string()).collect()));
            continue;
        }
        let k = got
            .iter()
            .zip(&want)
            .position(|(g, w)| !same_line(g, w))
            .unwrap_or(got.len().min(want.len()));
        let show = |v: &Vec<&str>| {
            v.get(k)
                .map_or("<end of output>".to_string(), |s| format!("{s:?}"))
        };
        failures.push(format!(
            "{head}\n  first difference at output line {} (tutorial line {}):\n  \
             - tutorial: {}\n  + binary:   {}\n  (FLIGHTMECH_BLESS=1 cargo test tutorial \
             rewrites the tutorial with the binary's output)",
            k + 1,
            ex.output.0 + k + 1,
            show(&want),
            show(&got)
        ));
    }
    if bless && !replacements.is_empty() {
        let mut new: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        for ((a, b), repl) in replacements.into_iter().rev() {
            new.splice(a..b, repl);
        }
        let mut body = new.join("\n");
        body.push('\n');
        std::fs::write(&path, body).expect("rewrite docs/tutorial.md");
        eprintln!("FLIGHTMECH_BLESS: rewrote the outputs in {TUTORIAL}");
    }
    assert!(
        failures.is_empty(),
        "{} of {} tutorial commands differ from docs/tutorial.md:\n\n{}",
        failures.len(),
        examples.len(),
        failures.join("\n\n")
    );
}

/// Data rows (lines that start with a number) of an XFOIL `PACC` polar file.
fn polar_rows(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<f64>().is_ok())
        })
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect()
}

/// The tutorial's XFOIL step, run exactly as the tutorial's `sh` block writes it (in a scratch
/// folder, with `$OLDPWD` the repository root, as after the `cd` it shows), must reproduce the
/// committed polar point for point. Needs the Debian packages `xfoil` and `xvfb`; without them
/// the test says so and checks only that the block is there.
#[test]
fn tutorial_xfoil_step_reproduces_the_committed_polar() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join(TUTORIAL)).expect("docs/tutorial.md is readable");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("xvfb-run -a xfoil <"))
        .expect("the tutorial shows the XFOIL command line");
    let command = line.split(" #").next().unwrap().trim();
    let have = |tool: &str| {
        Command::new("sh")
            .args(["-c", &format!("command -v {tool}")])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if !(have("xfoil") && have("xvfb-run")) {
        eprintln!("skipped: xfoil and xvfb-run are not installed (apt-get install xfoil xvfb)");
        return;
    }
    let scratch = tempfile::tempdir().unwrap();
    let run = Command::new("timeout")
        .args(["300", "sh", "-c", command])
        .current_dir(scratch.path())
        .env("OLDPWD", root)
        .output()
        .expect("run sh");
    assert!(run.status.success(), "`{command}` failed: {run:?}");
    let name = "naca4412_re3.0e5.txt";
    let made = std::fs::read_to_string(scratch.path().join(name)).expect("XFOIL wrote the polar");
    let committed = std::fs::read_to_string(root.join("aircraft/polars").join(name)).unwrap();
    let (made, committed) = (polar_rows(&made), polar_rows(&committed));
    assert!(!made.is_empty(), "XFOIL converged no point");
    assert_eq!(
        made, committed,
        "XFOIL's polar differs from the committed one"
    );
}

#[test]
fn noise_level_numbers_compare_equal_and_real_changes_do_not() {
    assert!(same_line("beta_deg   6.83091e-15", "beta_deg -2.1e-16"));
    assert!(same_line("u_dot  -2.980e-11", "u_dot 1.1e-10"));
    assert!(same_line("CL 0.728413", "CL 0.728414"));
    assert!(!same_line("CL 0.728413", "CL 0.728513"));
    assert!(!same_line("mass 13.5 kg", "mass 13.6 kg"));
    assert!(!same_line("mass 13.5 kg", "mass 13.5 lb"));
    assert!(!same_line("a 1 2", "a 1"));
}

#[test]
fn split_args_handles_the_quoting_the_tutorial_uses() {
    assert_eq!(
        split_args(r#"flightmech trim a.toml --bank "45 deg" --altitude '0 m'"#).unwrap(),
        [
            "flightmech",
            "trim",
            "a.toml",
            "--bank",
            "45 deg",
            "--altitude",
            "0 m"
        ]
    );
    assert_eq!(
        split_args(r#"flightmech  x""y  "" "#).unwrap(),
        ["flightmech", "xy", ""]
    );
}

#[test]
fn split_args_refuses_other_shell_syntax() {
    for bad in [
        "flightmech check a.toml > out.txt",
        "flightmech check $FILE",
        "flightmech check a.toml | head",
        r#"flightmech check "a.toml"#,
        r#"flightmech check "$HOME/a.toml""#,
        r"flightmech check a\ b.toml",
        "flightmech check *.toml",
    ] {
        assert!(split_args(bad).is_err(), "{bad} should be refused");
    }
}

#[test]
fn console_blocks_are_parsed_with_their_options() {
    let doc = "text\n```console exit=1\n$ flightmech trim a.toml\nline 1  \nline 2\n\n\
               $ flightmech turn a.toml\n```\n```sh\n$ not run\n```\n";
    let ex = examples(doc).unwrap();
    assert_eq!(ex.len(), 2);
    assert_eq!(ex[0].args, ["trim", "a.toml"]);
    assert_eq!(ex[0].expected_exit, 1);
    assert_eq!(ex[0].output, (3, 6));
    assert_eq!(ex[1].output, (7, 7));
    assert!(examples("```console verbose\n$ flightmech x\n```\n").is_err());
    assert!(examples("```console\n$ ls\n```\n").is_err());
    assert!(examples("```console\n$ flightmech x\n").is_err());
}
