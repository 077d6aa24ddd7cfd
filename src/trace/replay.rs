//! Rebuilding the picture at any step of a recorded trace.
//!
//! Each structure's steps say, through [`TraceStep`], which node they concern
//! and what they do to the shared picture: the stack or priority queue, the
//! output so far, and the marks on what has been tested. A [`Replay`] applies
//! steps forward and undoes them backward, each in O(1), keeping one small undo
//! record per applied step; a jump to frame k walks there from where it is.
//!
//! The replay owns only the picture, never the steps: its caller hands it the
//! steps at each move, so a long-lived cursor (the app's, an export's) can sit
//! beside the run it replays. What a structure's drawers need beyond the
//! shared picture (the eye's side at each node, the counts of tests, the
//! closest hit so far) it keeps in its own [`Facts`], updated and undone step
//! by step like the picture, so that no drawer rescans the history.

use super::items::ItemMap;
use serde::Serialize;

/// What a step does to the frame. Items are the structure's own indices
/// (nodes, fragments, points or cells); the structure knows what they mean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Effect {
    /// Nothing beyond making the step's node current.
    None,
    /// Push an item onto the depth-first stack.
    Push(u32),
    /// Pop the top of the stack, which must be this item.
    Pop(u32),
    /// Put an item in the priority queue with this key (a distance).
    Enqueue(u32, f64),
    /// Take this item out of the priority queue.
    Dequeue(u32),
    /// Append an item to the output (painted, found, visited, a leaf...).
    Emit(u32),
    /// Mark an item as tested, with the outcome.
    Mark(u32, Mark),
}

/// The outcome of a test, as shown on a node, box, point or cell.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mark {
    #[default]
    Untested,
    /// Tested, and the test passed (the ray hits the box, the cell overlaps the
    /// query, the point is inside...).
    Hit,
    /// Tested, and the test failed, so everything below was skipped.
    Miss,
    /// Looked at without a pass/fail outcome (a side test, a visited cell).
    Visited,
    /// Passed over although the test would pass: it lies beyond the answer
    /// found so far (an AABB box the ray enters beyond the closest hit).
    Skipped,
}

/// A recorded step, as the replay sees it.
pub trait TraceStep {
    /// Every op a step of this kind can be, as the trace JSON names them.
    const OPS: &'static [&'static str];
    /// The step's op, as the trace JSON's `"op"` names it.
    fn op(&self) -> &'static str;
    /// The node (or other item) the step concerns, which becomes current.
    fn item(&self) -> Option<u32>;
    /// What the step does to the frame.
    fn effect(&self) -> Effect;
}

/// A structure's own running summary of the steps applied so far, kept
/// beside the shared [`FrameState`] by a [`Replay`]. `apply` returns what
/// `undo` needs to restore the summary as it was before the step.
pub trait Facts<S>: Default {
    type Undo;
    /// Apply step number `index` (counted from 0 in its phase).
    fn apply(&mut self, index: usize, step: &S) -> Self::Undo;
    fn undo(&mut self, undo: Self::Undo);
    /// Back to the summary of no steps; an override keeps its allocations.
    fn clear(&mut self) {
        *self = Self::default();
    }
}

/// No facts beyond the shared picture.
impl<S> Facts<S> for () {
    type Undo = ();
    #[inline]
    fn apply(&mut self, _: usize, _: &S) {}
    #[inline]
    fn undo(&mut self, _: ()) {}
}

/// The picture after some number of steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameState {
    /// The depth-first stack, bottom first.
    pub stack: Vec<u32>,
    /// The priority queue in insertion order, with keys. Draw it sorted.
    pub queue: Vec<(u32, f64)>,
    /// The output so far, in order.
    pub output: Vec<u32>,
    /// The item of the last applied step that had one.
    pub current: Option<u32>,
    /// The last mark of every item that has one.
    pub marks: ItemMap<Mark>,
    /// Each output item's place in the output (the first, if repeated).
    places: ItemMap<usize>,
    /// How many times each item is on the stack or in the queue.
    pending: ItemMap<u32>,
}

impl FrameState {
    /// The picture of no steps, keeping the allocations.
    fn clear(&mut self) {
        self.stack.clear();
        self.queue.clear();
        self.output.clear();
        self.current = None;
        self.marks.clear();
        self.places.clear();
        self.pending.clear();
    }

    /// Each output item's place in the output (the first, if repeated),
    /// kept step by step, for drawing a frame without a search per item.
    pub fn output_places(&self) -> &ItemMap<usize> {
        &self.places
    }

    /// Whether the item is on the stack or in the queue.
    pub fn is_pending(&self, item: u32) -> bool {
        self.pending.contains_key(&item)
    }

