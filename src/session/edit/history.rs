//! Undo and redo over edit states.

use super::Edit;

/// Most edit states kept.
pub const MAX_HISTORY: usize = 200;

/// The edit states recorded, oldest first, and the one shown.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    states: Vec<Edit>,
    cursor: usize,
}

impl History {
    /// A history holding `first` alone.
    pub fn new(first: Edit) -> History {
        History {
            states: vec![first],
            cursor: 0,
        }
    }

    /// Records `edit` after the current state, dropping the states undone before, unless it
    /// is the current state; keeps at most [`MAX_HISTORY`].
    pub fn checkpoint(&mut self, edit: &Edit) {
        if self.states.get(self.cursor) == Some(edit) {
            return;
        }
        self.states.truncate(self.cursor + 1);
        self.states.push(edit.clone());
        if self.states.len() > MAX_HISTORY {
            self.states.remove(0);
        }
        self.cursor = self.states.len() - 1;
    }

    /// The state before the current one, which becomes current.
    pub fn undo(&mut self) -> Option<Edit> {
        self.cursor = self.cursor.checked_sub(1)?;
        Some(self.states[self.cursor].clone())
    }

    /// The state after the current one, which becomes current.
    pub fn redo(&mut self) -> Option<Edit> {
        let next = self.states.get(self.cursor + 1)?.clone();
        self.cursor += 1;
        Some(next)
    }

    /// `[undo, redo]`: whether each has something to do when `edit` is what is shown (an edit
    /// not recorded yet can be undone).
    pub fn state(&self, edit: &Edit) -> [bool; 2] {
        let dirty = self.states.get(self.cursor) != Some(edit);
        [
            self.cursor > 0 || dirty,
            self.cursor + 1 < self.states.len(),
        ]
    }

    /// Number of states recorded.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Never: a history holds at least its first state.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
}
