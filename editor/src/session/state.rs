//! The state document (DESIGN §13): the world after a frame, as `walkedit replay --state`
//! writes it, for tests and outside tools to compare.
//!
//! Objects come in database order (the order of the `instance` statements). Poses are the
//! decomposition of each placement (`Affine3A::to_scale_rotation_translation`); the rotation
//! quaternion is written with `w ≥ 0` (q and −q are the same rotation), and the scale is one
//! number when its three factors agree to 1e-5 relative, else `[sx, sy, sz]` (a mirror gives a
//! negative factor). `rests_on` comes from the app's links ([`state_with`]; [`state_of`] leaves
//! it empty); `stowed` from the app's stowed table ([`state_stowed`]), which also leaves out
//! undone copies (they are not part of the scene).
//!
//! `warnings` (what the checks of plug-ins found, sorted by object) are written after the
//! selection; the app fills them ([`crate::replay::state_now`]), the builders here leave them
//! empty, and an older document without them reads as having none.
//!
//! The `hash` is FNV-1a 64 over a byte stream of everything in the document except `frame`,
//! `hash` and `warnings` (which follow from the placements) (see [`StateHasher`] and `docs/session-format.md`), so equal states hash
//! equally on every machine, and a state read back from its JSON hashes to the same value.

use glam::{Affine3A, Quat, Vec3};
use walkedit_engine::database::Loaded;
use walkedit_systems::objects::Objects;

use super::error::{shown, Spot};
use super::json::{self, array_of, bool_of, floats_of, str_of, strings_of, u64_of, Fields, Node};
use super::number::{push_f32, push_floats, push_str, push_strings};
use super::SessionError;
use crate::input::CameraMode;

/// The world after a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct StateDoc {
    /// The frame this is the state after (1 is the first frame run; 0 is before any).
    pub frame: u64,
    /// [`StateDoc::compute_hash`] of this state.
    pub hash: u64,
    /// Every object, in database order.
    pub objects: Vec<ObjectState>,
    /// The avatar.
    pub avatar: AvatarState,
    /// The names of the selected objects, in selection order.
    pub selection: Vec<String>,
    /// What the checks found, sorted by object, then message (not hashed).
    pub warnings: Vec<WarningState>,
    /// The structure: every wall, door, window, slab and stairs of the plans, storey by
    /// storey (the walls', doors' and windows' plans and the door leaves' `open_deg` are
    /// hashed).
    pub structure: Vec<StructureState>,
    /// The number of cells (rooms and each storey's outdoors; hashed).
    pub cells: usize,
    /// The other users of a shared building (a client joined with `--join`; not hashed).
    pub peers: Vec<PeerState>,
    /// For a joined client, [`StateDoc::shared_hash`]: what every client of one shared
    /// document must agree on (not hashed).
    pub shared_hash: Option<u64>,
}

/// Another user of a shared building as the state writes it.
#[derive(Clone, Debug, PartialEq)]
pub struct PeerState {
    /// The user's name.
    pub user: String,
    /// Where the user's eye is.
    pub eye: Vec3,
}

/// One piece of structure as the state writes it.
#[derive(Clone, Debug, PartialEq)]
pub struct StructureState {
    /// Its name (`ground.wall3`, `ground.door0`).
    pub name: String,
    /// `wall`, `door`, `window`, `slab` or `stairs`.
    pub kind: String,
    /// Its storey's name.
    pub storey: String,
    /// Plan coordinates: a wall's or an opening's two ends, a slab's or stairs' two corners.
    pub plan: [[f32; 2]; 2],
    /// For a door with a leaf: how far it stands open, degrees.
    pub open_deg: Option<f32>,
}

/// The structure of `db`'s plans, each door leaf open by what `open` gives for it (by index
/// into the database's door leaves).
#[must_use]
pub fn structure_of(
    db: &walkedit_engine::database::WorldDb,
    open: &dyn Fn(usize) -> Option<f32>,
) -> Vec<StructureState> {
    use walkedit_engine::building::plan::OpeningKind;
    let mut out = Vec::new();
    for (si, storey) in db.scene.ast.storeys.iter().enumerate() {
        let entry = |name: String, kind: &str, plan: [[f32; 2]; 2]| StructureState {
            name: format!("{}.{name}", storey.name),
            kind: kind.to_owned(),
            storey: storey.name.clone(),
            plan,
            open_deg: None,
        };
        for (i, w) in storey.walls.iter().enumerate() {
            out.push(entry(format!("wall{i}"), "wall", [w.a.into(), w.b.into()]));
        }
        let (mut doors, mut windows) = (0, 0);
        for (oi, o) in storey.openings.iter().enumerate() {
            let (kind, count) = match o.kind {
                OpeningKind::Door { .. } => ("door", &mut doors),
                OpeningKind::Window { .. } => ("window", &mut windows),
            };
            let mut e = entry(format!("{kind}{count}"), kind, [o.a.into(), o.b.into()]);
            *count += 1;
            e.open_deg = db
                .door_leaves
                .iter()
                .position(|l| l.storey == si && l.opening == oi)
                .and_then(open);
            out.push(e);
        }
        for (i, r) in storey.slabs.iter().enumerate() {
            out.push(entry(
                format!("slab{i}"),
                "slab",
                [r.min.into(), r.max.into()],
            ));
        }
        for (i, st) in storey.stairs.iter().enumerate() {
            out.push(entry(
                format!("stairs{i}"),
                "stairs",
                [st.rect.min.into(), st.rect.max.into()],
            ));
        }
    }
    out
}

