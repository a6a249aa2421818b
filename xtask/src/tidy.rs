//! `cargo xtask tidy` and the test that runs it: the checks that keep ARCHITECTURE.md's
//! invariants true instead of merely stated.
//!
//! The rules: every `.rs` file opens with a `//!` line; files hold at most
//! [`MAX_FILE_LINES`] lines and functions at most [`MAX_FN_LINES`], except the offenders
//! listed with their sizes in `xtask/tidy-allow.toml`, a list that may only shrink; the crate
//! dependency rules, read from `cargo metadata`; no issue numbers in code or comments; every
//! path that ARCHITECTURE.md's code map names in backticks exists. Each checker is a function
//! of text (or of parsed metadata), so the unit tests below feed each one a bad input.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use anyhow::{bail, Context};
use regex::Regex;
use serde::Deserialize;
use syn::visit::{self, Visit};

/// Most lines a `.rs` file may hold.
pub const MAX_FILE_LINES: usize = 800;
/// Most lines a function may span, from its `fn` keyword to its closing brace.
pub const MAX_FN_LINES: usize = 150;
/// The allow-list of today's offenders, relative to the repository root.
const ALLOW_LIST: &str = "xtask/tidy-allow.toml";
/// The folders whose `.rs` files are checked, relative to the repository root.
const SOURCE_ROOTS: [&str; 4] = ["crates", "python", "validation", "xtask"];

/// The engine and the crates built on it.
const ABOVE_ENGINE: &[&str] = &[
    "caking-engine",
    "caking-scene",
    "caking-cli",
    "caking-validation",
    "xtask",
];
/// The crates below the engine, each with the crates it must never reach: the physics
/// and packing crates sit below the engine, the geometry crate below everything.
const LOWER_CRATES: [(&str, &[&str]); 3] = [
    ("caking-capillary", ABOVE_ENGINE),
    ("caking-packing", ABOVE_ENGINE),
    (
        "caking-geometry",
        &[
            "caking-capillary",
            "caking-packing",
            "caking-engine",
            "caking-scene",
            "caking-cli",
            "caking-validation",
            "xtask",
        ],
    ),
];
/// The crates that may know TOML.
const TOML_CRATES: [&str; 2] = ["caking-scene", "xtask"];
/// The crates that may use `anyhow` (applications, not libraries).
const ANYHOW_CRATES: [&str; 3] = ["caking-cli", "caking-validation", "xtask"];

/// A broken rule: where, and what to do about it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Finding {
    /// The file (with its line where there is one) or the crate.
    pub place: String,
    /// What is wrong.
    pub message: String,
}

impl Finding {
    fn new(place: impl Into<String>, message: impl Into<String>) -> Self {
        Finding {
            place: place.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.place, self.message)
    }
}

/// `cargo xtask tidy`: prints every finding (and the allow-list entries that could be
/// lowered), exits 1 when there is a finding.
pub fn main(args: &[String]) -> anyhow::Result<()> {
    if let Some(arg) = args.first() {
        eprintln!("cargo xtask tidy takes no options (got `{arg}`)");
        std::process::exit(2);
    }
    let report = check_repository(&repository_root())?;
    for note in &report.notes {
        println!("note: {note}");
    }
    for finding in &report.findings {
        println!("{finding}");
    }
    if report.findings.is_empty() {
        println!("tidy: no findings");
        Ok(())
    } else {
        eprintln!("tidy: {} finding(s)", report.findings.len());
        std::process::exit(1);
    }
}

/// The repository root (the folder above this crate).
pub fn repository_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask sits one folder below the repository root")
        .to_path_buf()
}

/// What a tidy run found.
#[derive(Debug, Default)]
pub struct Report {
    /// Broken rules: each fails the test.
    pub findings: Vec<Finding>,
    /// Advice that fails nothing (an allow-list entry that could be lowered).
    pub notes: Vec<String>,
}

