//! Events and transfers as Python values: an event is a dict with ``kind``, ``time`` and its
//! fields (handles as this world's ``TapId`` / ``ContainerId``); a transfer's source is a
//! handle or ``"initial"``, its destination a ``ContainerId`` or ``"spilled"``.

use pourkit::{ContainerId, Event, EventKind, Sink, Source, TapId};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::Result;
use crate::handles::{PyContainerId, PyTapId};

/// Makes this world's Python handles from core ones.
#[derive(Clone, Copy, PartialEq)]
pub(crate) struct Handles(pub u64);

impl Handles {
    fn tap<'py>(self, py: Python<'py>, id: TapId) -> Result<Bound<'py, PyAny>> {
        Ok(PyTapId { id, world: self.0 }.into_bound_py_any(py)?)
    }

    fn container<'py>(self, py: Python<'py>, id: ContainerId) -> Result<Bound<'py, PyAny>> {
        Ok(PyContainerId { id, world: self.0 }.into_bound_py_any(py)?)
    }

    /// A source: a handle, or ``"initial"``.
    pub(crate) fn source<'py>(self, py: Python<'py>, from: Source) -> Result<Bound<'py, PyAny>> {
        match from {
            Source::Initial => Ok(Source::INITIAL.into_bound_py_any(py)?),
            Source::Tap(id) => self.tap(py, id),
            Source::Container(id) => self.container(py, id),
        }
    }

    /// A destination: a ``ContainerId``, or ``"spilled"``.
    pub(crate) fn sink<'py>(self, py: Python<'py>, to: Sink) -> Result<Bound<'py, PyAny>> {
        match to {
            Sink::Spilled => Ok(Sink::SPILLED.into_bound_py_any(py)?),
            Sink::Container(id) => self.container(py, id),
        }
    }

    /// One event as a dict: ``kind``, ``time`` (s) and the kind's fields.
    pub(crate) fn event<'py>(self, py: Python<'py>, event: &Event) -> Result<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("kind", event.kind.name())?;
        d.set_item("time", event.time)?;
        match event.kind {
            EventKind::TapOpened { tap } | EventKind::TapClosed { tap } => {
                d.set_item("tap", self.tap(py, tap)?)?;
            }
            EventKind::FirstLiquid { container } | EventKind::Emptied { container } => {
                d.set_item("container", self.container(py, container)?)?;
            }
            EventKind::Poured { from, into, volume } => {
                d.set_item("from", self.source(py, from)?)?;
                d.set_item("into", self.container(py, into)?)?;
                d.set_item("volume", volume)?;
            }
            EventKind::Spilled { from, volume } => {
                d.set_item("from", self.source(py, from)?)?;
                d.set_item("volume", volume)?;
            }
            EventKind::Overflowed { container, volume } => {
                d.set_item("container", self.container(py, container)?)?;
                d.set_item("volume", volume)?;
            }
            EventKind::MarkCrossed {
                container,
                mark,
                volume,
                rising,
            } => {
                d.set_item("container", self.container(py, container)?)?;
                d.set_item("mark", mark)?;
                d.set_item("volume", volume)?;
                d.set_item("rising", rising)?;
            }
        }
        Ok(d)
    }

    /// Events as a list of dicts.
    pub(crate) fn events<'a, 'py>(
        self,
        py: Python<'py>,
        events: impl IntoIterator<Item = &'a Event>,
    ) -> Result<Vec<Bound<'py, PyDict>>> {
        events.into_iter().map(|e| self.event(py, e)).collect()
    }
}