/// One warning as the state writes it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WarningState {
    /// The object's name.
    pub object: String,
    /// What is wrong.
    pub message: String,
}

/// One object's state.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectState {
    /// The instance name.
    pub name: String,
    /// Its class's name.
    pub class: String,
    /// Translation of its placement, metres.
    pub position: Vec3,
    /// Rotation of its placement (written `[x, y, z, w]`, `w ≥ 0`).
    pub rotation: Quat,
    /// Scale of its placement.
    pub scale: Scale,
    /// The names of the objects or structure it rests on (its references).
    pub rests_on: Vec<String>,
    /// Whether it is in the knapsack (deleted or cut, kept until the session ends).
    pub stowed: bool,
    /// Its parts' joint values (part, metres or degrees), in its class's part order; written
    /// as `"joints": {"drawer": 0.25}` after `stowed`, and only for an articulated object.
    pub joints: Vec<(String, f32)>,
}

/// An object's scale: one factor, or one per axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    /// The same factor on every axis (written as a number).
    Uniform(f32),
    /// Factors along local x, y, z (written `[sx, sy, sz]`).
    Axes(Vec3),
}

impl Scale {
    /// The factors along x, y, z.
    #[must_use]
    pub fn to_vec3(self) -> Vec3 {
        match self {
            Self::Uniform(s) => Vec3::splat(s),
            Self::Axes(v) => v,
        }
    }

    /// `Uniform` when the three factors agree to 1e-5 relative (the x factor is kept), else
    /// `Axes`.
    #[must_use]
    pub fn from_vec3(v: Vec3) -> Self {
        let tolerance = 1e-5 * v.abs().max_element();
        if (v.x - v.y).abs() <= tolerance && (v.x - v.z).abs() <= tolerance {
            Self::Uniform(v.x)
        } else {
            Self::Axes(v)
        }
    }
}

/// The avatar's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AvatarState {
    /// The eye, world coordinates in metres.
    pub eye: Vec3,
    /// Walking or flying.
    pub mode: CameraMode,
}

impl ObjectState {
    /// The state of an object placed by `placement`, not resting on anything, not stowed.
    #[must_use]
    pub fn from_placement(name: &str, class: &str, placement: &Affine3A) -> Self {
        let (position, rotation, scale) = pose_of(placement);
        Self {
            name: name.to_string(),
            class: class.to_string(),
            position,
            rotation,
            scale,
            rests_on: Vec::new(),
            stowed: false,
            joints: Vec::new(),
        }
    }
}

/// A placement as the state writes it: translation, rotation with `w ≥ 0`, scale.
fn pose_of(placement: &Affine3A) -> (Vec3, Quat, Scale) {
    let (scale, rotation, position) = placement.to_scale_rotation_translation();
    let rotation = if rotation.w < 0.0 {
        -rotation
    } else {
        rotation
    };
    (position, rotation, Scale::from_vec3(scale))
}

/// The objects a state is made of, by row: a loaded scene's instance table, or the app's
/// entities ([`Objects`]).
pub trait StateObjects {
    /// How many rows there are.
    fn rows(&self) -> usize;
    /// The name, class name (empty for an unknown class) and placement of the object at
    /// `row` (none for a vacant row).
    fn object(&self, row: usize) -> Option<(&str, &str, Affine3A)>;
    /// Whether the object at `row` is a part of an articulated object: the state lists it
    /// among its object's `joints`, not as an object.
    fn is_part(&self, row: usize) -> bool;
    /// The joint values of the object at `row`'s parts (none for a rigid object).
    fn joints(&self, row: usize) -> Vec<(String, f32)>;
    /// The database the objects belong to.
    fn database(&self) -> &walkedit_engine::database::WorldDb;
    /// How far door leaf `leaf` (index into the database's door leaves) stands open, degrees.
    fn leaf_open(&self, leaf: usize) -> Option<f32>;

    /// The structure of the plans, with the door leaves where these objects put them.
    fn structure(&self) -> Vec<StructureState> {
        structure_of(self.database(), &|leaf| self.leaf_open(leaf))
    }

    /// Each door leaf's name and how far it stands open, in plan order (what the hash takes;
    /// the structure's entries with an `open_deg`, without building the rest).
    fn door_leaves(&self) -> Vec<(&str, f32)> {
        let db = self.database();
        (0..db.door_leaves.len())
            .filter_map(|leaf| Some((db.door_leaves[leaf].name.as_str(), self.leaf_open(leaf)?)))
            .collect()
    }
}

impl StateObjects for Loaded {
    fn rows(&self) -> usize {
        self.instances.len()
    }

    fn object(&self, row: usize) -> Option<(&str, &str, Affine3A)> {
        let instance = self.instances.get(row)?;
        let class = self
            .classes
            .get(instance.class)
            .map_or("", |c| c.name.as_str());
        Some((instance.name.as_str(), class, instance.placement))
    }

    fn is_part(&self, row: usize) -> bool {
        self.instances.get(row).is_some_and(|i| i.part.is_some())
    }

    fn joints(&self, row: usize) -> Vec<(String, f32)> {
        self.instances
            .get(row)
            .map_or_else(Vec::new, |i| i.joints.clone())
    }

