//! The ratbez editor's logic, kept apart from the window so it can be tested headless: the editable
//! document with its commands and undo history ([`model`]), live re-fairing of the segments an edit touched
//! ([`fairing`]), the thesis' offset drawings ([`overlay`]) and the model ↔ screen transform ([`view`]).

pub mod fairing;
pub mod model;
pub mod overlay;
pub mod view;
