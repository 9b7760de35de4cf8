//! A value computed once per run: [`Kept`] holds it (set by the figure that
//! computed it, or by the first reader that computes it with the figure's
//! function and settings; the first kept wins), [`PerVariant`] one per
//! model variant.

use std::sync::OnceLock;

use model::Variant;

use crate::error::FigureError;

/// A value set at most once.
#[derive(Debug)]
pub struct Kept<T>(OnceLock<T>);

impl<T> Default for Kept<T> {
    fn default() -> Self {
        Self(OnceLock::new())
    }
}

impl<T> Kept<T> {
    /// Keep `data` (the first kept wins).
    pub fn keep(&self, data: T) {
        let _ = self.0.set(data);
    }

    /// The value, if kept.
    pub fn get(&self) -> Option<&T> {
        self.0.get()
    }

    /// The value, or the default kept.
    pub fn or_default(&self) -> &T
    where
        T: Default,
    {
        self.0.get_or_init(T::default)
    }

    /// The value, or `f()` kept (an error of `f` keeps nothing).
    ///
    /// # Errors
    /// `f`'s.
    pub fn or(&self, f: impl FnOnce() -> Result<T, FigureError>) -> Result<&T, FigureError> {
        if let Some(x) = self.0.get() {
            return Ok(x);
        }
        let x = f()?;
        Ok(self.0.get_or_init(|| x))
    }
}

/// A [`Kept`] value per variant.
#[derive(Debug)]
pub struct PerVariant<T>([Kept<T>; 4]);

impl<T> Default for PerVariant<T> {
    fn default() -> Self {
        Self(Default::default())
    }
}

impl<T> PerVariant<T> {
    /// The value of `v`.
    pub fn of(&self, v: Variant) -> &Kept<T> {
        &self.0[slot(v)]
    }
}

/// The index of `v` in [`Variant::ALL`].
fn slot(v: Variant) -> usize {
    Variant::ALL
        .iter()
        .position(|&w| w == v)
        .expect("known variant")
}