    fn database(&self) -> &walkedit_engine::database::WorldDb {
        &self.db
    }

    fn leaf_open(&self, leaf: usize) -> Option<f32> {
        let def = self.db.door_leaves.get(leaf)?;
        Some(def.value_at(self.instances.get(def.row)?.placement))
    }
}

impl StateObjects for Objects<'_> {
    fn rows(&self) -> usize {
        self.len()
    }

    fn object(&self, row: usize) -> Option<(&str, &str, Affine3A)> {
        let object = self.entity(row)?;
        let class = self.class(object).map_or("", |c| c.name.as_str());
        Some((self.name(object), class, self.placement(object)?))
    }

    fn is_part(&self, row: usize) -> bool {
        self.entity(row).is_some_and(|e| self.part(e).is_some())
    }

    fn joints(&self, row: usize) -> Vec<(String, f32)> {
        self.entity(row)
            .map_or_else(Vec::new, |e| self.joint_values(e))
    }

    fn database(&self) -> &walkedit_engine::database::WorldDb {
        self.db()
    }

    fn leaf_open(&self, leaf: usize) -> Option<f32> {
        let def = self.db().door_leaves.get(leaf)?;
        Some(def.value_at(self.placement(self.entity(def.row)?)?))
    }
}

/// The hash [`state_of`] would give (its `hash` field) without building the document: what a
/// replay computes after every frame.
#[must_use]
pub fn state_hash_of(db: &dyn StateObjects, avatar: AvatarState, selection: &[usize]) -> u64 {
    state_hash_with(db, avatar, selection, &|_| Vec::new())
}

/// The names each object rests on, by object index (what the app's links say).
pub type RestsOn<'a> = &'a dyn Fn(usize) -> Vec<&'a str>;

/// Whether each object is stowed (`Some(true)`), in the world (`Some(false)`), or not part of
/// the scene (`None`: an undone copy, left out of the state), by object index.
pub type StowedOf<'a> = &'a dyn Fn(usize) -> Option<bool>;

/// [`state_hash_of`] with each object's `rests_on` from `rests_on`.
#[must_use]
pub fn state_hash_with(
    db: &dyn StateObjects,
    avatar: AvatarState,
    selection: &[usize],
    rests_on: RestsOn<'_>,
) -> u64 {
    state_hash_stowed(db, avatar, selection, rests_on, &|_| Some(false))
}

/// [`state_hash_with`] with each object's `stowed` from `stowed` (objects it says are not in
/// the scene are left out).
#[must_use]
pub fn state_hash_stowed(
    db: &dyn StateObjects,
    avatar: AvatarState,
    selection: &[usize],
    rests_on: RestsOn<'_>,
    stowed: StowedOf<'_>,
) -> u64 {
    let present = (0..db.rows())
        .filter(|&i| db.object(i).is_some() && stowed(i).is_some() && !db.is_part(i))
        .count();
    let mut h = StateHasher::new(present);
    for index in 0..db.rows() {
        let (Some((name, class, placement)), Some(is_stowed)) = (db.object(index), stowed(index))
        else {
            continue;
        };
        if db.is_part(index) {
            continue;
        }
        let (position, rotation, scale) = pose_of(&placement);
        h.object_parts(
            name,
            class,
            (position, rotation, scale),
            &rests_on(index),
            is_stowed,
            &db.joints(index),
        );
    }
    h.avatar(&avatar);
    let names: Vec<&str> = selection
        .iter()
        .filter_map(|&i| db.object(i).map(|(name, _, _)| name))
        .collect();
    h.selection(&names);
    h.doors(&db.door_leaves());
    let world = db.database();
    h.plan(world.scene.ast.storeys.iter().flat_map(|storey| {
        let walls = storey
            .walls
            .iter()
            .map(|w| (b'w', [w.a.x, w.a.y, w.b.x, w.b.y]));
        let openings = storey.openings.iter().map(|o| {
            let kind = match o.kind {
                walkedit_engine::building::plan::OpeningKind::Door { .. } => b'd',
                walkedit_engine::building::plan::OpeningKind::Window { .. } => b'n',
            };
            (kind, [o.a.x, o.a.y, o.b.x, o.b.y])
        });
        walls.chain(openings)
    }));
    h.count(world.cells.cells.len());
    h.finish()
}

/// The state of the objects as `db` placed them, with the given frame, avatar and selection
/// (rows of `db`; rows without an object are skipped). The hash is computed.
#[must_use]
pub fn state_of(
    db: &dyn StateObjects,
    frame: u64,
    avatar: AvatarState,
    selection: &[usize],
) -> StateDoc {
    state_with(db, frame, avatar, selection, &|_| Vec::new())
}

/// [`state_of`] with each object's `rests_on` from `rests_on`.
#[must_use]
pub fn state_with(
    db: &dyn StateObjects,
    frame: u64,
    avatar: AvatarState,
    selection: &[usize],
    rests_on: RestsOn<'_>,
) -> StateDoc {
    state_stowed(db, frame, avatar, selection, rests_on, &|_| Some(false))
}

