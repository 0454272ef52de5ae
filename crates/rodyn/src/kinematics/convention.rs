//! The coordinates of a frame's velocities, Jacobians and wrenches: [`FrameConvention`] (see
//! the [module documentation](super)).

/// The coordinates of a frame's velocities, Jacobians and wrenches (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum FrameConvention {
    /// At the frame origin, in world axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).
    #[default]
    WorldAligned,
    /// At the frame origin, in the frame's axes (Pinocchio's `LOCAL`).
    Local,
    /// At the world origin, in world axes: spatial coordinates (Pinocchio's `WORLD`).
    World,
}

impl FrameConvention {
    /// All three, in the order of the enum.
    pub const ALL: [FrameConvention; 3] = [
        FrameConvention::WorldAligned,
        FrameConvention::Local,
        FrameConvention::World,
    ];

    /// "world-aligned", "local" or "world" (the CLI's `--frame-convention` values).
    pub fn name(self) -> &'static str {
        match self {
            FrameConvention::WorldAligned => "world-aligned",
            FrameConvention::Local => "local",
            FrameConvention::World => "world",
        }
    }

    /// The convention called [`FrameConvention::name`] `s`.
    pub fn parse(s: &str) -> Option<FrameConvention> {
        FrameConvention::ALL.into_iter().find(|c| c.name() == s)
    }
}
