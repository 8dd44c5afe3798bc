//! The README's examples are true: each transcript (a ```text block of `$ nao-cpg ...` and
//! its output) prints what it shows, and each `nao-cpg walk` or `evolve` line of its shell
//! blocks is a valid command (checked through `--print-spec`, without the long run).

mod common;

use common::{nao_cpg, repo_root};

/// The fenced blocks of `lang` in the README, as their lines.
fn blocks(lang: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(repo_root().join("README.md")).unwrap();
    let mut out = Vec::new();
    let mut current: Option<Vec<String>> = None;
    for line in text.lines() {
        match (&mut current, line.trim_end()) {
            (None, l) if l == format!("```{lang}") => current = Some(Vec::new()),
            (Some(_), "```") => out.extend(current.take()),
            (Some(lines), l) => lines.push(l.to_owned()),
            (None, _) => {}
        }
    }
    out
}

/// The arguments of a command line, its trailing comment dropped.
fn words(line: &str) -> Vec<String> {
    let line = line.split(" #").next().unwrap_or(line);
    line.split_whitespace().map(str::to_owned).collect()
}

#[test]
fn every_transcript_prints_what_it_shows() {
    let transcripts: Vec<_> = blocks("text")
        .into_iter()
        .filter(|b| b.first().is_some_and(|l| l.starts_with("$ nao-cpg ")))
        .collect();
    assert!(!transcripts.is_empty(), "the README shows no transcript");
    let dir = tempfile::tempdir().unwrap();
    for block in transcripts {
        let args = words(&block[0]["$ nao-cpg ".len()..]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = nao_cpg(dir.path(), &args);
        assert!(out.status.success(), "{}", block[0]);
        // A terminal shows the status lines on stderr first, then the report.
        let shown = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stderr),
            String::from_utf8_lossy(&out.stdout)
        );
        assert_eq!(
            shown.lines().collect::<Vec<_>>(),
            block[1..].iter().map(String::as_str).collect::<Vec<_>>(),
            "{} prints another output than the README shows",
            block[0]
        );
    }
}

#[test]
fn every_walk_and_evolve_example_is_a_valid_command() {
    let root = repo_root();
    let mut checked = 0;
    for block in blocks("sh") {
        // Continued lines joined.
        let joined = block.join("\n").replace("\\\n", " ");
        for line in joined.lines() {
            let line = line.trim();
            let Some(line) = line
                .strip_prefix("cargo run --release -- ")
                .or_else(|| line.strip_prefix("nao-cpg "))
            else {
                continue;
            };
            let mut args = words(line);
            if !matches!(args.first().map(String::as_str), Some("walk" | "evolve"))
                || args.iter().any(|a| a.contains(['&', '>', '|']))
                || args.iter().any(|a| a == "--resume")
            {
                continue;
            }
            // Files the examples name as outputs of an earlier step exist only after it.
            if args
                .iter()
                .any(|a| a.contains("evolve-out/") || a == "best.json")
            {
                continue;
            }
            args.push("--print-spec".into());
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let out = nao_cpg(&root, &args);
            assert!(
                out.status.success(),
                "README example `nao-cpg {line}` fails: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            checked += 1;
        }
    }
    assert!(checked >= 3, "only {checked} examples checked");
}
