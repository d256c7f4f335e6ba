//! [`LinkTable`]: every object's association links and dependents (DESIGN §4 `Links`; thesis
//! §3.2.3, §3.2.5), the association cache. It lives in `crate::grouping`, beside
//! the gathering that fills it; the editor keeps it as a resource.

pub use crate::grouping::LinkTable;
