//! A genetic algorithm over bounded real genes.
#![warn(missing_docs)]
