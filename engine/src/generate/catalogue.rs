//! The classes a preset declares: furniture kinds with their meshes and behaviours, and
//! primitive classes, in declaration order.
//!
//! Behaviours follow DESIGN §5: furniture that stands on the floor slides on horizontal
//! surfaces, falls under pseudo-gravity and stops at walls; small objects (books, cups,
//! monitors, keyboards, blocks) only slide and fall, so they can be stacked; wall objects
//! stick flush to walls; ceiling fixtures hang from ceilings.

use crate::geom::Aabb;
use crate::mesh::{MeshData, MeshGroups};
use crate::scene::{ClassSource, JointDef, UpAxis};

use super::primitive::primitive_bounds;
use super::{drawers, furniture, piano};

/// How a class behaves when manipulated (its `behave` line).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Behaviour {
    /// `on-horizontal stop-at-wall pseudo-gravity`: floor-standing furniture (stopped at walls
    /// first, so gravity probes from where it stops).
    Furniture,
    /// `on-horizontal pseudo-gravity`: small things that rest on other things.
    Small,
    /// `on-surface on-wall`: pictures and boards, flush against a wall.
    Wall,
    /// `on-surface anti-gravity`: fixtures hanging from the ceiling.
    Ceiling,
}

impl Behaviour {
    /// The relocation procedure's name.
    #[must_use]
    pub fn relocation(self) -> &'static str {
        match self {
            Behaviour::Furniture | Behaviour::Small => "on-horizontal",
            Behaviour::Wall | Behaviour::Ceiling => "on-surface",
        }
    }

    /// The association procedures' names, in chain order.
    #[must_use]
    pub fn associations(self) -> &'static [&'static str] {
        match self {
            Behaviour::Furniture => &["stop-at-wall", "pseudo-gravity"],
            Behaviour::Small => &["pseudo-gravity"],
            Behaviour::Wall => &["on-wall"],
            Behaviour::Ceiling => &["anti-gravity"],
        }
    }
}

/// A furniture class with a procedural mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Office desk.
    Desk,
    /// Swivel chair.
    Chair,
    /// Flat-panel monitor.
    Monitor,
    /// Keyboard.
    Keyboard,
    /// A book, one of [`furniture::BOOKS`].
    Book(u8),
    /// Mug.
    Cup,
    /// Bookcase with shelves.
    Bookcase,
    /// Four-drawer file cabinet.
    FileCabinet,
    /// A framed picture, one of [`furniture::PICTURES`].
    Picture(u8),
    /// Whiteboard.
    Whiteboard,
    /// Linear pendant luminaire (offices).
    CeilingLight,
    /// Pendant lamp (the lounge).
    PendantLamp,
    /// Potted plant.
    Plant,
    /// Waste-paper basket.
    TrashCan,
    /// Three-seat sofa.
    Sofa,
    /// Coffee table.
    CoffeeTable,
    /// Grand piano.
    Piano,
    /// Plain table.
    Table,
    /// Office desk whose three drawers slide out (the `hall`'s).
    DrawerDesk,
    /// File cabinet whose four drawers slide out (the `hall`'s).
    DrawerCabinet,
}

impl Kind {
    /// The class name in scene files.
    #[must_use]
    pub fn name(self) -> String {
        match self {
            Kind::Desk => "desk".into(),
            Kind::Chair => "chair".into(),
            Kind::Monitor => "monitor".into(),
            Kind::Keyboard => "keyboard".into(),
            Kind::Book(i) => format!("book_{}", char::from(b'a' + i)),
            Kind::Cup => "cup".into(),
            Kind::Bookcase => "bookcase".into(),
            Kind::FileCabinet => "file_cabinet".into(),
            Kind::Picture(i) => format!("picture_{}", char::from(b'a' + i)),
            Kind::Whiteboard => "whiteboard".into(),
            Kind::CeilingLight => "ceiling_light".into(),
            Kind::PendantLamp => "pendant_lamp".into(),
            Kind::Plant => "plant".into(),
            Kind::TrashCan => "trash_can".into(),
            Kind::Sofa => "sofa".into(),
            Kind::CoffeeTable => "coffee_table".into(),
            Kind::Piano => "piano".into(),
            Kind::Table => "table".into(),
            Kind::DrawerDesk => "desk_drawers".into(),
            Kind::DrawerCabinet => "file_cabinet_drawers".into(),
        }
    }

    /// Its behaviour.
    #[must_use]
    pub fn behaviour(self) -> Behaviour {
        match self {
            Kind::Monitor | Kind::Keyboard | Kind::Book(_) | Kind::Cup => Behaviour::Small,
            Kind::Picture(_) | Kind::Whiteboard => Behaviour::Wall,
            Kind::CeilingLight | Kind::PendantLamp => Behaviour::Ceiling,
            _ => Behaviour::Furniture,
        }
    }

