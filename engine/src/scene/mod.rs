//! The scene format (`.walk`): a line-oriented, hand-editable description of a building —
//! storeys and their plans, object classes, behaviours and instances — split over files joined
//! by `include`. See `docs/scene-format.md` for the grammar.

pub mod ast;
pub mod source;
pub mod write;

pub use ast::{
    Axis, BehaviorDef, ClassDef, ClassSource, InstanceDef, SceneAst, SceneWarning, TransformOp,
    UpAxis,
};
pub use source::{FileId, Located, SourceFile, SourcePos};