/// [`state_with`] with each object's `stowed` from `stowed` (objects it says are not in the
/// scene are left out).
#[must_use]
pub fn state_stowed(
    db: &dyn StateObjects,
    frame: u64,
    avatar: AvatarState,
    selection: &[usize],
    rests_on: RestsOn<'_>,
    stowed: StowedOf<'_>,
) -> StateDoc {
    let objects = (0..db.rows())
        .filter_map(|index| {
            let (name, class, placement) = db.object(index)?;
            let is_stowed = stowed(index)?;
            if db.is_part(index) {
                return None;
            }
            let mut object = ObjectState::from_placement(name, class, &placement);
            object.rests_on = rests_on(index).into_iter().map(str::to_owned).collect();
            object.stowed = is_stowed;
            object.joints = db.joints(index);
            Some(object)
        })
        .collect();
    let selection = selection
        .iter()
        .filter_map(|&i| db.object(i).map(|(name, _, _)| name.to_owned()))
        .collect();
    let mut doc = StateDoc {
        frame,
        hash: 0,
        objects,
        avatar,
        selection,
        warnings: Vec::new(),
        structure: db.structure(),
        cells: db.database().cells.cells.len(),
        peers: Vec::new(),
        shared_hash: None,
    };
    doc.hash = doc.compute_hash();
    doc
}

/// FNV-1a 64 over the state's byte stream (documented in `docs/session-format.md`): made with
/// the object count, then fed the objects in order, the avatar, and the selection.
#[derive(Clone, Debug)]
pub struct StateHasher(walkedit_ecs::StateHasher);

impl StateHasher {
    /// A hasher for a state of `objects` objects (the count is the first thing fed).
    #[must_use]
    pub fn new(objects: usize) -> Self {
        let mut h = Self(walkedit_ecs::StateHasher::default());
        h.count(objects);
        h
    }

    /// Raw bytes, through the world's FNV-1a hasher.
    fn bytes(&mut self, bytes: &[u8]) {
        self.0.write(bytes);
    }

    /// A string: its UTF-8 bytes, then a 0 byte.
    fn text(&mut self, s: &str) {
        self.bytes(s.as_bytes());
        self.bytes(&[0]);
    }

    /// Floats as little-endian IEEE bits (`-0` fed as `0`).
    fn floats(&mut self, values: &[f32]) {
        for v in values {
            let v = if *v == 0.0 { 0.0f32 } else { *v };
            self.bytes(&v.to_bits().to_le_bytes());
        }
    }

    /// A count as 8 little-endian bytes.
    fn count(&mut self, n: usize) {
        self.bytes(&(n as u64).to_le_bytes());
    }

    /// Feeds one object: name, class, position, rotation x y z w, scale x y z, the count and
    /// names of `rests_on`, `stowed` as one byte, then for an articulated object the count of
    /// its joints and each part's name and value (nothing for a rigid one).
    pub fn object(&mut self, o: &ObjectState) {
        self.object_parts(
            &o.name,
            &o.class,
            (o.position, o.rotation, o.scale),
            &o.rests_on,
            o.stowed,
            &o.joints,
        );
    }

    /// [`Self::object`] from borrowed parts (no document needed).
    fn object_parts<S: AsRef<str>>(
        &mut self,
        name: &str,
        class: &str,
        (position, rotation, scale): (Vec3, Quat, Scale),
        rests_on: &[S],
        stowed: bool,
        joints: &[(String, f32)],
    ) {
        self.text(name);
        self.text(class);
        self.floats(&position.to_array());
        self.floats(&rotation.to_array());
        self.floats(&scale.to_vec3().to_array());
        self.count(rests_on.len());
        for r in rests_on {
            self.text(r.as_ref());
        }
        self.bytes(&[u8::from(stowed)]);
        if !joints.is_empty() {
            self.count(joints.len());
            for (part, value) in joints {
                self.text(part);
                self.floats(&[*value]);
            }
        }
    }

    /// Feeds the avatar: eye x y z, then the mode's name.
    pub fn avatar(&mut self, a: &AvatarState) {
        self.floats(&a.eye.to_array());
        self.text(a.mode.name());
    }

    /// Feeds the selection: its count, then the names.
    pub fn selection<S: AsRef<str>>(&mut self, names: &[S]) {
        self.count(names.len());
        for n in names {
            self.text(n.as_ref());
        }
    }

    /// Feeds the door leaves (name, `open_deg`, in plan order): when there is any, their
    /// count, then each one's name and angle (nothing for a building without leaves).
    pub fn doors(&mut self, leaves: &[(&str, f32)]) {
        if leaves.is_empty() {
            return;
        }
        self.count(leaves.len());
        for (name, open) in leaves {
            self.text(name);
            self.floats(&[*open]);
        }
    }

    /// Feeds the walls, doors and windows of the plans, storey by storey, walls then openings
    /// (kind `w`, `d` or `n`, and the two ends' x, y): their count, then each one's kind byte
    /// and coordinates.
    pub fn plan(&mut self, items: impl Iterator<Item = (u8, [f32; 4])>) {
        let items: Vec<(u8, [f32; 4])> = items.collect();
        self.count(items.len());
        for (kind, coords) in items {
            self.bytes(&[kind]);
            self.floats(&coords);
        }
    }

    /// The hash of what was fed.
    #[must_use]
    pub fn finish(self) -> u64 {
        self.0.finish()
    }
}