/// Every check, on the repository at `root`.
pub fn check_repository(root: &Path) -> anyhow::Result<Report> {
    let allow_path = root.join(ALLOW_LIST);
    let allow_text =
        std::fs::read_to_string(&allow_path).with_context(|| format!("reading {}", allow_path.display()))?;
    let allow = AllowList::parse(&allow_text).with_context(|| format!("in {ALLOW_LIST}"))?;

    let mut report = Report::default();
    let mut file_lines = BTreeMap::new();
    let mut fn_lines = BTreeMap::new();
    for rel in rust_files(root)? {
        let text = std::fs::read_to_string(root.join(&rel)).with_context(|| format!("reading {rel}"))?;
        report.findings.extend(check_doc_header(&rel, &text));
        report.findings.extend(check_issue_numbers(&rel, &text));
        file_lines.insert(rel.clone(), text.lines().count());
        match function_lengths(&text) {
            Ok(lengths) => {
                for (name, lines) in lengths {
                    insert_unique(&mut fn_lines, format!("{rel}::{name}"), lines);
                }
            }
            Err(e) => report
                .findings
                .push(Finding::new(rel, format!("cannot be parsed: {e}"))),
        }
    }
    let files = check_sizes("file", MAX_FILE_LINES, &file_lines, &allow.file_lines);
    let fns = check_sizes("function", MAX_FN_LINES, &fn_lines, &allow.function_lines);
    for sizes in [files, fns] {
        report.findings.extend(sizes.findings);
        report.notes.extend(sizes.notes);
    }

    let crates = workspace_crates(root)?;
    report
        .findings
        .extend(check_dependencies(&crates, &allow.toml_dependents));

    let arch = std::fs::read_to_string(root.join("ARCHITECTURE.md")).context("reading ARCHITECTURE.md")?;
    report
        .findings
        .extend(check_code_map(&arch, |p| root.join(p).exists()));
    Ok(report)
}

/// The `.rs` files under [`SOURCE_ROOTS`], as sorted paths relative to `root` with `/`
/// separators (build folders named `target` skipped).
fn rust_files(root: &Path) -> anyhow::Result<Vec<String>> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<String>) -> anyhow::Result<()> {
        for entry in std::fs::read_dir(dir).with_context(|| format!("listing {}", dir.display()))? {
            let path = entry?.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "target") {
                    walk(&path, root, out)?;
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(root).expect("walked below the root");
                let parts: Vec<_> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy())
                    .collect();
                out.push(parts.join("/"));
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    for dir in SOURCE_ROOTS {
        walk(&root.join(dir), root, &mut out)?;
    }
    out.sort();
    Ok(out)
}

/// Inserts `value` under `key`, or under `key#2`, `key#3`... when a function of the same
/// qualified name already sits in the file.
fn insert_unique(map: &mut BTreeMap<String, usize>, key: String, value: usize) {
    if !map.contains_key(&key) {
        map.insert(key, value);
        return;
    }
    let mut k = 2;
    while map.contains_key(&format!("{key}#{k}")) {
        k += 1;
    }
    map.insert(format!("{key}#{k}"), value);
}

/// The rule that every file opens with a `//!` line saying what it is for.
pub fn check_doc_header(path: &str, text: &str) -> Option<Finding> {
    let first = text.lines().next().unwrap_or("");
    (!first.starts_with("//!")).then(|| {
        Finding::new(
            format!("{path}:1"),
            "the file does not open with a `//!` line saying what it is for",
        )
    })
}

/// The rule that code and comments carry no issue numbers (history belongs in git and
/// ARCHITECTURE.md): one finding per line that names one.
pub fn check_issue_numbers(path: &str, text: &str) -> Vec<Finding> {
    static ISSUE: OnceLock<Regex> = OnceLock::new();
    let issue = ISSUE.get_or_init(|| Regex::new(r"(?i)\bissues?\s*#?\s*\d+").expect("valid regex"));
    text.lines()
        .enumerate()
        .filter_map(|(i, line)| {
            let m = issue.find(line)?;
            Some(Finding::new(
                format!("{path}:{}", i + 1),
                format!(
                    "names an issue number (`{}`): say what the code does and why instead",
                    m.as_str()
                ),
            ))
        })
        .collect()
}

