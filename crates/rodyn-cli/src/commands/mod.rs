//! One module per command (the generic quantity commands share `quantity`). A command imports
//! only the shared layers of the crate (arguments, loading, the evaluator, the batch engine,
//! the printers, the readers, figures and page), never another command.

pub mod bench;
pub mod derivatives;
pub mod equations;
pub mod info;
pub mod jacobian;
pub mod kinematics;
pub mod models;
pub mod plot;
pub mod quantity;
pub mod regressor;
pub mod simulate;
pub mod terms;
pub mod trajectory;
pub mod view;
