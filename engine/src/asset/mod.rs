//! Object class geometry: OBJ/MTL files and primitives.

pub mod obj;
pub mod primitive;

pub use obj::{load_obj, LoadedObj, ObjError};
pub use primitive::{box_mesh, cylinder_mesh, wedge_mesh};
