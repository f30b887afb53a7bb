//! A subcommand's words, read strictly (lexopt): each subcommand declares the options it takes;
//! an unknown option, an option without its value, a value given to a flag, or an argument too
//! many is a usage error that names it (`linklab` exits 2), so that a typo such as `--cvs` can
//! never run as if it were not there — as the design file refuses unknown fields.

use std::collections::HashMap;

use crate::failure::Failure;

/// What a subcommand takes.
pub struct Spec {
    /// `linklab convert dh --robot …`: the words before the options, for messages.
    pub command: &'static str,
    /// Options without a value (`--csv`).
    pub flags: &'static [&'static str],
    /// Options with a value (`--robot FILE`), which may also be written `--robot=FILE`.
    pub options: &'static [&'static str],
    /// Plain arguments it takes at most.
    pub max_positionals: usize,
    /// Its usage line(s), printed with every usage error.
    pub usage: &'static str,
}

/// The words of one invocation, as read against its [`Spec`].
#[derive(Debug, Default)]
pub struct Args {
    flags: Vec<&'static str>,
    values: HashMap<&'static str, String>,
    positionals: Vec<String>,
}

impl Args {
    /// Reads `words` (the ones after the subcommand) against `spec`.
    pub fn parse(words: &[String], spec: &Spec) -> Result<Args, Failure> {
        let usage = |message: String| Failure::Usage {
            message: format!("{}: {message}", spec.command),
            usage: spec.usage,
        };
        let mut parser = lexopt::Parser::from_args(words.iter().cloned());
        let mut out = Args::default();
        loop {
            let arg = parser.next().map_err(|e| usage(e.to_string()))?;
            match arg {
                None => return Ok(out),
                Some(lexopt::Arg::Long(name)) => {
                    let option = format!("--{name}");
                    if let Some(&flag) = spec.flags.iter().find(|f| **f == option) {
                        out.flags.push(flag);
                    } else if let Some(&opt) = spec.options.iter().find(|o| **o == option) {
                        let value = parser
                            .value()
                            .map_err(|_| usage(format!("{option} needs a value")))?;
                        let value = value
                            .into_string()
                            .map_err(|_| usage(format!("the value of {option} is not text")))?;
                        if out.values.insert(opt, value).is_some() {
                            return Err(usage(format!("{option} is given twice")));
                        }
                    } else {
                        return Err(usage(format!("unknown option {option}")));
                    }
                }
                Some(lexopt::Arg::Short(c)) => return Err(usage(format!("unknown option -{c}"))),
                Some(lexopt::Arg::Value(v)) => {
                    let v = v.to_string_lossy().into_owned();
                    if out.positionals.len() == spec.max_positionals {
                        return Err(usage(format!("unexpected argument {v:?}")));
                    }
                    out.positionals.push(v);
                }
            }
        }
    }

    /// Whether flag `name` was given.
    pub fn flag(&self, name: &str) -> bool {
        self.flags.contains(&name)
    }

    /// The value of option `name`, if given.
    pub fn value(&self, name: &str) -> Option<&str> {
        self.values.get(name).map(String::as_str)
    }

    /// The value of option `name`, which `spec` requires.
    pub fn required(&self, name: &str, spec: &Spec) -> Result<&str, Failure> {
        self.value(name).ok_or_else(|| Failure::Usage {
            message: format!("{}: missing {name}", spec.command),
            usage: spec.usage,
        })
    }

    /// The `k`-th plain argument, if given.
    pub fn positional(&self, k: usize) -> Option<&str> {
        self.positionals.get(k).map(String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: Spec = Spec {
        command: "plan",
        flags: &["--csv"],
        options: &["--robot"],
        max_positionals: 1,
        usage: "usage: linklab plan --robot FILE [--csv]",
    };

    fn words(w: &[&str]) -> Vec<String> {
        w.iter().map(|s| s.to_string()).collect()
    }

    fn message(w: &[&str]) -> String {
        match Args::parse(&words(w), &SPEC) {
            Err(Failure::Usage { message, .. }) => message,
            Err(_) => panic!("not a usage error"),
            Ok(a) => panic!("accepted: {a:?}"),
        }
    }

    #[test]
    fn options_flags_and_positionals_are_read_in_any_order() {
        let a = Args::parse(&words(&["x.txt", "--csv", "--robot=a.json"]), &SPEC).unwrap();
        assert!(a.flag("--csv"));
        assert_eq!(a.value("--robot"), Some("a.json"));
        assert_eq!(a.positional(0), Some("x.txt"));
        let a = Args::parse(&words(&["--robot", "preset:ur5"]), &SPEC).unwrap();
        assert!(!a.flag("--csv"));
        assert_eq!(a.required("--robot", &SPEC).unwrap(), "preset:ur5");
    }

    #[test]
    fn every_other_word_is_a_usage_error_that_names_it() {
        assert_eq!(message(&["--cvs"]), "plan: unknown option --cvs");
        assert_eq!(message(&["-x"]), "plan: unknown option -x");
        assert_eq!(message(&["--robot"]), "plan: --robot needs a value");
        assert_eq!(message(&["a", "b"]), "plan: unexpected argument \"b\"");
        assert_eq!(
            message(&["--robot", "a", "--robot", "b"]),
            "plan: --robot is given twice"
        );
        assert!(message(&["--csv=yes"]).starts_with("plan: "));
        let none = Args::parse(&[], &SPEC).unwrap();
        assert!(matches!(
            none.required("--robot", &SPEC),
            Err(Failure::Usage { message, .. }) if message == "plan: missing --robot"
        ));
    }
}
