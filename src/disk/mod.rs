//! The disk, read and written safely: sources are read only from regular
//! files ([`read`]), outputs are checked before anything is written
//! ([`refuse`]) and then replaced together and atomically ([`write`]).
//!
//! Every command that reads a source or writes an output goes through here,
//! so that a FIFO never blocks a build, a device node is never replaced, a
//! temporary file is never followed through a symbolic link, and a `.gltf`
//! never sits beside the `.bin` of another run.

pub mod outputs;
pub mod read;
pub mod refuse;
pub mod write;

pub use outputs::{one_line, replace_outputs, CANNOT_WRITE};
pub use read::{open_regular, read_regular};
pub use refuse::{refuse_outputs, OUTPUTS_COLLIDE, OUTPUT_IS_INPUT, OUTPUT_NOT_A_FILE};
pub use write::{write_file, write_files, write_with, TEMP_PREFIX};
