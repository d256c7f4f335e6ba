//! What a scene file says, statement by statement, after includes are resolved.

use std::path::PathBuf;

use glam::Vec3;

use crate::building::plan::Storey;
use crate::scene::SourcePos;

/// The up axis of an OBJ file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpAxis {
    /// Y up (most OBJ exporters); converted to Z up on load.
    Y,
    /// Z up, like the world.
    Z,
}

/// Where a class's geometry comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum ClassSource {
    /// An OBJ file (with its MTL), resolved against the declaring file's folder.
    Mesh {
        /// The OBJ path.
        path: PathBuf,
        /// Its up axis.
        up: UpAxis,
        /// Uniform scale applied on load.
        scale: f32,
    },
    /// A box `w × d × h` (x in ±w/2, y in ±d/2, z in 0..h; its back faces −Y).
    Box {
        /// Width along X.
        w: f32,
        /// Depth along Y.
        d: f32,
        /// Height along Z.
        h: f32,
    },
    /// A cylinder of radius `r` and height `h` standing on the XY plane.
    Cylinder {
        /// Radius.
        r: f32,
        /// Height.
        h: f32,
        /// Number of sides of the polygonal approximation.
        sides: u32,
    },
    /// A wedge `w × d × h`: a box whose top slopes from height `h` at −Y down to 0 at +Y.
    Wedge {
        /// Width along X.
        w: f32,
        /// Depth along Y.
        d: f32,
        /// Height along Z at the back (−Y).
        h: f32,
    },
}

/// A `mesh`, `box`, `cylinder` or `wedge` statement.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassDef {
    /// The class name.
    pub name: String,
    /// Its geometry.
    pub source: ClassSource,
    /// Where the statement is.
    pub at: SourcePos,
}

/// A `behave` statement: a class's relocation and ordered associations.
#[derive(Clone, Debug, PartialEq)]
pub struct BehaviorDef {
    /// The class.
    pub class: String,
    /// The relocation procedure's name.
    pub relocation: String,
    /// Association procedure names, in chain order.
    pub associations: Vec<String>,
    /// Where the statement is.
    pub at: SourcePos,
}

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// X.
    X,
    /// Y.
    Y,
    /// Z.
    Z,
}

impl Axis {
    /// The unit vector of the axis.
    #[must_use]
    pub fn unit(self) -> Vec3 {
        match self {
            Axis::X => Vec3::X,
            Axis::Y => Vec3::Y,
            Axis::Z => Vec3::Z,
        }
    }
}

/// One transform operation of an `instance` statement; they apply in the order written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TransformOp {
    /// `translate x y z`.
    Translate(Vec3),
    /// `rotate <axis> <degrees>`.
    Rotate(Axis, f32),
    /// `scale s` or `scale sx sy sz`.
    Scale(Vec3),
    /// `mirror <axis>`: negate that coordinate.
    Mirror(Axis),
}

/// How a part moves against what it hangs on (thesis §5.2): along an axis, or about one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Sliding along the axis; values in metres.
    Slide,
    /// Turning about the axis through `pivot` (class-local); values in degrees.
    Hinge {
        /// A point of the hinge's axis.
        pivot: Vec3,
    },
}

/// A `joint` statement: part `part` of class `class` moves on one degree of freedom.
#[derive(Clone, Debug, PartialEq)]
pub struct JointDef {
    /// The class.
    pub class: String,
    /// The part: an OBJ `o`/`g` group of the class's mesh.
    pub part: String,
    /// Slide or hinge.
    pub kind: JointKind,
    /// The class-local axis.
    pub axis: Axis,
    /// The least value (metres or degrees).
    pub min: f32,
    /// The greatest value.
    pub max: f32,
    /// Where the statement is.
    pub at: SourcePos,
}

/// A `joint <part> <value>` operation of an `instance` statement.
#[derive(Clone, Debug, PartialEq)]
pub struct JointValue {
    /// The part.
    pub part: String,
    /// Its value (metres or degrees).
    pub value: f32,
    /// Where the part's name is.
    pub at: SourcePos,
}

/// An `instance` statement.
#[derive(Clone, Debug, PartialEq)]
pub struct InstanceDef {
    /// The unique instance name.
    pub name: String,
    /// The class it instantiates.
    pub class: String,
    /// Transform operations in the order written.
    pub ops: Vec<TransformOp>,
    /// The values of its parts' joints, in the order written (after the transforms).
    pub joints: Vec<JointValue>,
    /// Where the statement is (writeback replaces this line).
    pub at: SourcePos,
}

/// A non-fatal problem found while loading.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneWarning {
    /// Where.
    pub at: SourcePos,
    /// What.
    pub message: String,
}

/// A `plugin` statement: a run-time plug-in file (Luau) the scene needs.
#[derive(Clone, Debug, PartialEq)]
pub struct PluginDef {
    /// The file, resolved against the declaring file's folder (inside the root folder).
    pub path: PathBuf,
    /// Where the statement is.
    pub at: SourcePos,
}

/// A scene: every statement of the root file and its includes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneAst {
    /// Run-time plug-ins, in the order the files were read.
    pub plugins: Vec<PluginDef>,
    /// Storeys in the order declared.
    pub storeys: Vec<Storey>,
    /// Classes in the order declared.
    pub classes: Vec<ClassDef>,
    /// Behaviour statements in the order written.
    pub behaviors: Vec<BehaviorDef>,
    /// Joint statements in the order written.
    pub joints: Vec<JointDef>,
    /// Instances in the order written.
    pub instances: Vec<InstanceDef>,
    /// Warnings, in the order found.
    pub warnings: Vec<SceneWarning>,
}

impl TransformOp {
    /// This operation as an affine map.
    #[must_use]
    pub fn to_affine(self) -> glam::Affine3A {
        use glam::Affine3A;
        match self {
            TransformOp::Translate(t) => Affine3A::from_translation(t),
            TransformOp::Rotate(axis, deg) => {
                Affine3A::from_axis_angle(axis.unit(), deg.to_radians())
            }
            TransformOp::Scale(s) => Affine3A::from_scale(s),
            TransformOp::Mirror(axis) => Affine3A::from_scale(Vec3::ONE - 2.0 * axis.unit()),
        }
    }
}

impl InstanceDef {
    /// The placement of the instance: its operations composed in the order written (the first
    /// applies first).
    #[must_use]
    pub fn placement(&self) -> glam::Affine3A {
        self.ops
            .iter()
            .fold(glam::Affine3A::IDENTITY, |m, op| op.to_affine() * m)
    }
}
