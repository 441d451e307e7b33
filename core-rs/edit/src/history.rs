//! Undo and redo by inverse patches: a step holds, per section it changed, the section
//! before and after. A transaction merges its commands into one step (first before, last
//! after), so a whole drag undoes at once.

use crate::state::{Snapshot, State};

/// Steps kept for undo; older ones are dropped.
pub const MAX_STEPS: usize = 500;

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Change {
    pub before: Snapshot,
    pub after: Snapshot,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Patch(pub Vec<Change>);

impl Patch {
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Folds a later patch into this one and drops sections that ended where they began.
    pub fn merge(&mut self, later: Patch) {
        for change in later.0 {
            match self.0.iter_mut().find(|c| c.before.section() == change.before.section()) {
                Some(c) => c.after = change.after,
                None => self.0.push(change),
            }
        }
        self.0.retain(|c| c.before != c.after);
    }

    pub fn undo(&self, state: &mut State) {
        self.0.iter().rev().for_each(|c| state.restore(&c.before));
    }

    pub fn redo(&self, state: &mut State) {
        self.0.iter().for_each(|c| state.restore(&c.after));
    }

    pub fn sections(&self) -> Vec<crate::Section> {
        self.0.iter().map(|c| c.before.section()).collect()
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Step {
    pub label: String,
    pub patch: Patch,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct History {
    pub done: Vec<Step>,
    pub undone: Vec<Step>,
    /// The open transaction: its label and what it changed so far.
    pub open: Option<Step>,
}

impl History {
    /// Records a command's patch: into the open transaction, or as a step of its own.
    pub fn record(&mut self, label: String, patch: Patch) {
        if patch.is_empty() {
            return;
        }
        self.undone.clear();
        match &mut self.open {
            Some(step) => step.patch.merge(patch),
            None => self.push(Step { label, patch }),
        }
    }

    pub fn push(&mut self, step: Step) {
        if step.patch.is_empty() {
            return;
        }
        self.done.push(step);
        if self.done.len() > MAX_STEPS {
            self.done.remove(0);
        }
    }
}
