//! The association cache as the frame's systems use it (DESIGN §4 `Links`; thesis §3.2.3,
//! §3.2.5): every object entity's [`CachedLinks`](crate::components::CachedLinks), read and
//! written through a [`LinkCache`]. It lives in `crate::grouping`, beside the gathering that
//! fills it.

pub use crate::grouping::{with_links, DroppedLinks, LinkCache, LinkWrites};
