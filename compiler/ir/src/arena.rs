//! Arenas with typed handles (naga's `Arena<T>`/`Handle<T>`).
//!
//! Invariants:
//! - a [`Handle<T>`] is an index into one [`Arena<T>`]; its `NonZeroU32` representation
//!   makes `Option<Handle<T>>` as small as the handle itself;
//! - every arena keeps a parallel vector of diagnostic spans (`spans.len() == data.len()`):
//!   where the entity was written (the IR text when parsed, the IRL source when lowered);
//! - equality of arenas ignores those spans, so a module parsed back from its text equals
//!   the module that was printed;
//! - a handle from elsewhere (another arena, or parsed from `%9` in a file) may be out of
//!   range: lookups return `Option`, and the validator reports such handles.

use irl_diagnostics::{FileId, Span};
use std::collections::HashMap;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::marker::PhantomData;
use std::num::NonZeroU32;

/// A typed index into an [`Arena<T>`].
pub struct Handle<T> {
    index: NonZeroU32,
    marker: PhantomData<fn() -> T>,
}

impl<T> Handle<T> {
    /// The handle of the 0-based `index`. Indices at `u32::MAX` are clamped, which only a
    /// corrupt input can ask for; the validator then reports the handle as out of range.
    pub const fn from_index(index: usize) -> Handle<T> {
        let i = if index >= (u32::MAX as usize) {
            u32::MAX
        } else {
            index as u32 + 1
        };
        let index = match NonZeroU32::new(i) {
            Some(n) => n,
            // `i >= 1` by construction above.
            None => NonZeroU32::MIN,
        };
        Handle {
            index,
            marker: PhantomData,
        }
    }

    /// The 0-based index.
    pub const fn index(self) -> usize {
        (self.index.get() - 1) as usize
    }
}

impl<T> Clone for Handle<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Handle<T> {}
impl<T> PartialEq for Handle<T> {
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
    }
}
impl<T> Eq for Handle<T> {}
impl<T> PartialOrd for Handle<T> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl<T> Ord for Handle<T> {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.index.cmp(&other.index)
    }
}
impl<T> Hash for Handle<T> {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.index.hash(state)
    }
}
impl<T> fmt::Debug for Handle<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}]", self.index())
    }
}

/// The span used where nothing better is known (file 0, offset 0).
pub const NO_SPAN: Span = Span {
    file: FileId(0),
    start: 0,
    end: 0,
};

/// A growable store of `T` with a diagnostic span per element.
#[derive(Clone)]
pub struct Arena<T> {
    data: Vec<T>,
    spans: Vec<Span>,
}

impl<T> Default for Arena<T> {
    fn default() -> Self {
        Arena {
            data: Vec::new(),
            spans: Vec::new(),
        }
    }
}

impl<T: fmt::Debug> fmt::Debug for Arena<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_map().entries(self.data.iter().enumerate()).finish()
    }
}

impl<T: PartialEq> PartialEq for Arena<T> {
    fn eq(&self, other: &Self) -> bool {
        self.data == other.data
    }
}

impl<T> Arena<T> {
    pub fn new() -> Arena<T> {
        Arena::default()
    }

    pub fn append(&mut self, value: T, span: Span) -> Handle<T> {
        let h = Handle::from_index(self.data.len());
        self.data.push(value);
        self.spans.push(span);
        h
    }

    pub fn len(&self) -> usize {
        self.data.len()
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    pub fn get(&self, h: Handle<T>) -> Option<&T> {
        self.data.get(h.index())
    }

    pub fn get_mut(&mut self, h: Handle<T>) -> Option<&mut T> {
        self.data.get_mut(h.index())
    }

    /// The diagnostic span of `h` ([`NO_SPAN`] for a handle out of range).
    pub fn span(&self, h: Handle<T>) -> Span {
        self.spans.get(h.index()).copied().unwrap_or(NO_SPAN)
    }

    pub fn contains(&self, h: Handle<T>) -> bool {
        h.index() < self.data.len()
    }

    pub fn iter(&self) -> impl Iterator<Item = (Handle<T>, &T)> {
        self.data
            .iter()
            .enumerate()
            .map(|(i, v)| (Handle::from_index(i), v))
    }

    pub fn handles(&self) -> impl Iterator<Item = Handle<T>> + use<T> {
        (0..self.data.len()).map(Handle::from_index)
    }
}

/// An arena that stores each distinct value once (types are interned).
#[derive(Clone)]
pub struct UniqueArena<T: Eq + Hash + Clone> {
    arena: Arena<T>,
    index: HashMap<T, Handle<T>>,
}

impl<T: Eq + Hash + Clone> Default for UniqueArena<T> {
    fn default() -> Self {
        UniqueArena {
            arena: Arena::new(),
            index: HashMap::new(),
        }
    }
}

impl<T: Eq + Hash + Clone + fmt::Debug> fmt::Debug for UniqueArena<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.arena.fmt(f)
    }
}

impl<T: Eq + Hash + Clone> PartialEq for UniqueArena<T> {
    fn eq(&self, other: &Self) -> bool {
        self.arena == other.arena
    }
}

impl<T: Eq + Hash + Clone> UniqueArena<T> {
    /// The handle of `value`, adding it (with `span`) when it is new.
    pub fn insert(&mut self, value: T, span: Span) -> Handle<T> {
        if let Some(h) = self.index.get(&value) {
            return *h;
        }
        let h = self.arena.append(value.clone(), span);
        self.index.insert(value, h);
        h
    }

    pub fn lookup(&self, value: &T) -> Option<Handle<T>> {
        self.index.get(value).copied()
    }

    pub fn get(&self, h: Handle<T>) -> Option<&T> {
        self.arena.get(h)
    }

    pub fn span(&self, h: Handle<T>) -> Span {
        self.arena.span(h)
    }

    pub fn len(&self) -> usize {
        self.arena.len()
    }

    pub fn is_empty(&self) -> bool {
        self.arena.is_empty()
    }

    pub fn contains(&self, h: Handle<T>) -> bool {
        self.arena.contains(h)
    }

    pub fn iter(&self) -> impl Iterator<Item = (Handle<T>, &T)> {
        self.arena.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn option_handle_is_four_bytes() {
        assert_eq!(std::mem::size_of::<Option<Handle<u8>>>(), 4);
    }

    #[test]
    fn append_get_and_span() {
        let mut a = Arena::new();
        let s = Span::new(FileId(1), 3, 5);
        let h = a.append("x", s);
        assert_eq!(h.index(), 0);
        assert_eq!(a.get(h), Some(&"x"));
        assert_eq!(a.span(h), s);
        assert_eq!(a.get(Handle::from_index(7)), None);
        assert_eq!(a.span(Handle::from_index(7)), NO_SPAN);
    }

    #[test]
    fn unique_arena_interns_and_equality_ignores_spans() {
        let mut a = UniqueArena::default();
        let h1 = a.insert(5, NO_SPAN);
        let h2 = a.insert(5, Span::new(FileId(0), 1, 2));
        assert_eq!(h1, h2);
        assert_eq!(a.len(), 1);
        let mut b = UniqueArena::default();
        b.insert(5, Span::new(FileId(3), 9, 9));
        assert!(a == b);
    }
}
