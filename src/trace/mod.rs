//! Tracing: every algorithm reports its steps to a [`Tracer`].
//!
//! Each build and query is written once, generic over the tracer. With
//! [`NoTrace`] every call is an empty inlined function, so the untraced path
//! compiles to the plain algorithm; a [`Recorder`] keeps the steps so that any
//! frame can be rebuilt later by a [`Replay`].

mod items;
mod replay;

pub use items::{ItemHasher, ItemMap, ItemSet};
pub use replay::{Effect, Facts, FrameState, Mark, Replay, ReplayError, TraceStep};

/// An observer of an algorithm's steps `S`, in the manner of ripgrep's `Sink`.
pub trait Tracer<S> {
    /// False for tracers that drop every step, so that an algorithm can skip
    /// work done only to describe a step.
    const ENABLED: bool = false;

    /// Called once for every step, in order.
    #[inline]
    fn step(&mut self, _step: S) {}
}

/// The tracer that records nothing and costs nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTrace;

impl<S> Tracer<S> for NoTrace {}

/// A tracer that keeps every step.
#[derive(Clone, Debug)]
pub struct Recorder<S> {
    pub steps: Vec<S>,
}

impl<S> Default for Recorder<S> {
    fn default() -> Self {
        Recorder { steps: Vec::new() }
    }
}

impl<S> Recorder<S> {
    pub fn new() -> Self {
        Self::default()
    }

    /// A recorder with room for `n` steps (an earlier run's count, say).
    pub fn with_capacity(n: usize) -> Self {
        Recorder {
            steps: Vec::with_capacity(n),
        }
    }
}

impl<S> Tracer<S> for Recorder<S> {
    const ENABLED: bool = true;

    #[inline]
    fn step(&mut self, step: S) {
        self.steps.push(step);
    }
}