impl StateDoc {
    /// The hash of the objects (count first), avatar and selection ([`StateHasher`]).
    #[must_use]
    pub fn compute_hash(&self) -> u64 {
        let mut h = StateHasher::new(self.objects.len());
        for o in &self.objects {
            h.object(o);
        }
        h.avatar(&self.avatar);
        h.selection(&self.selection);
        let leaves: Vec<(&str, f32)> = self
            .structure
            .iter()
            .filter_map(|s| Some((s.name.as_str(), s.open_deg?)))
            .collect();
        h.doors(&leaves);
        h.plan(self.structure.iter().filter_map(|s| {
            let kind = match s.kind.as_str() {
                "wall" => b'w',
                "door" => b'd',
                "window" => b'n',
                _ => return None,
            };
            let [a, b] = s.plan;
            Some((kind, [a[0], a[1], b[0], b[1]]))
        }));
        h.count(self.cells);
        h.finish()
    }

    /// The hash of the objects alone (count first, then each as [`Self::compute_hash`] feeds
    /// it, without `rests_on`): the shared document's part of the state, the same on every
    /// client of it. Avatars and selections differ between clients, and so may the
    /// references each client's association cache has found so far.
    #[must_use]
    pub fn shared_hash(&self) -> u64 {
        let mut h = StateHasher::new(self.objects.len());
        for o in &self.objects {
            h.object_parts(
                &o.name,
                &o.class,
                (o.position, o.rotation, o.scale),
                &[] as &[&str],
                o.stowed,
                &o.joints,
            );
        }
        h.finish()
    }

    /// The JSON text: fixed key order, one object per line, shortest round-trip floats.
    #[must_use]
    pub fn to_json(&self) -> String {
        let mut out = String::new();
        out.push_str("{\n  \"frame\": ");
        out.push_str(&self.frame.to_string());
        out.push_str(",\n  \"hash\": \"");
        out.push_str(&format!("{:016x}", self.hash));
        out.push_str("\",\n  \"objects\": [");
        for (i, o) in self.objects.iter().enumerate() {
            out.push_str(if i == 0 { "\n    " } else { ",\n    " });
            out.push_str("{ \"name\": ");
            push_str(&mut out, &o.name);
            out.push_str(", \"class\": ");
            push_str(&mut out, &o.class);
            out.push_str(", \"position\": ");
            push_floats(&mut out, &o.position.to_array());
            out.push_str(", \"rotation\": ");
            push_floats(&mut out, &o.rotation.to_array());
            out.push_str(", \"scale\": ");
            match o.scale {
                Scale::Uniform(s) => push_f32(&mut out, s),
                Scale::Axes(v) => push_floats(&mut out, &v.to_array()),
            }
            out.push_str(", \"rests_on\": ");
            push_strings(&mut out, &o.rests_on);
            out.push_str(", \"stowed\": ");
            out.push_str(if o.stowed { "true" } else { "false" });
            if !o.joints.is_empty() {
                out.push_str(", \"joints\": {");
                for (k, (part, value)) in o.joints.iter().enumerate() {
                    out.push_str(if k == 0 { " " } else { ", " });
                    push_str(&mut out, part);
                    out.push_str(": ");
                    push_f32(&mut out, *value);
                }
                out.push_str(" }");
            }
            out.push_str(" }");
        }
        out.push_str(if self.objects.is_empty() {
            "],\n"
        } else {
            "\n  ],\n"
        });
        out.push_str("  \"avatar\": { \"eye\": ");
        push_floats(&mut out, &self.avatar.eye.to_array());
        out.push_str(", \"mode\": ");
        push_str(&mut out, self.avatar.mode.name());
        out.push_str(" },\n  \"selection\": ");
        push_strings(&mut out, &self.selection);
        out.push_str(",\n  \"warnings\": [");
        for (i, w) in self.warnings.iter().enumerate() {
            out.push_str(if i == 0 { "\n    " } else { ",\n    " });
            out.push_str("{ \"object\": ");
            push_str(&mut out, &w.object);
            out.push_str(", \"message\": ");
            push_str(&mut out, &w.message);
            out.push_str(" }");
        }
        out.push_str(if self.warnings.is_empty() {
            "]"
        } else {
            "\n  ]"
        });
        out.push_str(",\n  \"cells\": ");
        out.push_str(&self.cells.to_string());
        if !self.structure.is_empty() {
            out.push_str(",\n  \"structure\": [");
            for (i, p) in self.structure.iter().enumerate() {
                out.push_str(if i == 0 { "\n    " } else { ",\n    " });
                out.push_str("{ \"name\": ");
                push_str(&mut out, &p.name);
                out.push_str(", \"kind\": ");
                push_str(&mut out, &p.kind);
                out.push_str(", \"storey\": ");
                push_str(&mut out, &p.storey);
                out.push_str(", \"plan\": [");
                push_floats(&mut out, &p.plan[0]);
                out.push_str(", ");
                push_floats(&mut out, &p.plan[1]);
                out.push(']');
                if let Some(open) = p.open_deg {
                    out.push_str(", \"open_deg\": ");
                    push_f32(&mut out, open);
                }
                out.push_str(" }");
            }
            out.push_str("\n  ]");
        }
        if let Some(shared) = self.shared_hash {
            out.push_str(&format!(",\n  \"shared_hash\": \"{shared:016x}\""));
            out.push_str(",\n  \"peers\": [");
            for (i, p) in self.peers.iter().enumerate() {
                out.push_str(if i == 0 { "\n    " } else { ",\n    " });
                out.push_str("{ \"user\": ");
                push_str(&mut out, &p.user);
                out.push_str(", \"eye\": ");
                push_floats(&mut out, &p.eye.to_array());
                out.push_str(" }");
            }
            out.push_str(if self.peers.is_empty() { "]" } else { "\n  ]" });
        }
        out.push_str("\n}\n");
        out
    }

