//! One module per subcommand: each parses nothing, computes through the runtime, and returns
//! the rendered text.

pub mod matrices;
pub mod verify;
