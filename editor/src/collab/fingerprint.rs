//! The scene's fingerprint: a content hash of every file the scene was made from — each scene
//! file's text as read, and each mesh class's geometry as loaded — by the path relative to
//! the scene's folder. Two clients of one shared building must have the same.

use std::collections::BTreeMap;

use walkedit_ecs::StateHasher;
use walkedit_engine::database::WorldDb;
use walkedit_engine::scene::ClassSource;

/// The fingerprint of `db`'s scene (path → 16 hex digits, FNV-1a 64 of the content).
#[must_use]
pub fn fingerprint(db: &WorldDb) -> BTreeMap<String, String> {
    let scene = &db.scene;
    let mut hashes: BTreeMap<String, StateHasher> = BTreeMap::new();
    for (file, text) in scene.files.iter().zip(&scene.texts) {
        hashes
            .entry(file.display.clone())
            .or_default()
            .write(text.as_bytes());
    }
    for def in &scene.ast.classes {
        let ClassSource::Mesh { path, .. } = &def.source else {
            continue;
        };
        let Some(class) = db.classes.iter().find(|c| c.name == def.name) else {
            continue;
        };
        let shown = path
            .strip_prefix(&scene.root_dir)
            .unwrap_or(path)
            .to_string_lossy()
            .replace('\\', "/");
        // Two classes of one file (different scales) feed one entry.
        let h = hashes.entry(shown).or_default();
        let mesh = &class.mesh;
        for p in &mesh.positions {
            for v in p.to_array() {
                h.write(&v.to_bits().to_le_bytes());
            }
        }
        for c in &mesh.colors {
            for v in c {
                h.write(&v.to_bits().to_le_bytes());
            }
        }
        for i in &mesh.indices {
            h.write(&i.to_le_bytes());
        }
    }
    hashes
        .into_iter()
        .map(|(path, h)| (path, format!("{:016x}", h.finish())))
        .collect()
}
