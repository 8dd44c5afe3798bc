//! `evolve --preset NAME`: a named search, which stands for its options typed first, so that
//! any option typed after it overrides its value.

use std::ffi::OsString;

/// The searches `--preset` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchPreset {
    /// The paper's search: 200 × 50, open loop, f = 80·vel − 100·dev, one elite, Rapier alone.
    Paper,
    /// The search whose bests walk in both engines: 60 generations; gyro feedback; ten elites,
    /// each kept only if it steps and stands through six pushes in Rapier and then passes
    /// MuJoCo's verdict over the same seven runs (the cross-check's); deviation weighted 20.
    Walks,
}

impl SearchPreset {
    pub const ALL: [Self; 2] = [Self::Paper, Self::Walks];

    /// The command's search when none is named (and no --spec or --resume given).
    pub const DEFAULT: Self = Self::Walks;

    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Walks => "walks",
        }
    }

    /// The options it stands for.
    pub fn options(self) -> &'static [&'static str] {
        match self {
            Self::Paper => &[],
            Self::Walks => &[
                "--generations",
                "60",
                "--elites",
                "10",
                "--keep-pushes",
                "6",
                "--keep-by",
                "steps",
                "--gamma",
                "20",
                "--closed-loop",
                "--no-phase-reset",
                "--no-pose-control",
                "--gyro",
                "0.06",
                "--transfer-kept",
                "--transfer-runs",
                "7",
            ],
        }
    }

    /// Whether its search is checked in MuJoCo (and so run by the Python package).
    fn checks_in_mujoco(self) -> bool {
        self.options().iter().any(|o| o.starts_with("--transfer"))
    }

    fn parse(name: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .ok_or_else(|| {
                let names: Vec<_> = Self::ALL.iter().map(|p| p.name()).collect();
                format!(
                    "--preset {name:?} is no search; the presets are {}",
                    names.join(", ")
                )
            })
    }
}

/// `evolve`'s options (what followed `evolve`) with `--preset NAME` (or, if none is named,
/// `default`) replaced by the options it stands for, put first. A run of `--spec` or
/// `--resume` has its settings already: it takes no default, and a preset beside it is refused.
pub fn expand(args: &[OsString], default: Option<SearchPreset>) -> Result<Vec<OsString>, String> {
    let mut preset = None;
    let mut rest = Vec::with_capacity(args.len());
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let text = arg.to_string_lossy();
        let name = if text == "--preset" {
            let value = it.next().ok_or("--preset needs a NAME: paper or walks")?;
            value.to_string_lossy().into_owned()
        } else if let Some(value) = text.strip_prefix("--preset=") {
            value.to_owned()
        } else {
            rest.push(arg.clone());
            continue;
        };
        if preset.is_some() {
            return Err("--preset is given twice".into());
        }
        preset = Some(SearchPreset::parse(&name)?);
    }
    let typed = |flag: &str| {
        rest.iter().any(|a| {
            let a = a.to_string_lossy();
            a == flag || a.starts_with(&format!("{flag}="))
        })
    };
    let own_settings = ["--spec", "--resume"].into_iter().find(|own| typed(own));
    let (preset, named) = match (preset, own_settings) {
        (Some(preset), Some(own)) => {
            return Err(format!(
                "--preset {} and {own} both set the search: {own} runs its own settings",
                preset.name()
            ));
        }
        (None, Some(_)) => return Ok(rest),
        (Some(preset), None) => (preset, true),
        (None, None) => match default {
            Some(preset) => (preset, false),
            None => return Ok(rest),
        },
    };
    if preset.checks_in_mujoco() && typed("--live") {
        let which = if named {
            format!("--preset {}", preset.name())
        } else {
            format!("the default search (--preset {})", preset.name())
        };
        return Err(format!(
            "{which} checks its gaits in MuJoCo, in the Python search, which cannot stream \
             --live: add --preset paper to watch the paper's search"
        ));
    }
    Ok(preset
        .options()
        .iter()
        .map(OsString::from)
        .chain(rest)
        .collect())
}