    /// Writes the JSON text to `path` atomically ([`crate::atomic_write`]).
    pub fn save(&self, path: &std::path::Path) -> std::io::Result<()> {
        crate::atomic_write::write_atomically(path, self.to_json().as_bytes())
    }

    /// Reads a state document; `path` names the file in errors. The hash is read as written,
    /// not checked (compare it with [`Self::compute_hash`]).
    pub fn parse(text: &str, path: &str) -> Result<Self, SessionError> {
        read(text).map_err(|spot| spot.in_file(path))
    }
}

fn read(text: &str) -> Result<StateDoc, Spot> {
    let root = json::parse(text)?;
    let what = "the state";
    let top = Fields::of(
        &root,
        what,
        &[
            "frame",
            "hash",
            "objects",
            "avatar",
            "selection",
            "warnings",
            "cells",
            "structure",
            "shared_hash",
            "peers",
        ],
    )?;
    let frame = u64_of(top.require("frame", what)?, "frame", u64::MAX)?;
    let hash_node = top.require("hash", what)?;
    let hash_text = str_of(hash_node, "hash")?;
    let hash = (hash_text.len() == 16 && hash_text.bytes().all(|b| b.is_ascii_hexdigit()))
        .then(|| u64::from_str_radix(hash_text, 16).ok())
        .flatten()
        .ok_or_else(|| {
            hash_node.spot(format!(
                "hash must be 16 hex digits, not \"{}\"",
                shown(hash_text)
            ))
        })?;
    let objects = array_of(top.require("objects", what)?, "objects")?
        .iter()
        .map(object)
        .collect::<Result<_, _>>()?;
    let avatar_node = top.require("avatar", what)?;
    let avatar_fields = Fields::of(avatar_node, "avatar", &["eye", "mode"])?;
    let avatar = AvatarState {
        eye: Vec3::from_array(floats_of::<3>(
            avatar_fields.require("eye", "avatar")?,
            "eye",
            "[x, y, z]",
        )?),
        mode: super::read::mode(avatar_fields.require("mode", "avatar")?)?,
    };
    let selection = strings_of(top.require("selection", what)?, "selection")?;
    let warnings = match top.get("warnings") {
        None => Vec::new(),
        Some(node) => array_of(node, "warnings")?
            .iter()
            .map(warning)
            .collect::<Result<_, _>>()?,
    };
    let cells = match top.get("cells") {
        None => 0,
        Some(node) => usize::try_from(u64_of(node, "cells", u64::from(u32::MAX))?).unwrap_or(0),
    };
    let structure = match top.get("structure") {
        None => Vec::new(),
        Some(node) => array_of(node, "structure")?
            .iter()
            .map(structure_entry)
            .collect::<Result<_, _>>()?,
    };
    let shared_hash = top
        .get("shared_hash")
        .map(|node| {
            let text = str_of(node, "shared_hash")?;
            (text.len() == 16)
                .then(|| u64::from_str_radix(text, 16).ok())
                .flatten()
                .ok_or_else(|| node.spot("shared_hash must be 16 hex digits"))
        })
        .transpose()?;
    let peers = match top.get("peers") {
        None => Vec::new(),
        Some(node) => array_of(node, "peers")?
            .iter()
            .map(|p| {
                let f = Fields::of(p, "a peer", &["user", "eye"])?;
                Ok(PeerState {
                    user: str_of(f.require("user", "a peer")?, "user")?.to_string(),
                    eye: Vec3::from_array(floats_of::<3>(
                        f.require("eye", "a peer")?,
                        "eye",
                        "[x, y, z]",
                    )?),
                })
            })
            .collect::<Result<_, Spot>>()?,
    };
    Ok(StateDoc {
        frame,
        hash,
        objects,
        avatar,
        selection,
        warnings,
        structure,
        cells,
        peers,
        shared_hash,
    })
}

fn structure_entry(node: &Node<'_>) -> Result<StructureState, Spot> {
    let what = "a piece of structure";
    let f = Fields::of(node, what, &["name", "kind", "storey", "plan", "open_deg"])?;
    let plan_node = f.require("plan", what)?;
    let corners = array_of(plan_node, "plan")?;
    let [a, b] = corners else {
        return Err(plan_node.spot("plan must be two points [[x, y], [x, y]]"));
    };
    Ok(StructureState {
        name: str_of(f.require("name", what)?, "name")?.to_string(),
        kind: str_of(f.require("kind", what)?, "kind")?.to_string(),
        storey: str_of(f.require("storey", what)?, "storey")?.to_string(),
        plan: [
            floats_of::<2>(a, "plan", "[x, y]")?,
            floats_of::<2>(b, "plan", "[x, y]")?,
        ],
        open_deg: f
            .get("open_deg")
            .map(|n| json::f32_of(n, "open_deg"))
            .transpose()?,
    })
}

fn warning(node: &Node<'_>) -> Result<WarningState, Spot> {
    let what = "a warning";
    let f = Fields::of(node, what, &["object", "message"])?;
    Ok(WarningState {
        object: str_of(f.require("object", what)?, "object")?.to_string(),
        message: str_of(f.require("message", what)?, "message")?.to_string(),
    })
}