/// The length in lines of every function with a body in a Rust source text, each named
/// by its path inside the file (`module::Type::function`; nested functions under their
/// parent). A function spans its `fn` keyword's line to its closing brace's line, so doc
/// comments and attributes do not count. Functions written inside macro calls are not
/// seen.
pub fn function_lengths(text: &str) -> syn::Result<Vec<(String, usize)>> {
    let file = syn::parse_file(text)?;
    let mut lengths = FnLengths::default();
    lengths.visit_file(&file);
    Ok(lengths.out)
}

/// A syntax-tree walk that records each function's span.
#[derive(Default)]
struct FnLengths {
    scope: Vec<String>,
    out: Vec<(String, usize)>,
}

impl FnLengths {
    /// Records one function and walks into its body under its name.
    fn function(&mut self, sig: &syn::Signature, body: &syn::Block, walk: impl FnOnce(&mut Self)) {
        let first = sig.fn_token.span.start().line;
        let last = body.brace_token.span.close().end().line;
        let name = sig.ident.to_string();
        let qualified = self.scope.iter().chain([&name]).cloned().collect::<Vec<_>>();
        self.out.push((qualified.join("::"), last + 1 - first));
        self.scope.push(name);
        walk(self);
        self.scope.pop();
    }

    fn scoped(&mut self, name: String, walk: impl FnOnce(&mut Self)) {
        self.scope.push(name);
        walk(self);
        self.scope.pop();
    }
}

/// The name of an `impl` block's type: the last segment of its path.
fn type_name(ty: &syn::Type) -> String {
    match ty {
        syn::Type::Path(p) => p
            .path
            .segments
            .last()
            .map_or_else(|| "_".to_string(), |s| s.ident.to_string()),
        syn::Type::Reference(r) => type_name(&r.elem),
        _ => "_".to_string(),
    }
}

impl<'ast> Visit<'ast> for FnLengths {
    fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
        self.scoped(m.ident.to_string(), |s| visit::visit_item_mod(s, m));
    }

    fn visit_item_impl(&mut self, i: &'ast syn::ItemImpl) {
        self.scoped(type_name(&i.self_ty), |s| visit::visit_item_impl(s, i));
    }

    fn visit_item_trait(&mut self, t: &'ast syn::ItemTrait) {
        self.scoped(t.ident.to_string(), |s| visit::visit_item_trait(s, t));
    }

    fn visit_item_fn(&mut self, f: &'ast syn::ItemFn) {
        self.function(&f.sig, &f.block, |s| visit::visit_item_fn(s, f));
    }

    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        self.function(&f.sig, &f.block, |s| visit::visit_impl_item_fn(s, f));
    }

    fn visit_trait_item_fn(&mut self, f: &'ast syn::TraitItemFn) {
        match &f.default {
            Some(body) => self.function(&f.sig, body, |s| visit::visit_trait_item_fn(s, f)),
            None => visit::visit_trait_item_fn(self, f),
        }
    }
}

/// What a size check found.
#[derive(Debug, Default)]
pub struct SizeReport {
    /// New offenders, grown offenders, entries to remove.
    pub findings: Vec<Finding>,
    /// Allow-listed offenders that shrank but are still over the limit.
    pub notes: Vec<String>,
}

/// The size rule for one kind of thing (`file` or `function`): nothing over `limit`
/// unless `allowed` lists it, no allow-listed thing larger than its entry, and no entry
/// for a thing now within the limit or gone.
pub fn check_sizes(
    kind: &str,
    limit: usize,
    measured: &BTreeMap<String, usize>,
    allowed: &BTreeMap<String, usize>,
) -> SizeReport {
    let mut report = SizeReport::default();
    for (name, &lines) in measured {
        match allowed.get(name) {
            None if lines > limit => report.findings.push(Finding::new(
                name,
                format!("{kind} of {lines} lines, over the limit of {limit}: split it"),
            )),
            Some(&entry) if lines > entry => report.findings.push(Finding::new(
                name,
                format!(
                    "{kind} grew to {lines} lines, over its allow-list entry of {entry} in \
                     {ALLOW_LIST} (the list may only shrink): split it"
                ),
            )),
            Some(_) if lines <= limit => report.findings.push(Finding::new(
                name,
                format!(
                    "{kind} of {lines} lines is now within the limit of {limit}: remove its \
                     entry from {ALLOW_LIST}"
                ),
            )),
            Some(&entry) if lines < entry => report.notes.push(format!(
                "{name}: {kind} of {lines} lines, its entry in {ALLOW_LIST} says {entry}: \
                 lower the entry"
            )),
            _ => {}
        }
    }
    for name in allowed.keys().filter(|n| !measured.contains_key(*n)) {
        report.findings.push(Finding::new(
            name,
            format!("no such {kind} any more: remove its entry from {ALLOW_LIST}"),
        ));
    }
    report
}

