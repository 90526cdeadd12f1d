//! The typed storyboard IR.
