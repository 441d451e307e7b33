//! A small argument reader: positional arguments plus `--name value` options and flags.

use crate::commands::CliError;
use std::collections::HashMap;

pub struct Args {
    pub positional: Vec<String>,
    options: HashMap<String, String>,
    flags: Vec<String>,
}

impl Args {
    /// `value_options` take a value (`--time 0.5`, `-o out.png`); `flags` take none.
    pub fn parse(argv: &[String], value_options: &[&str], flags: &[&str]) -> Result<Self, CliError> {
        let mut args = Self { positional: Vec::new(), options: HashMap::new(), flags: Vec::new() };
        let mut it = argv.iter();
        while let Some(arg) = it.next() {
            if value_options.contains(&arg.as_str()) {
                let value = it.next().ok_or_else(|| CliError::Usage(format!("{arg} needs a value")))?;
                args.options.insert(arg.clone(), value.clone());
            } else if flags.contains(&arg.as_str()) {
                args.flags.push(arg.clone());
            } else if arg.starts_with('-') && arg.len() > 1 {
                return Err(CliError::Usage(format!("unknown option {arg}")));
            } else {
                args.positional.push(arg.clone());
            }
        }
        Ok(args)
    }

    pub fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }

    pub fn get(&self, name: &str) -> Option<&str> {
        self.options.get(name).map(String::as_str)
    }

    pub fn number<T: std::str::FromStr>(&self, name: &str, default: T) -> Result<T, CliError> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => v.parse().map_err(|_| CliError::Usage(format!("{name} expects a number, got '{v}'"))),
        }
    }

    /// The one positional argument (the input file).
    pub fn input(&self) -> Result<&str, CliError> {
        match self.positional.as_slice() {
            [one] => Ok(one),
            [] => Err(CliError::Usage("missing the input file".into())),
            more => Err(CliError::Usage(format!("expected one input file, got {}", more.len()))),
        }
    }
}