/// The committed allow-list: today's offenders, each with its current size or reason.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AllowList {
    /// Files over [`MAX_FILE_LINES`], by path, with their line counts.
    #[serde(default)]
    pub file_lines: BTreeMap<String, usize>,
    /// Functions over [`MAX_FN_LINES`], by `path::qualified::name`, with their lengths.
    #[serde(default)]
    pub function_lines: BTreeMap<String, usize>,
    /// Crates other than [`TOML_CRATES`] that depend on `toml` today, with the reason.
    #[serde(default)]
    pub toml_dependents: BTreeMap<String, String>,
}

impl AllowList {
    /// Parses the allow-list's TOML text.
    pub fn parse(text: &str) -> anyhow::Result<Self> {
        Ok(toml::from_str(text)?)
    }
}

/// A workspace crate as `cargo metadata` describes it: its name and its declared
/// dependencies.
#[derive(Debug, Clone, Deserialize)]
pub struct Crate {
    /// The package name.
    pub name: String,
    /// The dependencies its manifest declares.
    pub dependencies: Vec<Dependency>,
}

/// One declared dependency.
#[derive(Debug, Clone, Deserialize)]
pub struct Dependency {
    /// The depended-on package's name.
    pub name: String,
    /// `None` for a normal dependency, `Some("dev")` or `Some("build")` otherwise.
    pub kind: Option<String>,
}

impl Dependency {
    fn is_normal_or_build(&self) -> bool {
        self.kind.as_deref() != Some("dev")
    }
}

