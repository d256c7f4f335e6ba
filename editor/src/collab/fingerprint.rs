//! The scene's fingerprint: a content hash of every file the scene was made from — each scene
//! file's text as read, and each mesh class's geometry as loaded — by the path relative to
//! the scene's folder. Two clients of one shared building must have the same.

use std::collections::BTreeMap;

use walkedit_engine::database::WorldDb;
use walkedit_engine::scene::ClassSource;

/// FNV-1a 64 of `bytes`, continuing from `h`.
fn fnv(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The FNV-1a basis.
const BASIS: u64 = 0xcbf2_9ce4_8422_2325;

/// The fingerprint of `db`'s scene (path → 16 hex digits).
#[must_use]
pub fn fingerprint(db: &WorldDb) -> BTreeMap<String, String> {
    let scene = &db.scene;
    let mut out = BTreeMap::new();
    for (file, text) in scene.files.iter().zip(&scene.texts) {
        out.insert(
            file.display.clone(),
            format!("{:016x}", fnv(BASIS, text.as_bytes())),
        );
    }
    for def in &scene.ast.classes {
        let ClassSource::Mesh { path, .. } = &def.source else {
            continue;
        };
        let Some(class) = db.classes.iter().find(|c| c.name == def.name) else {
            continue;
        };
        let mesh = &class.mesh;
        let mut h = BASIS;
        for p in &mesh.positions {
            for v in p.to_array() {
                h = fnv(h, &v.to_bits().to_le_bytes());
            }
        }
        for c in &mesh.colors {
            for v in c {
                h = fnv(h, &v.to_bits().to_le_bytes());
            }
        }
        for i in &mesh.indices {
            h = fnv(h, &i.to_le_bytes());
        }
        let shown = path
            .strip_prefix(&scene.root_dir)
            .unwrap_or(path)
            .to_string_lossy()
            .replace('\\', "/");
        let entry = out.entry(shown).or_insert_with(String::new);
        // Two classes of one file (different scales) fold into one entry.
        let folded = u64::from_str_radix(entry, 16).map_or(h, |e| fnv(e, &h.to_le_bytes()));
        *entry = format!("{folded:016x}");
    }
    out
}
