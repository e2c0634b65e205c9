//! Frictional contact between bodies: the modified Coulomb law of a
//! point-pair ([`law`]), the condensation of the whole contact problem to
//! LCP(q, M) (`condense`) and the load-step driver with the irreversible
//! debonding loop (`driver`).
//!
//! The law knows nothing of RPIM, the condensation knows the law only
//! through [`law::InterfaceLaw`], and the driver sees the bodies only through
//! the [`flexibility::Flexibility`] trait (a factorised `K`) and the rows of `G`.

pub mod cattaneo_mindlin;
pub(crate) mod condense;
pub(crate) mod driver;
pub mod flexibility;
pub(crate) mod free_rigid;
pub mod law;
pub mod pairs;
pub mod profile;
pub mod record;
pub(crate) mod results;
pub(crate) mod system;

#[cfg(test)]
mod tests;

pub use crate::error::ContactError;

pub use condense::{CondensedFlexibility, CondensedLcp, ContactSolve, Layout, PairInput};
pub use driver::{ContactDriver, DriverState, StepLoad};
pub use flexibility::{
    BlockFlexibility, CondensationPath, DenseFlexibility, Flexibility, SparseColumns,
};
pub use law::{InterfaceLaw, PairForm, PairState};
pub use pairs::PairRows;
pub use results::{CrossCheck, LcpReport, PairResult, StepReport};
pub use system::ContactModel;