/// The workspace's crates, from `cargo metadata --no-deps`.
pub fn workspace_crates(root: &Path) -> anyhow::Result<Vec<Crate>> {
    #[derive(Deserialize)]
    struct Metadata {
        packages: Vec<Crate>,
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(root)
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!("cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let metadata: Metadata = serde_json::from_slice(&out.stdout).context("parsing cargo metadata's JSON")?;
    Ok(metadata.packages)
}

/// The dependency rules: each of [`LOWER_CRATES`] reaches none of its forbidden crates
/// (directly by any kind of dependency, or through another workspace crate's normal dependencies); only
/// [`TOML_CRATES`] and the allow-listed crates depend on `toml` (and an allow-listed crate
/// that no longer does must leave the list); only [`ANYHOW_CRATES`] depend on `anyhow`
/// outside their tests.
pub fn check_dependencies(crates: &[Crate], toml_allowed: &BTreeMap<String, String>) -> Vec<Finding> {
    let mut findings = Vec::new();
    let by_name: BTreeMap<&str, &Crate> = crates.iter().map(|c| (c.name.as_str(), c)).collect();
    for (lower, forbidden) in LOWER_CRATES {
        let Some(start) = by_name.get(lower) else {
            continue;
        };
        // Breadth-first from the crate's own dependencies, remembering who led where.
        let mut came_from: BTreeMap<&str, &str> = BTreeMap::new();
        let mut queue: VecDeque<&str> = VecDeque::new();
        for d in &start.dependencies {
            if came_from.insert(&d.name, lower).is_none() {
                queue.push_back(&d.name);
            }
        }
        while let Some(name) = queue.pop_front() {
            if forbidden.contains(&name) {
                let mut chain = vec![name];
                let mut at = name;
                while at != lower {
                    at = came_from[at];
                    chain.push(at);
                }
                chain.reverse();
                findings.push(Finding::new(
                    lower,
                    format!(
                        "depends on {name} ({}): {lower} sits below it",
                        chain.join(" -> ")
                    ),
                ));
                continue;
            }
            let Some(c) = by_name.get(name) else {
                continue;
            };
            for d in c.dependencies.iter().filter(|d| d.is_normal_or_build()) {
                if d.name != lower && !came_from.contains_key(d.name.as_str()) {
                    came_from.insert(&d.name, name);
                    queue.push_back(&d.name);
                }
            }
        }
    }
    let mut toml_users = BTreeSet::new();
    for c in crates {
        // A test may read its data as TOML; the code users run may not.
        if c.dependencies
            .iter()
            .any(|d| d.name == "toml" && d.is_normal_or_build())
        {
            toml_users.insert(c.name.as_str());
            if !TOML_CRATES.contains(&c.name.as_str()) && !toml_allowed.contains_key(&c.name) {
                findings.push(Finding::new(
                    &c.name,
                    "depends on toml: only caking-scene (and xtask) know TOML",
                ));
            }
        }
        let anyhow = c
            .dependencies
            .iter()
            .any(|d| d.name == "anyhow" && d.is_normal_or_build());
        if anyhow && !ANYHOW_CRATES.contains(&c.name.as_str()) {
            findings.push(Finding::new(
                &c.name,
                "a library crate depends on anyhow: return a concrete error enum",
            ));
        }
    }
    for name in toml_allowed.keys().filter(|n| !toml_users.contains(n.as_str())) {
        findings.push(Finding::new(
            name,
            format!("no longer depends on toml: remove it from [toml_dependents] in {ALLOW_LIST}"),
        ));
    }
    findings
}

/// The rule that every path ARCHITECTURE.md's code map (the `## Code map` section) names
/// in backticks exists. A path inside a top-level bullet that opens with a folder (such as
/// `crates/caking-engine/`) may be written relative to that folder; a path leaving the
/// repository (`..`) is a finding, since the repository stands alone.
pub fn check_code_map(architecture: &str, exists: impl Fn(&str) -> bool) -> Vec<Finding> {
    static TICKS: OnceLock<Regex> = OnceLock::new();
    let ticks = TICKS.get_or_init(|| Regex::new(r"`([^`\n]+)`").expect("valid regex"));
    let mut findings = Vec::new();
    let Some(start) = architecture.find("\n## Code map") else {
        return vec![Finding::new("ARCHITECTURE.md", "has no `## Code map` section")];
    };
    // The heading's line number: the newlines before it, plus the one `start` points at.
    let line_offset = architecture[..start].matches('\n').count() + 2;
    let section = &architecture[start + 1..];
    let section = section[1..]
        .find("\n## ")
        .map_or(section, |end| &section[..end + 1]);
    let mut base = String::new();
    for (i, line) in section.lines().enumerate() {
        let tokens: Vec<&str> = ticks
            .captures_iter(line)
            .map(|c| c.get(1).unwrap().as_str())
            .collect();
        if line.starts_with("- ") {
            // A top-level bullet: its base folder is the path it opens with, if any.
            base = match (line.strip_prefix("- `"), tokens.first()) {
                (Some(_), Some(first)) if first.ends_with('/') => first.to_string(),
                _ => String::new(),
            };
        }
        for token in tokens.into_iter().filter(|t| is_path_like(t)) {
            let place = format!("ARCHITECTURE.md:{}", line_offset + i);
            if token.split('/').any(|part| part == "..") {
                findings.push(Finding::new(
                    place,
                    format!("`{token}` lies outside the repository: move what it names in"),
                ));
            } else if !exists(token) && (base.is_empty() || !exists(&format!("{base}{token}"))) {
                let also = if base.is_empty() {
                    String::new()
                } else {
                    format!(" (nor under `{base}`)")
                };
                findings.push(Finding::new(
                    place,
                    format!("the code map names `{token}`, which does not exist{also}"),
                ));
            }
        }
    }
    findings
}

/// Whether a backticked token reads as a path: path characters only, with a `/` or a
/// source or document extension (so `cargo xtask validate` and `Simulation<C, W>` are not).
fn is_path_like(token: &str) -> bool {
    let chars_ok = token
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "_-./".contains(c));
    let looks = token.contains('/') || [".rs", ".toml", ".md"].iter().any(|ext| token.ends_with(ext));
    chars_ok && looks
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The repository keeps every rule (run `cargo xtask tidy` for the same list).
    #[test]
    fn repository_is_tidy() {
        let report = check_repository(&repository_root()).expect("tidy can read the repository");
        let list: Vec<String> = report.findings.iter().map(|f| f.to_string()).collect();
        assert!(list.is_empty(), "tidy findings:\n{}", list.join("\n"));
    }

    #[test]
    fn a_file_without_a_doc_line_is_found() {
        assert!(check_doc_header("a.rs", "//! What it is for.\nfn f() {}\n").is_none());
        assert!(check_doc_header("a.rs", "/// An item doc.\nfn f() {}\n").is_some());
        assert!(check_doc_header("a.rs", "\n//! Too late.\n").is_some());
        assert!(check_doc_header("a.rs", "").is_some());
    }

    #[test]
    fn issue_numbers_are_found_in_comments_and_code() {
        // The inputs are assembled at run time so that this file holds none.
        let word = "Issue";
        let bad = format!(
            "//! Fine.\n// {word} 3: a check.\nlet s = \"{} #12\";\n",
            word.to_lowercase()
        );
        let found = check_issue_numbers("a.rs", &bad);
        let places: Vec<&str> = found.iter().map(|f| f.place.as_str()).collect();
        assert_eq!(places, ["a.rs:2", "a.rs:3"]);
        assert_eq!(
            check_issue_numbers("a.rs", &format!("// {word}s 2 and 3.\n")).len(),
            1
        );
        let fine = "//! An issue with the gap.\n// Reissue 3 times? no: tissue3 either.\n";
        assert!(check_issue_numbers("a.rs", fine).is_empty());
    }

    #[test]
    fn function_lengths_span_fn_to_closing_brace_and_ignore_braces_in_strings() {
        let text = r##"//! A test input.
/// Doc lines do not count.
#[inline]
fn short() {}

mod m {
    struct S;
    impl S {
        fn method(&self) -> &'static str {
            let _c = '{';
            // A brace in a comment: {
            "}}} r#\"{\"#"
        }
    }
    fn outer() {
        fn inner() {
        }
    }
}
"##;
        let lengths = function_lengths(text).unwrap();
        assert_eq!(
            lengths,
            [
                ("short".to_string(), 1),
                ("m::S::method".to_string(), 5),
                ("m::outer".to_string(), 4),
                ("m::outer::inner".to_string(), 2),
            ]
        );
        assert!(function_lengths("fn broken( {").is_err());
    }

    #[test]
    fn size_rules_fail_new_grown_shrunk_below_limit_and_stale_entries() {
        let measured: BTreeMap<String, usize> = [
            ("new", 12),
            ("grown", 15),
            ("same", 13),
            ("shrunk", 11),
            ("fixed", 9),
            ("small", 3),
        ]
        .map(|(k, v)| (k.to_string(), v))
        .into();
        let allowed: BTreeMap<String, usize> = [
            ("grown", 14),
            ("same", 13),
            ("shrunk", 12),
            ("fixed", 11),
            ("gone", 20),
        ]
        .map(|(k, v)| (k.to_string(), v))
        .into();
        let report = check_sizes("file", 10, &measured, &allowed);
        let mut places: Vec<&str> = report.findings.iter().map(|f| f.place.as_str()).collect();
        places.sort();
        assert_eq!(places, ["fixed", "gone", "grown", "new"]);
        assert_eq!(report.notes.len(), 1);
        assert!(report.notes[0].starts_with("shrunk:"));
    }

    fn dep(name: &str, kind: Option<&str>) -> Dependency {
        Dependency {
            name: name.to_string(),
            kind: kind.map(str::to_string),
        }
    }

    fn krate(name: &str, deps: &[(&str, Option<&str>)]) -> Crate {
        Crate {
            name: name.to_string(),
            dependencies: deps.iter().map(|&(n, k)| dep(n, k)).collect(),
        }
    }

    #[test]
    fn dependency_rules_fail_each_broken_rule() {
        let good = [
            krate("caking-capillary", &[("thiserror", None)]),
            krate("caking-packing", &[("rand_chacha", None)]),
            krate(
                "caking-engine",
                &[("caking-capillary", None), ("caking-packing", Some("dev"))],
            ),
            krate("caking-scene", &[("caking-engine", None), ("toml", None)]),
            krate("caking-cli", &[("caking-scene", None), ("anyhow", None)]),
            krate("xtask", &[("toml", None), ("anyhow", None)]),
        ];
        assert!(check_dependencies(&good, &BTreeMap::new()).is_empty());

        // The packing crate reaches the engine through a helper crate.
        let mut through = good.to_vec();
        through[1] = krate("caking-packing", &[("helper", Some("dev"))]);
        through.push(krate("helper", &[("caking-engine", None)]));
        let found = check_dependencies(&through, &BTreeMap::new());
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(found[0]
            .message
            .contains("caking-packing -> helper -> caking-engine"));

        // The physics crate depends on the scene crate directly.
        let mut direct = good.to_vec();
        direct[0] = krate("caking-capillary", &[("caking-scene", Some("dev"))]);
        assert_eq!(
            check_dependencies(&direct, &BTreeMap::new())[0].place,
            "caking-capillary"
        );

        // The geometry crate depends on the packing crate.
        let mut geometry = good.to_vec();
        geometry.push(krate("caking-geometry", &[("caking-packing", None)]));
        assert_eq!(
            check_dependencies(&geometry, &BTreeMap::new())[0].place,
            "caking-geometry"
        );

        // toml outside the scene crate, unless allow-listed; a stale entry fails too.
        let mut toml = good.to_vec();
        toml[2].dependencies.push(dep("toml", None));
        assert_eq!(
            check_dependencies(&toml, &BTreeMap::new())[0].place,
            "caking-engine"
        );
        let allowed: BTreeMap<String, String> = [("caking-engine".to_string(), "reason".to_string())].into();
        assert!(check_dependencies(&toml, &allowed).is_empty());
        assert_eq!(check_dependencies(&good, &allowed)[0].place, "caking-engine");
        let mut toml_in_tests = good.to_vec();
        toml_in_tests[2].dependencies.push(dep("toml", Some("dev")));
        assert!(check_dependencies(&toml_in_tests, &BTreeMap::new()).is_empty());

        // anyhow in a library crate, but not as a dev-dependency.
        let mut anyhow = good.to_vec();
        anyhow[3].dependencies.push(dep("anyhow", Some("dev")));
        assert!(check_dependencies(&anyhow, &BTreeMap::new()).is_empty());
        anyhow[3].dependencies.push(dep("anyhow", None));
        assert_eq!(
            check_dependencies(&anyhow, &BTreeMap::new())[0].place,
            "caking-scene"
        );
    }

    #[test]
    fn code_map_paths_must_exist_relative_to_root_or_bullet_folder() {
        let arch = "# A\n`gone.rs` before the map is not checked.\n\n## Code map\n\n\
            - `crates/a/` — a crate: `src/lib.rs`, `src/missing.rs`, `Composed<N, T>`,\n  \
            `cargo xtask validate`, `scenes/x.toml`.\n\
            - `scenes/` — `../outside/physics.md`.\n\n## Invariants\n\n`also-gone.rs`\n";
        let existing = ["crates/a/", "crates/a/src/lib.rs", "scenes/x.toml", "scenes/"];
        let found = check_code_map(arch, |p| existing.contains(&p));
        let messages: Vec<String> = found.iter().map(|f| f.to_string()).collect();
        assert_eq!(messages.len(), 2, "{messages:#?}");
        assert!(
            messages[0].starts_with("ARCHITECTURE.md:6: ") && messages[0].contains("`src/missing.rs`"),
            "{messages:#?}"
        );
        assert!(
            messages[1].starts_with("ARCHITECTURE.md:8: ") && messages[1].contains("outside"),
            "{messages:#?}"
        );
        assert_eq!(check_code_map("# A\n", |_| true).len(), 1);
    }
}
