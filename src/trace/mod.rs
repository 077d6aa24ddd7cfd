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

    /// Reports memory a step made beyond its own size (a cut piece's name),
    /// in bytes, so that a limited recorder counts it against its limit.
    #[inline]
    fn spend(&mut self, _bytes: usize) {}

    /// How many more steps the tracer will keep. An algorithm that works
    /// out its steps before handing them on (the BSP painter places them)
    /// need make no more than one past this: that one tells the tracer it is
    /// full.
    #[inline]
    fn room(&self) -> usize {
        usize::MAX
    }

    /// True once the tracer will keep no more steps. A builder whose work
    /// can grow faster than its input (a BSP tree's cuts) stops there; the
    /// result is then refused, never shown.
    #[inline]
    fn full(&self) -> bool {
        false
    }
}

/// The tracer that records nothing and costs nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTrace;

impl<S> Tracer<S> for NoTrace {}

/// A tracer that keeps every step, up to a limit.
#[derive(Clone, Debug)]
pub struct Recorder<S> {
    pub steps: Vec<S>,
    limit: usize,
    /// Memory reported by [`Tracer::spend`], in steps of [`STEP_BYTES`].
    spent: usize,
    over: bool,
}

/// What a recorded step costs, about, for counting other memory in steps.
pub const STEP_BYTES: usize = 40;

/// A run that went past its recorder's limit of steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Overflow {
    pub limit: usize,
}

impl<S> Default for Recorder<S> {
    fn default() -> Self {
        Recorder {
            steps: Vec::new(),
            limit: usize::MAX,
            spent: 0,
            over: false,
        }
    }
}

impl<S> Recorder<S> {
    pub fn new() -> Self {
        Self::default()
    }

    /// A recorder that keeps at most `limit` steps, with room for about `n`
    /// (an earlier run's count, say). An edit changes the count a little
    /// either way: an eighth more room spares a run one step longer than the
    /// last from regrowing, and copying, all of its steps.
    pub fn limited(limit: usize, n: usize) -> Self {
        Recorder {
            steps: Vec::with_capacity(n.saturating_add(n / 8).min(limit)),
            limit,
            spent: 0,
            over: false,
        }
    }

    /// The steps, or the limit if there were more.
    pub fn finish(self) -> Result<Vec<S>, Overflow> {
        if self.over {
            Err(Overflow { limit: self.limit })
        } else {
            Ok(self.steps)
        }
    }
}

impl<S> Tracer<S> for Recorder<S> {
    const ENABLED: bool = true;

    #[inline]
    fn step(&mut self, step: S) {
        if self.steps.len() < self.limit.saturating_sub(self.spent) {
            self.steps.push(step);
        } else {
            self.over = true;
        }
    }

    #[inline]
    fn spend(&mut self, bytes: usize) {
        self.spent = self.spent.saturating_add(bytes / STEP_BYTES);
        self.over |= self.steps.len().saturating_add(self.spent) > self.limit;
    }

    #[inline]
    fn room(&self) -> usize {
        self.limit.saturating_sub(self.spent).saturating_sub(self.steps.len())
    }

    #[inline]
    fn full(&self) -> bool {
        self.over
    }
}