    fn add_pending(&mut self, item: u32) {
        match self.pending.get_mut(&item) {
            Some(n) => *n += 1,
            None => {
                self.pending.insert(item, 1);
            }
        }
    }

    fn remove_pending(&mut self, item: u32) {
        if let Some(n) = self.pending.get_mut(&item) {
            *n -= 1;
            if *n == 0 {
                self.pending.remove(&item);
            }
        }
    }

    fn emit(&mut self, item: u32) -> bool {
        self.output.push(item);
        let first = !self.places.contains_key(&item);
        if first {
            self.places.insert(item, self.output.len() - 1);
        }
        first
    }

    fn unemit(&mut self, first: bool) {
        if let Some(item) = self.output.pop() {
            if first {
                self.places.remove(&item);
            }
        }
    }

    pub fn mark(&self, item: u32) -> Mark {
        self.marks.get(&item).copied().unwrap_or_default()
    }

    fn set_mark(&mut self, item: u32, m: Mark) -> Mark {
        let prev = if m == Mark::Untested {
            self.marks.remove(&item)
        } else {
            self.marks.insert(item, m)
        };
        prev.unwrap_or_default()
    }
}

/// What undoing one step needs to know.
#[derive(Clone, Copy, Debug)]
struct Undo {
    prev_current: Option<u32>,
    kind: UndoKind,
}

#[derive(Clone, Copy, Debug)]
enum UndoKind {
    Nothing,
    Pushed,
    Popped(u32),
    Enqueued,
    Dequeued { pos: u32, item: u32, key: f64 },
    Emitted { first: bool },
    Marked { item: u32, prev: Mark },
}

/// An error in a trace that breaks the stack or queue discipline.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayError {
    pub step: usize,
    pub message: String,
}

/// A cursor over a recorded trace. Frame `k` is the picture after the first
/// `k` steps; there are `steps.len() + 1` frames. Every call that moves
/// forward takes the same steps the cursor was moved over before.
pub struct Replay<S, F: Facts<S> = ()> {
    state: FrameState,
    facts: F,
    undo: Vec<(Undo, F::Undo)>,
    _steps: std::marker::PhantomData<fn(&S)>,
}

impl<S: TraceStep, F: Facts<S>> Default for Replay<S, F> {
    fn default() -> Self {
        Self::new()
    }
}

impl<S: TraceStep, F: Facts<S>> Replay<S, F> {
    pub fn new() -> Self {
        Replay {
            state: FrameState::default(),
            facts: F::default(),
            undo: Vec::new(),
            _steps: std::marker::PhantomData,
        }
    }

    /// Back to frame 0 at once, keeping the allocations for the next
    /// replay, which may be of other steps: a cursor over a re-run reuses
    /// its predecessor's rather than growing its own from nothing.
    pub fn rewind(&mut self) {
        self.state.clear();
        self.facts.clear();
        self.undo.clear();
    }

    /// The frame shown now: the number of steps applied.
    pub fn frame(&self) -> usize {
        self.undo.len()
    }

    pub fn state(&self) -> &FrameState {
        &self.state
    }

    /// The structure's own summary of the steps applied.
    pub fn facts(&self) -> &F {
        &self.facts
    }

    /// Apply the next step of `steps`. False at the end, or if the trace
    /// breaks the stack discipline there (see [`Replay::check`]).
    pub fn forward(&mut self, steps: &[S]) -> bool {
        let index = self.frame();
        let Some(step) = steps.get(index) else {
            return false;
        };
        let st = &mut self.state;
        let prev_current = st.current;
        let kind = match step.effect() {
            Effect::None => UndoKind::Nothing,
            Effect::Push(i) => {
                st.stack.push(i);
                st.add_pending(i);
                UndoKind::Pushed
            }
            Effect::Pop(i) => {
                if st.stack.last() != Some(&i) {
                    return false;
                }
                st.stack.pop();
                st.remove_pending(i);
                UndoKind::Popped(i)
            }
            Effect::Enqueue(i, key) => {
                st.queue.push((i, key));
                st.add_pending(i);
                UndoKind::Enqueued
            }
            Effect::Dequeue(i) => {
                let Some(pos) = st.queue.iter().position(|e| e.0 == i) else {
                    return false;
                };
                let (item, key) = st.queue.remove(pos);
                st.remove_pending(item);
                UndoKind::Dequeued {
                    pos: pos as u32,
                    item,
                    key,
                }
            }
            Effect::Emit(i) => UndoKind::Emitted { first: st.emit(i) },
            Effect::Mark(i, m) => UndoKind::Marked {
                item: i,
                prev: st.set_mark(i, m),
            },
        };
        if let Some(item) = step.item() {
            st.current = Some(item);
        }
        let facts = self.facts.apply(index, step);
        self.undo.push((Undo { prev_current, kind }, facts));
        true
    }

