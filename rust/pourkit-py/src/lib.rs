//! Python bindings of pourkit: the module `pourkit._core`. Bindings only convert; all state
//! and rules live in the core crate.

mod args;
mod color;
mod container;
mod convert;
mod errors;
mod events;
mod handles;
mod ledger;
mod mesh;
mod render;
mod snapshot;
mod stats;
mod world;

use pyo3::prelude::*;

/// The compiled core of pourkit. Import from `pourkit`, not from here.
#[pymodule]
mod _core {
    use pyo3::prelude::*;

    #[pymodule_export]
    use crate::container::{PyCavity, PyOneEuro};
    #[pymodule_export]
    use crate::handles::{PyContainerId, PyTapId};
    #[pymodule_export]
    use crate::ledger::PyLedger;
    #[pymodule_export]
    use crate::mesh::PyMesh;
    #[pymodule_export]
    use crate::render::{render_image, renderer_adapter};
    #[pymodule_export]
    use crate::snapshot::PyContainerState;
    #[pymodule_export]
    use crate::stats::PyStepStats;
    #[pymodule_export]
    use crate::world::PyWorld;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        m.add(
            "UnitWarning",
            m.py().get_type::<crate::errors::UnitWarning>(),
        )?;
        m.add("FORMAT_VERSION", pourkit::FORMAT_VERSION)?;
        m.add("__version__", env!("CARGO_PKG_VERSION"))
    }
}
