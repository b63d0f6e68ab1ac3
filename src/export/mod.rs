//! What leaves the crate: learned policies saved as versioned JSON files ([`policy_file`]), and a
//! maze table as the C header an Arduino sketch compiles ([`c_header`]), the paper's deployment.

pub mod c_header;
pub mod policy_file;
