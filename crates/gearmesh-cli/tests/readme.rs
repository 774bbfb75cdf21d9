//! The README's input-key and output-column references are the generated ones
//! (`GEARMESH_UPDATE_GOLDEN=1` rewrites them in place), and the README keeps its set-up commands.

use std::path::Path;

fn section(readme: &str, name: &str) -> (usize, usize) {
    let begin = format!("<!-- {name}:begin -->\n");
    let end = format!("<!-- {name}:end -->");
    let b = readme
        .find(&begin)
        .unwrap_or_else(|| panic!("README lacks {begin}"))
        + begin.len();
    let e = readme
        .find(&end)
        .unwrap_or_else(|| panic!("README lacks {end}"));
    (b, e)
}

#[test]
fn readme_references_are_generated() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md");
    let mut readme = std::fs::read_to_string(&path).unwrap();
    let update = std::env::var_os("GEARMESH_UPDATE_GOLDEN").is_some();
    for (name, generated) in [
        ("keys", gearmesh_report::reference::keys_markdown()),
        ("columns", gearmesh_report::reference::columns_markdown()),
    ] {
        let (b, e) = section(&readme, name);
        if update {
            readme.replace_range(b..e, &generated);
        } else {
            assert_eq!(
                &readme[b..e],
                generated,
                "README {name} reference is stale: rerun with GEARMESH_UPDATE_GOLDEN=1"
            );
        }
    }
    if update {
        std::fs::write(&path, &readme).unwrap();
    }
    assert!(readme.contains("cargo run --release -p gearmesh-cli -- run"));
    assert!(readme.contains("bash .ci/run"));
}

/// The README's `[tolerance]` snippet is the table of the example it shows, word for word.
#[test]
fn readme_tolerance_snippet_is_the_example() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let example = std::fs::read_to_string(root.join("examples/tolerance_relief.toml")).unwrap();
    let table = |s: &str| -> String {
        let start = s.find("[tolerance]").expect("a [tolerance] table");
        let rest = &s[start..];
        let end = rest.find("\n]\n").expect("the end of vary") + 3;
        rest[..end].to_string()
    };
    assert_eq!(table(&readme), table(&example));
}

/// Commands the docs show exist: the tooth outline is `check --tooth-outline`, and the
/// completions line creates its folder first.
#[test]
fn documented_commands_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let tooth = std::fs::read_to_string(root.join("docs/tooth_form.md")).unwrap();
    assert!(!tooth.contains("gearmesh tooth-outline"));
    assert!(tooth.contains("gearmesh check CONFIG --tooth-outline DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let line = readme
        .lines()
        .find(|l| l.contains("gearmesh completions bash >"))
        .unwrap();
    assert!(line.starts_with("mkdir -p "), "{line}");
}