    /// The up axis its OBJ file is written with: the plant is written Y-up (as most modelling
    /// tools export) to exercise the loader's conversion; everything else Z-up.
    #[must_use]
    pub fn up(self) -> UpAxis {
        match self {
            Kind::Plant => UpAxis::Y,
            _ => UpAxis::Z,
        }
    }

    /// Builds its mesh (local coordinates, Z up).
    #[must_use]
    pub fn mesh(self) -> MeshData {
        match self {
            Kind::Desk => furniture::desk(),
            Kind::Chair => furniture::chair(),
            Kind::Monitor => furniture::monitor(),
            Kind::Keyboard => furniture::keyboard(),
            Kind::Book(i) => {
                let ([t, d, h], cover) = furniture::BOOKS[usize::from(i)];
                furniture::book(t, d, h, cover)
            }
            Kind::Cup => furniture::cup(),
            Kind::Bookcase => furniture::bookcase(),
            Kind::FileCabinet => furniture::file_cabinet(),
            Kind::Picture(i) => {
                let [w, d, h] = furniture::PICTURES[usize::from(i)];
                furniture::picture(w, d, h, 0x9C_7E00 + u64::from(i))
            }
            Kind::Whiteboard => furniture::whiteboard(),
            Kind::CeilingLight => furniture::ceiling_light(),
            Kind::PendantLamp => furniture::pendant_lamp(),
            Kind::Plant => furniture::plant(),
            Kind::TrashCan => furniture::trash_can(),
            Kind::Sofa => furniture::sofa(),
            Kind::CoffeeTable => furniture::coffee_table(),
            Kind::Piano => piano::piano(),
            Kind::Table => furniture::table(),
            Kind::DrawerDesk | Kind::DrawerCabinet => self.articulated().0,
        }
    }

    /// Its mesh, the groups of its triangles and the joints of its parts (none for a rigid
    /// class).
    #[must_use]
    pub fn articulated(self) -> (MeshData, MeshGroups, Vec<JointDef>) {
        match self {
            Kind::DrawerDesk => drawers::drawer_desk(&self.name()),
            Kind::DrawerCabinet => drawers::drawer_cabinet(&self.name()),
            rigid => (rigid.mesh(), MeshGroups::default(), Vec::new()),
        }
    }
}

/// Index of a class in its [`Catalogue`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ClassId(pub usize);

/// One declared class.
#[derive(Clone, Debug)]
pub struct ClassSpec {
    /// Its name.
    pub name: String,
    /// Mesh or primitive; a mesh's path is `<name>.obj`, relative to `models/classes.walk`.
    pub source: ClassSource,
    /// The mesh of a mesh class.
    pub mesh: Option<MeshData>,
    /// Its behaviour.
    pub behaviour: Behaviour,
    /// Its local bounds.
    pub bounds: Aabb,
    /// The groups of a mesh class's triangles (empty for a rigid class).
    pub groups: MeshGroups,
    /// The joints of its parts (none for a rigid class).
    pub joints: Vec<JointDef>,
}

/// The classes of one preset, in declaration order.
#[derive(Clone, Debug, Default)]
pub struct Catalogue {
    /// The classes.
    pub classes: Vec<ClassSpec>,
    kinds: Vec<(Kind, ClassId)>,
}

impl Catalogue {
    /// Declares a furniture class (once; later calls return the same id).
    pub fn kind(&mut self, kind: Kind) -> ClassId {
        if let Some((_, id)) = self.kinds.iter().find(|(k, _)| *k == kind) {
            return *id;
        }
        let (mesh, groups, joints) = kind.articulated();
        let name = kind.name();
        let id = ClassId(self.classes.len());
        self.classes.push(ClassSpec {
            source: ClassSource::Mesh {
                path: format!("{name}.obj").into(),
                up: kind.up(),
                scale: 1.0,
            },
            name,
            bounds: mesh.bounds(),
            mesh: Some(mesh),
            behaviour: kind.behaviour(),
            groups,
            joints,
        });
        self.kinds.push((kind, id));
        id
    }

    /// Declares a primitive class (`box`, `cylinder` or `wedge`).
    pub fn primitive(&mut self, name: &str, source: ClassSource, behaviour: Behaviour) -> ClassId {
        let bounds = primitive_bounds(&source).expect("a primitive class source");
        let id = ClassId(self.classes.len());
        self.classes.push(ClassSpec {
            name: name.to_string(),
            source,
            mesh: None,
            bounds,
            behaviour,
            groups: MeshGroups::default(),
            joints: Vec::new(),
        });
        id
    }

    /// The class.
    #[must_use]
    pub fn get(&self, id: ClassId) -> &ClassSpec {
        &self.classes[id.0]
    }

    /// The local bounds of a class.
    #[must_use]
    pub fn bounds(&self, id: ClassId) -> Aabb {
        self.classes[id.0].bounds
    }
}
