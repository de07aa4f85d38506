//! The colour function: a user's Python function from species concentrations to a shown
//! colour. It is called with the world unlocked, so it may read the world (and other threads
//! may step it meanwhile); what it returns is applied only if the same function is still set.

use std::collections::HashMap;

use pourkit::glam::Vec4;
use pourkit::{Concentrations, ContainerId};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args;
use crate::errors::{Error, Result};
use crate::world::PyWorld;

/// The function, and the concentrations it was last called with for each container (so it is
/// called again only when they change).
#[derive(Default)]
pub(crate) struct ColorFunction {
    function: Option<Py<PyAny>>,
    called_with: HashMap<ContainerId, Concentrations>,
}

/// `function` as a colour function: a callable, or `None` for none.
pub(crate) fn checked(function: &Bound<'_, PyAny>) -> Result<ColorFunction> {
    if function.is_none() {
        return Ok(ColorFunction::default());
    }
    if !function.is_callable() {
        return Err(Error::Type(format!(
            "function must be callable (a dict of concentrations -> (r, g, b, a)) or None, got {}",
            args::type_name(function)
        )));
    }
    Ok(ColorFunction {
        function: Some(function.clone().unbind()),
        called_with: HashMap::new(),
    })
}

impl ColorFunction {
    /// Whether a function is set.
    pub(crate) fn is_set(&self) -> bool {
        self.function.is_some()
    }

    /// The same function and what it was last called with, for a cloned world.
    pub(crate) fn clone_ref(&self, py: Python<'_>) -> Self {
        Self {
            function: self.function.as_ref().map(|f| f.clone_ref(py)),
            called_with: self.called_with.clone(),
        }
    }

    /// Forgets what the function was called with (a restored world's concentrations are
    /// new), so the next [`apply`] asks it again for every container holding liquid.
    pub(crate) fn forget_calls(&mut self) {
        self.called_with.clear();
    }
}

/// Calls the colour function for each container holding liquid whose concentrations changed
/// since it was last called for it, then sets every colour it returned. A raised exception or a
/// bad colour propagates before any colour is set, and those containers are asked again next
/// time.
pub(crate) fn apply(world: &PyWorld, py: Python<'_>) -> Result<()> {
    let (function, asked, names) = {
        let state = world.lock(py)?;
        let Some(function) = &state.color.function else {
            return Ok(());
        };
        let asked: Vec<(ContainerId, Concentrations)> = state
            .world
            .containers()
            .map(|(id, c)| (id, c.volume(), c.composition().species))
            .filter(|(id, volume, species)| {
                *volume > 0.0 && state.color.called_with.get(id) != Some(species)
            })
            .map(|(id, _, species)| (id, species))
            .collect();
        let names = state.world.species_names().to_vec();
        (function.clone_ref(py), asked, names)
    };
    if asked.is_empty() {
        return Ok(());
    }
    let mut shown = Vec::with_capacity(asked.len());
    for (id, species) in asked {
        let argument = PyDict::new(py);
        for (name, value) in names.iter().zip(species) {
            argument.set_item(name, value)?;
        }
        let returned = function.call1(py, (argument,))?;
        let rgba = args::rgba(returned.bind(py), "the colour function's result")?;
        pourkit::unit_interval("the colour function's result", &rgba)?;
        shown.push((id, species, Vec4::from_array(rgba)));
    }
    let mut state = world.lock(py)?;
    let same = state
        .color
        .function
        .as_ref()
        .is_some_and(|f| f.is(&function));
    if !same {
        return Ok(());
    }
    for (id, species, rgba) in shown {
        // Another thread may have removed the container meanwhile.
        if state.world.container(id).is_ok() {
            state.world.set_shown_color(id, Some(rgba))?;
            state.color.called_with.insert(id, species);
        }
    }
    Ok(())
}
