//! What leaves the crate: learned policies saved as versioned JSON files ([`policy_file`]); tables
//! as the C headers an Arduino sketch compiles ([`c_header`], with the state functions from raw
//! readings in [`c_table`]); networks as dependency-free C99 ([`c_mlp`], optionally with 8-bit
//! weights, [`int8`]) and as ONNX ([`onnx`]), both written from one description ([`neural`]) and
//! sized for a microcontroller ([`footprint`]).

pub mod c_header;
pub mod c_mlp;
pub mod c_table;
pub mod footprint;
pub mod int8;
pub mod neural;
pub mod onnx;
pub mod policy_file;
