//! The model of the chain every generator algorithm reads: its joint frames ([`frames`]), built
//! from a chain's rows by [`rows`] (DH rows in either convention, and origin rows, the shape
//! a URDF joint has: every input format is read into those rows), and the joints' models
//! ([`joint`]).

pub mod frames;
pub mod joint;
pub mod parameters;
pub mod rows;