fn object(node: &Node<'_>) -> Result<ObjectState, Spot> {
    let what = "an object";
    let f = Fields::of(
        node,
        what,
        &[
            "name", "class", "position", "rotation", "scale", "rests_on", "stowed", "joints",
        ],
    )?;
    let joints = match f.get("joints") {
        None => Vec::new(),
        Some(node) => joints_of(node)?,
    };
    let scale_node = f.require("scale", what)?;
    let scale = match scale_node.value {
        json::Value::Number(_) => Scale::Uniform(json::f32_of(scale_node, "scale")?),
        _ => Scale::Axes(Vec3::from_array(floats_of::<3>(
            scale_node,
            "scale",
            "[sx, sy, sz] (or one number)",
        )?)),
    };
    Ok(ObjectState {
        name: str_of(f.require("name", what)?, "name")?.to_string(),
        class: str_of(f.require("class", what)?, "class")?.to_string(),
        position: Vec3::from_array(floats_of::<3>(
            f.require("position", what)?,
            "position",
            "[x, y, z]",
        )?),
        rotation: Quat::from_array(floats_of::<4>(
            f.require("rotation", what)?,
            "rotation",
            "[x, y, z, w]",
        )?),
        scale,
        rests_on: strings_of(f.require("rests_on", what)?, "rests_on")?,
        stowed: bool_of(f.require("stowed", what)?, "stowed")?,
        joints,
    })
}