    /// Undo the last applied step. False at frame 0.
    pub fn back(&mut self) -> bool {
        let Some((u, facts)) = self.undo.pop() else {
            return false;
        };
        self.facts.undo(facts);
        let st = &mut self.state;
        match u.kind {
            UndoKind::Nothing => {}
            UndoKind::Pushed => {
                if let Some(i) = st.stack.pop() {
                    st.remove_pending(i);
                }
            }
            UndoKind::Popped(i) => {
                st.stack.push(i);
                st.add_pending(i);
            }
            UndoKind::Enqueued => {
                if let Some((i, _)) = st.queue.pop() {
                    st.remove_pending(i);
                }
            }
            UndoKind::Dequeued { pos, item, key } => {
                st.queue.insert(pos as usize, (item, key));
                st.add_pending(item);
            }
            UndoKind::Emitted { first } => st.unemit(first),
            UndoKind::Marked { item, prev } => {
                st.set_mark(item, prev);
            }
        }
        st.current = u.prev_current;
        true
    }

    /// Go to frame `k` of `steps` (clamped to the last frame), one step at a
    /// time from where the cursor is.
    pub fn seek(&mut self, steps: &[S], k: usize) {
        let k = k.min(steps.len());
        self.undo.reserve(k.saturating_sub(self.frame()));
        while self.frame() > k {
            self.back();
        }
        while self.frame() < k && self.forward(steps) {}
    }

    /// Replays the whole trace and checks its discipline: every pop takes the
    /// item on top of the stack, every dequeue an item in the queue, and the
    /// stack is empty at the end.
    pub fn check(steps: &[S]) -> Result<FrameState, ReplayError> {
        let mut r = Replay::<S, F>::new();
        while r.frame() < steps.len() {
            if !r.forward(steps) {
                let step = r.frame();
                let message = match steps[step].effect() {
                    Effect::Pop(i) => format!("pop of {i} but the stack top is {:?}", r.state.stack.last()),
                    Effect::Dequeue(i) => format!("dequeue of {i}, which is not in the queue"),
                    e => format!("step {e:?} could not be applied"),
                };
                return Err(ReplayError { step, message });
            }
        }
        if !r.state.stack.is_empty() {
            return Err(ReplayError {
                step: steps.len(),
                message: format!("the stack is not empty at the end: {:?}", r.state.stack),
            });
        }
        Ok(r.state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct S(Option<u32>, Effect);
    impl TraceStep for S {
        const OPS: &'static [&'static str] = &["step"];
        fn op(&self) -> &'static str {
            "step"
        }
        fn item(&self) -> Option<u32> {
            self.0
        }
        fn effect(&self) -> Effect {
            self.1
        }
    }

    fn trace() -> Vec<S> {
        vec![
            S(Some(0), Effect::Push(0)),
            S(Some(0), Effect::Mark(0, Mark::Hit)),
            S(Some(1), Effect::Push(1)),
            S(Some(1), Effect::Pop(1)),
            S(Some(1), Effect::Emit(1)),
            S(None, Effect::Enqueue(7, 2.0)),
            S(None, Effect::Enqueue(8, 1.0)),
            S(Some(8), Effect::Dequeue(8)),
            S(Some(0), Effect::Mark(0, Mark::Miss)),
            S(Some(0), Effect::Pop(0)),
        ]
    }

    /// The state at frame k, computed from scratch.
    fn fresh(steps: &[S], k: usize) -> FrameState {
        let mut r = Replay::<S>::new();
        for _ in 0..k {
            assert!(r.forward(steps));
        }
        r.state().clone()
    }

    #[test]
    fn back_and_seek_agree_with_replay_from_scratch() {
        let steps = trace();
        let mut r = Replay::<S>::new();
        for &k in &[10, 3, 7, 0, 9, 9, 1, 10, 5] {
            r.seek(&steps, k);
            assert_eq!(r.frame(), k);
            assert_eq!(r.state(), &fresh(&steps, k), "frame {k}");
        }
        r.seek(&steps, 10);
        assert_eq!(r.state().output, vec![1]);
        assert_eq!(r.state().queue, vec![(7, 2.0)]);
    }

    #[test]
    fn check_rejects_a_pop_out_of_stack_order() {
        let steps = vec![
            S(None, Effect::Push(0)),
            S(None, Effect::Push(1)),
            S(None, Effect::Pop(0)),
        ];
        let err = Replay::<S>::check(&steps).unwrap_err();
        assert_eq!(err.step, 2);
        let unbalanced = vec![S(None, Effect::Push(0))];
        assert!(Replay::<S>::check(&unbalanced).is_err());
        assert!(Replay::<S>::check(&trace()).is_ok());
    }
}