/// This process's command line with `evolve`'s preset expanded (the rest left as typed).
pub fn expand_command_line(argv: Vec<OsString>) -> Result<Vec<OsString>, String> {
    match argv.get(1) {
        Some(command) if command == "evolve" => {
            let mut expanded = argv[..2].to_vec();
            expanded.extend(expand(&argv[2..], Some(SearchPreset::DEFAULT))?);
            Ok(expanded)
        }
        _ => Ok(argv),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn os(args: &[&str]) -> Vec<OsString> {
        args.iter().map(OsString::from).collect()
    }

    #[test]
    fn a_preset_goes_first_and_typed_options_come_after_it() {
        let typed = os(&["--seed", "3", "--preset", "walks", "--gyro", "0.1"]);
        let mut want = os(SearchPreset::Walks.options());
        want.extend(os(&["--seed", "3", "--gyro", "0.1"]));
        assert_eq!(expand(&typed, None).unwrap(), want);
        assert_eq!(expand(&typed, Some(SearchPreset::Paper)).unwrap(), want);
        for default in [None, Some(SearchPreset::Walks)] {
            assert_eq!(
                expand(&os(&["--preset=paper", "--seed", "3"]), default).unwrap(),
                os(&["--seed", "3"])
            );
        }
    }

    #[test]
    fn the_default_goes_where_no_preset_is_named_and_no_run_has_its_own_settings() {
        let mut want = os(SearchPreset::Walks.options());
        want.extend(os(&["--seed", "3"]));
        assert_eq!(
            expand(&os(&["--seed", "3"]), Some(SearchPreset::Walks)).unwrap(),
            want
        );
        assert_eq!(
            expand(&os(&["--seed", "3"]), None).unwrap(),
            os(&["--seed", "3"])
        );
        for own in [
            &["--resume", "d"][..],
            &["--spec=s.json"],
            &["--spec", "s.json"],
        ] {
            assert_eq!(
                expand(&os(own), Some(SearchPreset::Walks)).unwrap(),
                os(own)
            );
        }
        let err = expand(&os(&["--live"]), Some(SearchPreset::Walks)).unwrap_err();
        assert!(err.contains("the default search (--preset walks)"), "{err}");
        assert!(err.contains("add --preset paper"), "{err}");
    }

    #[test]
    fn what_a_preset_cannot_be_with_is_named() {
        for (args, named) in [
            (&["--preset"][..], "needs a NAME"),
            (
                &["--preset", "fast"],
                "\"fast\" is no search; the presets are paper, walks",
            ),
            (&["--preset", "walks", "--preset", "paper"], "twice"),
            (
                &["--preset", "paper", "--resume", "d"],
                "--resume runs its own settings",
            ),
            (
                &["--spec=s.json", "--preset", "walks"],
                "--spec runs its own settings",
            ),
            (&["--preset", "walks", "--live"], "cannot stream --live"),
        ] {
            let err = expand(&os(args), None).unwrap_err();
            assert!(err.contains(named), "{args:?}: {err}");
        }
    }

    #[test]
    fn only_evolve_has_presets() {
        let walk = os(&["nao-cpg", "walk", "--preset", "table4"]);
        assert_eq!(expand_command_line(walk.clone()).unwrap(), walk);
        let evolve = os(&["nao-cpg", "evolve", "--preset", "paper", "--seed", "1"]);
        assert_eq!(
            expand_command_line(evolve).unwrap(),
            os(&["nao-cpg", "evolve", "--seed", "1"])
        );
        let mut walks = os(&["nao-cpg", "evolve"]);
        walks.extend(os(SearchPreset::DEFAULT.options()));
        assert_eq!(
            expand_command_line(os(&["nao-cpg", "evolve"])).unwrap(),
            walks
        );
    }
}
