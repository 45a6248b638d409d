//! The README and BENCHMARKS.md hold what is true of the code:
//! - README.md is under 300 lines and names no commit;
//! - every `sablier` command in a README code block runs and exits 0;
//! - every table of BENCHMARKS.md agrees with the CSV in `benches/results/` it was taken
//!   from, and every benchmark has its section;
//! - every picture either page shows exists.
//!
//! Conventions the pages follow (so that these checks stay simple):
//! - A README command is a line of a fenced code block that starts with `cargo run`
//!   (the arguments after `--`), `sablier` or `./target/release/sablier`; a line ending
//!   in `\` continues on the next; ` # ...` ends it. Only plain words and quotes: no
//!   pipes, redirections or variables. `run`, `compare` and `sweep` are run with their
//!   output in a temporary folder and with `--set case.end_time=0.1` (0.1 simulated
//!   second: the command is checked, not the physics); a later command's path under a
//!   folder they showed (`stats out/x`) is taken in that temporary folder; `check`,
//!   `plugins` and `stats` otherwise run exactly as shown.
//! - A BENCHMARKS.md table is preceded by a line `<!-- csv: benches/results/NAME.csv -->`.
//!   Every number printed in a body cell must equal a number of that CSV to the
//!   precision it is printed with (`4.54` matches 4.537, `1.2e-3` matches 0.001234);
//!   numbers inside words (`f32`, `stack_100`, `2d`) are not numbers.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

const README_MAX_LINES: usize = 300;
/// Simulated seconds for the `run` and `compare` commands of the README.
const SHORT_END_TIME: &str = "0.1";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read(name: &str) -> String {
    std::fs::read_to_string(root().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The lines of the fenced code blocks of a Markdown text, with their line numbers.
fn code_lines(text: &str) -> Vec<(usize, String)> {
    let mut inside = false;
    let mut lines = Vec::new();
    for (k, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            inside = !inside;
        } else if inside {
            lines.push((k + 1, line.to_string()));
        }
    }
    lines
}

#[test]
fn readme_is_under_the_line_limit() {
    let lines = read("README.md").lines().count();
    assert!(
        lines < README_MAX_LINES,
        "README.md has {lines} lines; keep it under {README_MAX_LINES} (details go in docs/)"
    );
}

/// Words of 7 to 40 hexadecimal digits.
fn hex_words(text: &str) -> BTreeSet<String> {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| (7..=40).contains(&w.len()) && w.chars().all(|c| c.is_ascii_hexdigit()))
        .map(str::to_owned)
        .collect()
}

