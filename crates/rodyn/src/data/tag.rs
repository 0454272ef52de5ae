//! The model a workspace ([`Data`](crate::Data), [`KinematicsData`](crate::kinematics::KinematicsData))
//! was made for, checked at the top of every call that takes both.

use crate::model::Model;

/// A model's identity (its id, kept by clones), with its name and nv for the message.
#[derive(Clone, Debug)]
pub(crate) struct ModelTag {
    id: u64,
    name: String,
    nv: usize,
}

impl ModelTag {
    /// The tag of `model`.
    pub(crate) fn of(model: &Model) -> ModelTag {
        ModelTag {
            id: model.id(),
            name: model.name().to_string(),
            nv: model.nv(),
        }
    }

    /// Is `model` the tagged one (or a clone of it)?
    #[inline(always)]
    pub(crate) fn matches(&self, model: &Model) -> bool {
        self.id == model.id()
    }

    /// Panics unless `model` is the tagged one; `workspace` names the type in the message.
    #[inline(always)]
    pub(crate) fn check(&self, model: &Model, workspace: &'static str) {
        if !self.matches(model) {
            self.mismatch(model, workspace);
        }
    }

    #[cold]
    #[inline(never)]
    fn mismatch(&self, model: &Model, workspace: &str) -> ! {
        panic!(
            "rodyn: a {workspace} made for model `{}` (id {}, nv = {}) was used with model `{}` (id {}, nv = {}): \
             make one {workspace} per model with {workspace}::new(&model)",
            self.name,
            self.id,
            self.nv,
            model.name(),
            model.id(),
            model.nv()
        )
    }
}
