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
        ("keys", gearmesh_cli::reference::keys_markdown()),
        ("columns", gearmesh_cli::reference::columns_markdown()),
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
