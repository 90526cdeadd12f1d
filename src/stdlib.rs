//! The standard library shipped inside the binary.
