//! The parsed `--wrench FRAME:fx,fy,fz,mx,my,mz` flags ([`WrenchArgs`]): external wrenches that
//! the environment applies on the robot at frames, for `inverse`, `forward` and `derivatives`.
//! Each becomes the external force on the frame's body ([`rodyn::kinematics::wrench_at_frame`]), fed to `rnea_with_forces`,
//! `aba_with_forces` or the `_with_forces` derivatives; τ = rnea − Σ J_fᵀ w_f.

use crate::args::WrenchArgs;
use crate::load::find_frame;
use crate::text::clean;
use anyhow::{bail, Context, Result};
use rodyn::kinematics::{wrench_at_frame, FrameConvention, KinematicsData};
use rodyn::spatial::Force;
use rodyn::Model;

/// The parsed wrenches of a command, with the buffers that turn them into body forces at a q.
#[derive(Clone, Debug)]
pub struct Loads {
    /// (frame index, wrench: `f` force in N, `n` moment in N·m).
    wrenches: Vec<(usize, Force)>,
    convention: FrameConvention,
    kd: KinematicsData,
    fext: Vec<Force>,
}

impl Loads {
    /// The wrenches of `args` on `model`; `None` when there are none.
    pub fn parse(model: &Model, args: &WrenchArgs) -> Result<Option<Loads>> {
        if args.wrench.is_empty() {
            return Ok(None);
        }
        let mut wrenches = Vec::with_capacity(args.wrench.len());
        for text in &args.wrench {
            wrenches.push(parse_one(model, text).with_context(|| format!("--wrench {}", clean(text)))?);
        }
        Ok(Some(Loads {
            wrenches,
            convention: args.wrench_convention,
            kd: KinematicsData::new(model),
            fext: vec![Force::zero(); model.nv()],
        }))
    }

    /// The external force on every body (body frame, as `rnea_with_forces` takes them) at `q`.
    pub fn body_forces(&mut self, model: &Model, q: &[f64]) -> &[Force] {
        self.fext.iter_mut().for_each(|f| *f = Force::zero());
        for (frame, w) in &self.wrenches {
            if let Some((body, f)) = wrench_at_frame(model, &mut self.kd, q, *frame, w, self.convention) {
                self.fext[body] += f;
            }
        }
        &self.fext
    }
}

/// `FRAME:fx,fy,fz,mx,my,mz` → (frame index, wrench). The frame name may itself contain `:`; the
/// numbers follow the last one.
fn parse_one(model: &Model, text: &str) -> Result<(usize, Force)> {
    let Some((name, values)) = text.rsplit_once(':') else {
        bail!("expected FRAME:fx,fy,fz,mx,my,mz (a frame name, a colon, six numbers)");
    };
    let frame = find_frame(model, name)?;
    let numbers: Vec<&str> = values.split(',').map(str::trim).collect();
    if numbers.len() != 6 {
        bail!(
            "expected six numbers after the frame name (fx,fy,fz in N, mx,my,mz in N·m), got {}",
            numbers.len()
        );
    }
    let mut w = [0.0; 6];
    for (k, (x, s)) in w.iter_mut().zip(&numbers).enumerate() {
        let label = ["fx", "fy", "fz", "mx", "my", "mz"][k];
        *x = s
            .parse::<f64>()
            .ok()
            .with_context(|| format!("{label} = `{}` is not a number", clean(s)))?;
        if !x.is_finite() {
            bail!("{label} = {} is not finite", clean(s));
        }
    }
    Ok((
        frame,
        Force::new(
            nalgebra::Vector3::new(w[3], w[4], w[5]),
            nalgebra::Vector3::new(w[0], w[1], w[2]),
        ),
    ))
}