#[test]
fn readme_names_no_commit() {
    let inside_git = Command::new("git")
        .args(["rev-parse", "--git-dir"])
        .current_dir(root())
        .output()
        .is_ok_and(|o| o.status.success());
    if !inside_git {
        eprintln!("not a git checkout (or no git): commit names not checked");
        return;
    }
    let commits: Vec<String> = hex_words(&read("README.md"))
        .into_iter()
        .filter(|word| {
            Command::new("git")
                .args([
                    "rev-parse",
                    "--verify",
                    "--quiet",
                    &format!("{word}^{{commit}}"),
                ])
                .current_dir(root())
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .collect();
    assert!(
        commits.is_empty(),
        "README.md names commits {commits:?}: measurements and their commits go in BENCHMARKS.md"
    );
}

/// Splits a command line into words: spaces separate, quotes group, `\` escapes.
fn shell_words(line: &str) -> Result<Vec<String>, String> {
    if line.contains(['|', '>', '<', '$', ';', '&', '`']) {
        return Err("pipes, redirections, variables and `;` are not supported".into());
    }
    let (mut words, mut word, mut quote, mut started) = (Vec::new(), String::new(), None, false);
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        match (quote, c) {
            (None, ' ' | '\t') => {
                if started {
                    words.push(std::mem::take(&mut word));
                    started = false;
                }
            }
            (None, '\'' | '"') => {
                quote = Some(c);
                started = true;
            }
            (Some(q), c) if c == q => quote = None,
            (Some('\''), c) => word.push(c),
            (_, '\\') => match chars.next() {
                Some(next) => {
                    word.push(next);
                    started = true;
                }
                None => return Err("a trailing `\\`".into()),
            },
            (_, c) => {
                word.push(c);
                started = true;
            }
        }
    }
    if quote.is_some() {
        return Err("an unclosed quote".into());
    }
    if started {
        words.push(word);
    }
    Ok(words)
}

/// Cuts a ` # comment` off a line, outside quotes.
fn without_comment(line: &str) -> &str {
    let mut quote = None;
    let mut previous = ' ';
    for (k, c) in line.char_indices() {
        match (quote, c) {
            (None, '\'' | '"') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') if previous.is_whitespace() => return &line[..k],
            _ => {}
        }
        previous = c;
    }
    line
}

/// A `sablier` command of the README: its line and its arguments.
struct ShownCommand {
    line: usize,
    text: String,
    args: Vec<String>,
}

/// The `sablier` commands of the README's code blocks.
fn readme_commands() -> Vec<ShownCommand> {
    let mut commands = Vec::new();
    let mut pending: Option<(usize, String)> = None;
    for (number, raw) in code_lines(&read("README.md")) {
        let line = raw.trim().trim_start_matches("$ ").to_string();
        let (start, mut text) = match pending.take() {
            Some((start, text)) => (start, text + " " + &line),
            None => (number, line),
        };
        if let Some(head) = text.strip_suffix('\\') {
            pending = Some((start, head.trim_end().to_string()));
            continue;
        }
        text = without_comment(&text).trim().to_string();
        let first: Vec<&str> = text.split_whitespace().take(2).collect();
        let is_sablier = match first.as_slice() {
            ["cargo", "run", ..] => true,
            [program, ..] => program.ends_with("sablier"),
            [] => false,
        };
        if !is_sablier {
            continue;
        }
        let words =
            shell_words(&text).unwrap_or_else(|e| panic!("README.md:{start}: `{text}`: {e}"));
        let args = match words.first().map(String::as_str) {
            Some("cargo") if words.get(1).map(String::as_str) == Some("run") => {
                match words.iter().position(|w| w == "--") {
                    Some(k) => words[k + 1..].to_vec(),
                    None => Vec::new(),
                }
            }
            Some("sablier" | "./target/release/sablier" | "target/release/sablier") => {
                words[1..].to_vec()
            }
            _ => continue,
        };
        commands.push(ShownCommand {
            line: start,
            text,
            args,
        });
    }
    commands
}

/// The arguments a shown command is run with: `run`, `compare` and `sweep` write into
/// `out` (the folder they show is remembered in `folders`) and stop at `SHORT_END_TIME`;
/// a path under a remembered folder (`stats out/x`, `sweep --collect out/x`) is taken
/// under its scratch folder.
fn as_run(args: &[String], out: &Path, folders: &mut Vec<(String, PathBuf)>) -> Vec<String> {
    let subcommand = args.first().map(String::as_str);
    let writes = matches!(subcommand, Some("run" | "compare" | "sweep"))
        && !args.iter().any(|a| a == "--collect");
    if !writes {
        return args.iter().map(|a| under_scratch(a, folders)).collect();
    }
    let mut kept = Vec::new();
    let mut words = args.iter();
    while let Some(word) = words.next() {
        if word == "--out" || word == "--plan" {
            if let Some(shown) = words.next() {
                folders.push((shown.clone(), out.to_path_buf()));
            }
            if word == "--plan" {
                kept.extend([word.clone(), out.display().to_string()]);
            }
        } else if word.starts_with("--out=") || word.starts_with("--set=case.end_time=") {
        } else if word == "--set" {
            match words.next() {
                Some(value) if value.trim_start().starts_with("case.end_time") => {}
                Some(value) => kept.extend([word.clone(), value.clone()]),
                None => kept.push(word.clone()),
            }
        } else {
            kept.push(word.clone());
        }
    }
    kept.extend([
        "--set".to_string(),
        format!("case.end_time={SHORT_END_TIME}"),
    ]);
    if !kept.iter().any(|w| w == "--plan") {
        kept.extend(["--out".to_string(), out.display().to_string()]);
    }
    if subcommand == Some("run") {
        kept.push("--quiet".to_string());
    }
    kept
}

/// `word` with a remembered folder's prefix replaced by its scratch folder.
fn under_scratch(word: &str, folders: &[(String, PathBuf)]) -> String {
    for (shown, scratch) in folders.iter().rev() {
        let shown = shown.trim_end_matches('/');
        if word == shown {
            return scratch.display().to_string();
        }
        if let Some(rest) = word.strip_prefix(shown).and_then(|r| r.strip_prefix('/')) {
            return scratch.join(rest).display().to_string();
        }
    }
    word.to_string()
}

#[test]
fn every_sablier_command_of_the_readme_runs() {
    let commands = readme_commands();
    let shown: BTreeSet<&str> = commands
        .iter()
        .filter_map(|c| c.args.first().map(String::as_str))
        .collect();
    for subcommand in ["run", "check", "compare", "plugins", "sweep", "stats"] {
        assert!(
            shown.contains(subcommand),
            "README.md shows no `sablier {subcommand}` command in a code block (found {shown:?})"
        );
    }
    let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("readme-commands");
    let _ = std::fs::remove_dir_all(&scratch);
    let mut failures = Vec::new();
    let mut folders = Vec::new();
    for (k, command) in commands.iter().enumerate() {
        let args = as_run(&command.args, &scratch.join(k.to_string()), &mut folders);
        let output = Command::new(env!("CARGO_BIN_EXE_sablier"))
            .args(&args)
            .current_dir(root())
            .output()
            .expect("the sablier binary starts");
        if !output.status.success() {
            failures.push(format!(
                "README.md:{}: `{}` (run as `sablier {}`) exited with {:?}:\n{}",
                command.line,
                command.text,
                args.join(" "),
                output.status.code(),
                String::from_utf8_lossy(&output.stderr)
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_readme_shows_the_ci_test_command() {
    let ci = read(".ci/run");
    let command = "cargo test --workspace --release";
    assert!(
        ci.lines().any(|l| l.trim() == command),
        ".ci/run runs `{command}`"
    );
    assert!(
        code_lines(&read("README.md"))
            .iter()
            .any(|(_, l)| without_comment(l).trim() == command),
        "README.md shows the test command `{command}` in a code block"
    );
}

/// A number as printed: its value and half a unit of its last printed digit.
#[derive(Clone, Copy, Debug)]
struct Printed {
    value: f64,
    half_unit: f64,
}

impl Printed {
    fn matches(&self, value: f64) -> bool {
        (value - self.value).abs() <= self.half_unit * (1.0 + 1e-9) + 1e-12 * self.value.abs()
    }
}

/// The numbers of a text that stand as numbers: `-1.25e-3`, `0.5`, `1354`, not the
/// digits of `f32`, `stack_100`, `2d_mill` or `v1.4`.
fn numbers(text: &str) -> Vec<Printed> {
    let chars: Vec<char> = text.chars().collect();
    let is_word = |c: char| c.is_alphanumeric() || c == '_' || c == '.';
    let mut found = Vec::new();
    let mut k = 0;
    while k < chars.len() {
        let negative = chars[k] == '-'
            && chars.get(k + 1).is_some_and(char::is_ascii_digit)
            && (k == 0 || !is_word(chars[k - 1]));
        let start = if negative { k + 1 } else { k };
        if !chars[start].is_ascii_digit() || (start > 0 && !negative && is_word(chars[start - 1])) {
            k += 1;
            continue;
        }
        let mut end = start;
        while end < chars.len() && chars[end].is_ascii_digit() {
            end += 1;
        }
        let mut decimals = 0i32;
        if end + 1 < chars.len() && chars[end] == '.' && chars[end + 1].is_ascii_digit() {
            end += 1;
            while end < chars.len() && chars[end].is_ascii_digit() {
                end += 1;
                decimals += 1;
            }
        }
        let mantissa_end = end;
        let mut exponent = 0i32;
        if end < chars.len() && (chars[end] == 'e' || chars[end] == 'E') {
            let mut e = end + 1;
            if e < chars.len() && (chars[e] == '-' || chars[e] == '+') {
                e += 1;
            }
            let digits_start = e;
            while e < chars.len() && chars[e].is_ascii_digit() {
                e += 1;
            }
            if e > digits_start {
                let text: String = chars[end + 1..e].iter().collect();
                exponent = text.parse().expect("an exponent");
                end = e;
            }
        }
        if end < chars.len() && (chars[end].is_alphanumeric() || chars[end] == '_') {
            // Part of a word (`3d`, `1e3x`): skip the whole word.
            while end < chars.len() && is_word(chars[end]) {
                end += 1;
            }
            k = end;
            continue;
        }
        let mantissa: String = chars[start..mantissa_end].iter().collect();
        let value: f64 = mantissa.parse::<f64>().expect("digits") * 10f64.powi(exponent);
        found.push(Printed {
            value: if negative { -value } else { value },
            half_unit: 0.5 * 10f64.powi(exponent - decimals),
        });
        k = end;
    }
    found
}

/// Splits a Markdown table row into its cells.
fn cells(row: &str) -> Vec<String> {
    row.trim()
        .trim_start_matches('|')
        .trim_end_matches('|')
        .split('|')
        .map(|c| c.trim().to_string())
        .collect()
}

/// The numbers of a CSV file: of its numeric fields and inside its text fields.
fn csv_numbers(path: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut values = Vec::new();
    for line in text.lines().skip(1) {
        for field in line.split(',') {
            let field = field.trim().trim_matches('"');
            match field.parse::<f64>() {
                Ok(v) if v.is_finite() => values.push(v),
                _ => values.extend(numbers(field).iter().map(|p| p.value)),
            }
        }
    }
    values
}

/// A table of BENCHMARKS.md: its line, the CSV named before it, and its body rows
/// (line, text).
type BenchmarkTable = (usize, Option<String>, Vec<(usize, String)>);

/// The tables of BENCHMARKS.md: the CSV named before each, and its body rows.
fn benchmark_tables(text: &str) -> Vec<BenchmarkTable> {
    let lines: Vec<&str> = text.lines().collect();
    let mut tables = Vec::new();
    let mut source: Option<String> = None;
    let mut k = 0;
    while k < lines.len() {
        let line = lines[k].trim();
        if let Some(rest) = line.strip_prefix("<!-- csv:") {
            source = Some(rest.trim_end_matches("-->").trim().to_string());
        } else if line.starts_with('|') {
            let start = k;
            let mut body = Vec::new();
            while k < lines.len() && lines[k].trim().starts_with('|') {
                // Row 0 is the header, row 1 the separator.
                if k >= start + 2 {
                    body.push((k + 1, lines[k].to_string()));
                }
                k += 1;
            }
            tables.push((start + 1, source.take(), body));
            continue;
        } else if !line.is_empty() {
            // The comment belongs to the table right after it (blank lines between).
            source = None;
        }
        k += 1;
    }
    tables
}

#[test]
fn benchmark_tables_match_their_csv() {
    let text = read("BENCHMARKS.md");
    let tables = benchmark_tables(&text);
    assert!(!tables.is_empty(), "BENCHMARKS.md has no table");
    let mut failures = Vec::new();
    for (line, source, body) in tables {
        let Some(source) = source else {
            failures.push(format!(
                "BENCHMARKS.md:{line}: a table without a `<!-- csv: benches/results/NAME.csv -->` line before it"
            ));
            continue;
        };
        let path = root().join(&source);
        if !path.is_file() || !source.starts_with("benches/results/") {
            failures.push(format!(
                "BENCHMARKS.md:{line}: `{source}` is not a CSV of benches/results/"
            ));
            continue;
        }
        let values = csv_numbers(&path);
        for (row_line, row) in body {
            for cell in cells(&row) {
                for printed in numbers(&cell) {
                    if !values.iter().any(|v| printed.matches(*v)) {
                        failures.push(format!(
                            "BENCHMARKS.md:{row_line}: {} (in `{cell}`) is not in {source}",
                            printed.value
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_benchmark_has_its_section() {
    let text = read("BENCHMARKS.md");
    let mut benches: Vec<String> = std::fs::read_dir(root().join("benches"))
        .expect("benches/")
        .filter_map(|e| {
            let path = e.ok()?.path();
            (path.extension()? == "rs").then(|| path.file_stem()?.to_str().map(str::to_owned))?
        })
        .collect();
    benches.sort();
    assert!(!benches.is_empty());
    for bench in benches {
        let command = format!("cargo bench --bench {bench}");
        assert!(
            code_lines(&text).iter().any(|(_, l)| l.contains(&command)),
            "BENCHMARKS.md shows no `{command}`"
        );
    }
}

#[test]
fn pictures_exist() {
    for page in ["README.md", "BENCHMARKS.md"] {
        let text = read(page);
        for (k, line) in text.lines().enumerate() {
            let mut rest = line;
            while let Some(at) = rest.find("](") {
                let after = &rest[at + 2..];
                let Some(close) = after.find(')') else { break };
                let target = &after[..close];
                let is_picture = rest[..at].contains("![");
                if is_picture || target.ends_with(".md") {
                    let path = target.split('#').next().unwrap_or(target);
                    assert!(
                        root().join(path).exists(),
                        "{page}:{}: `{target}` does not exist",
                        k + 1
                    );
                }
                rest = &after[close..];
            }
        }
    }
}

#[test]
fn the_checks_read_numbers_and_commands_as_intended() {
    let found: Vec<(f64, f64)> =
        numbers("4.54 (1.2e-3), stack_100 f32 2d_mill -7 1354 **3.05** 0.100")
            .iter()
            .map(|p| (p.value, p.half_unit))
            .collect();
    let expected = [
        (4.54, 0.005),
        (1.2e-3, 0.5e-4),
        (-7.0, 0.5),
        (1354.0, 0.5),
        (3.05, 0.005),
        (0.1, 0.0005),
    ];
    assert_eq!(found.len(), expected.len(), "{found:?}");
    for ((v, h), (ev, eh)) in found.iter().zip(expected) {
        assert!(
            (v - ev).abs() < 1e-12 && (h - eh).abs() < 1e-15,
            "{found:?}"
        );
    }
    let printed = Printed {
        value: 4.54,
        half_unit: 0.005,
    };
    assert!(printed.matches(4.537) && !printed.matches(4.55));
    assert_eq!(
        shell_words(r#"run a.toml --set 'friction."glass/wall"=0.3' --set x="a b""#).unwrap(),
        [
            "run",
            "a.toml",
            "--set",
            "friction.\"glass/wall\"=0.3",
            "--set",
            "x=a b"
        ]
    );
    assert_eq!(without_comment("plugins   # list"), "plugins   ");
    let args: Vec<String> = ["run", "c.toml", "--set", "case.end_time=90", "--out", "o"]
        .map(String::from)
        .to_vec();
    let mut folders = Vec::new();
    assert_eq!(
        as_run(&args, Path::new("/t"), &mut folders),
        [
            "run",
            "c.toml",
            "--set",
            "case.end_time=0.1",
            "--out",
            "/t",
            "--quiet"
        ]
    );
    let stats: Vec<String> = ["stats", "o/p", "--column", "x"].map(String::from).to_vec();
    assert_eq!(
        as_run(&stats, Path::new("/u"), &mut folders),
        ["stats", "/t/p", "--column", "x"]
    );
    assert!(hex_words("a 1234abc, deadbeef0 and face-cafe").contains("1234abc"));
}
