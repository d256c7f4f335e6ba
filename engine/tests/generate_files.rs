//! `write_to` puts `<preset>.walk` at the top of the folder with every file it includes, and
//! OBJ/MTL models that read back (with a small OBJ reader here) to exactly the class meshes'
//! triangles and colours.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::Vec3;
use walkedit_engine::generate::{generate, Preset};
use walkedit_engine::scene::{ClassSource, UpAxis};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("walkedit-gen-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Triangles read from an OBJ and its MTL.
struct ObjRead {
    /// Corners.
    tris: Vec<[Vec3; 3]>,
    /// Corner normals.
    norms: Vec<[Vec3; 3]>,
    /// Diffuse colour of each triangle's material.
    colors: Vec<[f32; 3]>,
}

fn read_obj(path: &Path) -> ObjRead {
    let text = std::fs::read_to_string(path).unwrap();
    let dir = path.parent().unwrap();
    let mut kd: HashMap<String, [f32; 3]> = HashMap::new();
    let (mut v, mut vn) = (Vec::new(), Vec::new());
    let (mut tris, mut norms, mut colors) = (Vec::new(), Vec::new(), Vec::new());
    let mut current = [f32::NAN; 3];
    let vec3 = |t: &[&str]| {
        Vec3::new(
            t[0].parse().unwrap(),
            t[1].parse().unwrap(),
            t[2].parse().unwrap(),
        )
    };
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first().copied() {
            Some("mtllib") => {
                let mtl = std::fs::read_to_string(dir.join(t[1])).unwrap();
                let mut name = String::new();
                for l in mtl.lines() {
                    let m: Vec<&str> = l.split_whitespace().collect();
                    match m.first().copied() {
                        Some("newmtl") => name = m[1].to_string(),
                        Some("Kd") => {
                            kd.insert(name.clone(), [m[1], m[2], m[3]].map(|s| s.parse().unwrap()));
                        }
                        _ => {}
                    }
                }
            }
            Some("v") => v.push(vec3(&t[1..])),
            Some("vn") => vn.push(vec3(&t[1..])),
            Some("usemtl") => current = kd[t[1]],
            Some("f") => {
                assert_eq!(t.len(), 4, "triangles only");
                let idx: Vec<(usize, usize)> = t[1..]
                    .iter()
                    .map(|c| {
                        let (a, b) = c.split_once("//").unwrap();
                        (
                            a.parse::<usize>().unwrap() - 1,
                            b.parse::<usize>().unwrap() - 1,
                        )
                    })
                    .collect();
                tris.push([v[idx[0].0], v[idx[1].0], v[idx[2].0]]);
                norms.push([vn[idx[0].1], vn[idx[1].1], vn[idx[2].1]]);
                colors.push(current);
            }
            _ => {}
        }
    }
    ObjRead {
        tris,
        norms,
        colors,
    }
}

#[test]
fn written_models_read_back_to_the_class_meshes() {
    let dir = scratch("obj");
    let g = generate(Preset::Hall, 3);
    let root = g.write_to(&dir).unwrap();
    assert_eq!(root, dir.join("hall.walk"));
    assert!(g
        .ast
        .classes
        .iter()
        .any(|c| matches!(c.source, ClassSource::Mesh { up: UpAxis::Y, .. })));
    for c in &g.ast.classes {
        let ClassSource::Mesh { path, up, .. } = &c.source else {
            continue;
        };
        let mesh = g.mesh(&c.name).expect("a mesh for every mesh class");
        let ObjRead {
            tris,
            norms,
            colors,
        } = read_obj(&dir.join("models").join(path));
        assert_eq!(tris.len(), mesh.triangle_count(), "{}", c.name);
        // The loader's Y-up conversion: (x, y, z) ↦ (x, −z, y).
        let to_world = |p: Vec3| match up {
            UpAxis::Z => p,
            UpAxis::Y => Vec3::new(p.x, -p.z, p.y),
        };
        for (i, ((t, n), col)) in tris.iter().zip(&norms).zip(&colors).enumerate() {
            let want = mesh.triangle(i);
            let ids = &mesh.indices[i * 3..i * 3 + 3];
            for k in 0..3 {
                assert_eq!(to_world(t[k]), want[k], "{} triangle {i}", c.name);
                assert_eq!(
                    to_world(n[k]),
                    mesh.normals[ids[k] as usize],
                    "{} normal {i}",
                    c.name
                );
                assert_eq!(*col, mesh.colors[ids[k] as usize], "{} colour {i}", c.name);
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_root_file_is_at_the_top_and_everything_it_names_exists() {
    for preset in Preset::ALL {
        let dir = scratch(preset.name());
        let g = generate(preset, 1);
        let root = g.write_to(&dir).unwrap();
        assert_eq!(root, dir.join(format!("{preset}.walk")));
        let top: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".walk"))
            .collect();
        assert_eq!(
            top,
            [format!("{preset}.walk")],
            "{preset}: one root file at the top"
        );
        let mut includes = 0;
        for line in std::fs::read_to_string(&root).unwrap().lines() {
            if let Some(rest) = line.strip_prefix("include ") {
                let p = rest.trim_matches('"');
                assert!(dir.join(p).is_file(), "{preset}: missing {p}");
                includes += 1;
            }
        }
        assert_eq!(includes, g.files.len() - 1, "{preset}");
        for f in &g.files {
            assert_eq!(std::fs::read_to_string(dir.join(&f.path)).unwrap(), f.text);
        }
        for c in &g.ast.classes {
            if let ClassSource::Mesh { path, .. } = &c.source {
                let obj = dir.join("models").join(path);
                assert!(obj.is_file(), "{preset}: missing {}", path.display());
                assert!(obj.with_extension("mtl").is_file());
            }
        }
        let leftovers = walk(&dir)
            .into_iter()
            .filter(|p| p.to_string_lossy().contains(".tmp"));
        assert_eq!(leftovers.count(), 0, "temporary files left behind");
        // Writing again over the same folder replaces the files.
        g.write_to(&dir).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}
