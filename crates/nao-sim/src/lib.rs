//! An articulated NAO H25 V5 in the Rapier physics engine.
#![warn(missing_docs)]