/// `{"<part>": <value>, ...}`: an object's joint values, in the order written.
fn joints_of(node: &Node<'_>) -> Result<Vec<(String, f32)>, Spot> {
    let json::Value::Object(members) = &node.value else {
        return Err(node.spot(format!(
            "joints must be an object {{\"<part>\": <value>}}, not {}",
            node.kind()
        )));
    };
    members
        .iter()
        .map(|m| Ok((m.key.clone(), json::f32_of(&m.value, "a joint value")?)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> StateDoc {
        let placement = Affine3A::from_scale_rotation_translation(
            Vec3::new(1.0, 2.0, 1.0),
            Quat::from_rotation_z(1.0),
            Vec3::new(1.5, -2.0, 0.0),
        );
        let mut doc = StateDoc {
            frame: 3,
            hash: 0,
            objects: vec![
                ObjectState::from_placement("desk1", "desk", &Affine3A::IDENTITY),
                ObjectState {
                    rests_on: vec!["desk1".into()],
                    stowed: true,
                    ..ObjectState::from_placement("lamp \"big\"", "lamp", &placement)
                },
            ],
            avatar: AvatarState {
                eye: Vec3::new(0.0, 1.0, 1.6),
                mode: CameraMode::Fly,
            },
            selection: vec!["desk1".into()],
            warnings: vec![WarningState {
                object: "desk1".into(),
                message: "stands in the clear way of door ground.door0".into(),
            }],
            structure: vec![
                StructureState {
                    name: "ground.wall0".into(),
                    kind: "wall".into(),
                    storey: "ground".into(),
                    plan: [[0.0, 0.0], [4.0, 0.0]],
                    open_deg: None,
                },
                StructureState {
                    name: "ground.door0".into(),
                    kind: "door".into(),
                    storey: "ground".into(),
                    plan: [[1.0, 0.0], [2.0, 0.0]],
                    open_deg: Some(30.5),
                },
            ],
            cells: 3,
            peers: Vec::new(),
            shared_hash: None,
        };
        doc.hash = doc.compute_hash();
        doc
    }

    #[test]
    fn the_direct_hash_is_the_documents() {
        use walkedit_engine::database::load_generated;
        use walkedit_engine::generate::{generate, Preset};
        use walkedit_engine::progress::Silent;
        let (mut db, _) = load_generated(&generate(Preset::Room, 1), &mut Silent).unwrap();
        db.instances[3].placement = Affine3A::from_scale_rotation_translation(
            Vec3::new(1.0, 2.0, 0.5),
            Quat::from_rotation_z(-2.0),
            Vec3::new(1.0, 1.0, 0.3),
        );
        let avatar = AvatarState {
            eye: Vec3::new(1.0, 2.0, 1.6),
            mode: CameraMode::Walk,
        };
        for selection in [&[][..], &[5, 2], &[1, 999]] {
            assert_eq!(
                state_hash_of(&db, avatar, selection),
                state_of(&db, 7, avatar, selection).hash,
                "{selection:?}"
            );
        }
        // With door leaves, one of them open.
        let doors = walkedit_engine::database::load_text(
            std::path::Path::new("/v/doors.walk"),
            "storey g 0 3\nwall 0 0 8 0\nwall 8 0 8 4\nwall 8 4 0 4\nwall 0 4 0 0\n\
             wall 4 0 4 4\ndoor 4 1 4 2 leaf=start swing=left open=30\n\
             door 0 1 0 2 leaf=end swing=right\nslab 0 0 8 4\n",
        )
        .expect("the doors scene loads");
        assert_eq!(doors.door_leaves.len(), 2);
        let doc = state_of(&doors, 1, avatar, &[]);
        assert!(
            doc.structure
                .iter()
                .filter(|s| s.open_deg.is_some())
                .count()
                == 2
        );
        assert_eq!(state_hash_of(&doors, avatar, &[]), doc.hash);
    }

    #[test]
    fn state_round_trips_and_hashes_what_it_holds() {
        let doc = sample();
        let text = doc.to_json();
        assert!(text.contains("\"scale\": 1,"), "{text}");
        assert!(
            text.contains("\"scale\": [1, 2, 1]") || text.contains("\"scale\": ["),
            "{text}"
        );
        let back = StateDoc::parse(&text, "s.json").unwrap();
        assert_eq!(back, doc);
        assert_eq!(back.compute_hash(), doc.hash);
        assert_eq!(back.to_json(), text);
        let mut moved = doc.clone();
        moved.objects[0].position.x += 0.001;
        assert_ne!(moved.compute_hash(), doc.hash);
        let mut renamed = doc.clone();
        renamed.selection.clear();
        assert_ne!(renamed.compute_hash(), doc.hash);
        let mut unwarned = doc.clone();
        unwarned.warnings.clear();
        assert_eq!(unwarned.compute_hash(), doc.hash, "warnings are not hashed");
    }

    #[test]
    fn a_joined_state_writes_its_shared_hash_and_peers_last_and_reads_them_back() {
        let mut joined = sample();
        joined.peers = vec![PeerState {
            user: "ada".into(),
            eye: Vec3::new(1.0, 2.0, 1.7),
        }];
        joined.shared_hash = Some(joined.shared_hash());
        let text = joined.to_json();
        assert!(
            text.ends_with(&format!(
                "  \"shared_hash\": \"{:016x}\",\n  \"peers\": [\n    {{ \"user\": \"ada\", \"eye\": [1, 2, 1.7] }}\n  ]\n}}\n",
                joined.shared_hash()
            )),
            "{text}"
        );
        assert_eq!(StateDoc::parse(&text, "s.json").unwrap(), joined);
        assert_eq!(
            joined.compute_hash(),
            sample().compute_hash(),
            "neither is hashed"
        );
        // The shared hash leaves the avatar, the selection and the references out.
        let mut other = joined.clone();
        other.avatar.eye.x += 1.0;
        other.selection.clear();
        other.objects[0].rests_on.clear();
        assert_eq!(other.shared_hash(), joined.shared_hash());
        other.objects[0].position.x += 0.001;
        assert_ne!(other.shared_hash(), joined.shared_hash());
    }

    #[test]
    fn warnings_are_written_last_and_may_be_missing() {
        let with_structure = sample();
        let text = with_structure.to_json();
        assert!(
            text.ends_with(
                "  \"structure\": [\n    { \"name\": \"ground.wall0\", \"kind\": \"wall\", \"storey\": \"ground\", \"plan\": [[0, 0], [4, 0]] },\n    { \"name\": \"ground.door0\", \"kind\": \"door\", \"storey\": \"ground\", \"plan\": [[1, 0], [2, 0]], \"open_deg\": 30.5 }\n  ]\n}\n"
            ),
            "the structure comes after the warnings: {text}"
        );
        assert_eq!(StateDoc::parse(&text, "s.json").unwrap(), with_structure);
        let mut leaves_shut = with_structure.clone();
        leaves_shut.structure[1].open_deg = Some(0.0);
        assert_ne!(
            leaves_shut.compute_hash(),
            with_structure.hash,
            "leaves are hashed"
        );
        let mut walls_moved = with_structure.clone();
        walls_moved.structure[0].plan[1] = [5.0, 0.0];
        assert_ne!(
            walls_moved.compute_hash(),
            with_structure.hash,
            "the walls' plans are hashed"
        );
        let mut more_cells = with_structure.clone();
        more_cells.cells += 1;
        assert_ne!(
            more_cells.compute_hash(),
            with_structure.hash,
            "cells are hashed"
        );
        let mut doc = sample();
        doc.structure.clear();
        let text = doc.to_json();
        assert!(
            text.ends_with(
                "\"warnings\": [\n    { \"object\": \"desk1\", \"message\": \"stands in the clear way of door ground.door0\" }\n  ],\n  \"cells\": 3\n}\n"
            ),
            "{text}"
        );
        let mut none = doc.clone();
        none.warnings.clear();
        assert!(none
            .to_json()
            .ends_with("\"warnings\": [],\n  \"cells\": 3\n}\n"));
        let old = none.to_json().replace(",\n  \"warnings\": []", "");
        assert_eq!(StateDoc::parse(&old, "old.json").unwrap(), none);
    }

    #[test]
    fn bad_state_fields_are_located() {
        let text = sample()
            .to_json()
            .replace("\"stowed\": true", "\"stowed\": 1");
        let e = StateDoc::parse(&text, "s.json").unwrap_err();
        let line = text.lines().nth(5).unwrap();
        let column = line[..line.find("\"stowed\": 1").unwrap()].chars().count() + 11;
        assert_eq!((e.line, e.column as usize), (6, column), "{e}");
        assert!(e.message.contains("true or false"), "{e}");
        let text = sample()
            .to_json()
            .replace(&format!("{:016x}", sample().hash), "xyz");
        let e = StateDoc::parse(&text, "s.json").unwrap_err();
        assert_eq!((e.line, e.column), (3, 11), "{e}");
    }

    #[test]
    fn rotation_is_written_with_nonnegative_w() {
        let placement = Affine3A::from_rotation_z(3.5);
        let o = ObjectState::from_placement("a", "b", &placement);
        assert!(o.rotation.w >= 0.0);
        assert!(matches!(o.scale, Scale::Uniform(_)));
    }
}
