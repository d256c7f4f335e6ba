//! The Luau examples of `docs/plugins.md` that register something load as written.

mod support;

#[test]
fn the_documented_registrations_load() {
    let docs = std::fs::read_to_string(support::plugins_dir().join("../docs/plugins.md"))
        .expect("docs/plugins.md");
    let blocks: Vec<&str> = docs
        .split("```lua\n")
        .skip(1)
        .filter_map(|b| b.split("```").next())
        .filter(|b| b.contains("walkedit.relocation(\"") || b.contains("walkedit.system(\""))
        .filter(|b| !b.contains("..."))
        .collect();
    assert!(blocks.len() >= 2, "the documented examples: {blocks:?}");
    for block in blocks {
        let plugin =
            support::from_source("docs.luau", block).unwrap_or_else(|e| panic!("{e}\n{block}"));
        assert!(
            !plugin.procedures().is_empty() || !plugin.system_names().is_empty(),
            "{block}"
        );
    }
}
