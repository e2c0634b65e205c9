//! The scales that decide a pair's state (open against closed, stick
//! against slip) at `STATE_REL_TOL` of them.

use nalgebra::DVector;

use crate::contact::condense::{CondensedFlexibility, Layout};
use crate::contact::system::ContactModel;

/// The displacement scale of a solve: its largest free gap or gap.
pub(super) fn displacement_scale(free_gap: &DVector<f64>, gap: &DVector<f64>) -> f64 {
    free_gap.amax().max(gap.amax()).max(f64::MIN_POSITIVE)
}

/// The traction a motion of `d_scale` produces at the stiffest pair: the
/// largest diagonal entry of `S^-1` (the condensed stiffness, force per
/// displacement) over its pair's length, times `d_scale`. A floor of the
/// traction scale: where nothing is loaded (a punch slid over the block at
/// zero gap) the tractions are round-off of the motion, and a scale made of
/// them alone called a pair at zero pressure stuck or bonded by its noise.
pub(super) fn stiffness_traction(
    model: &ContactModel,
    flex: &CondensedFlexibility,
    layout: &Layout,
    d_scale: f64,
) -> f64 {
    let s_inv = flex.S_inv();
    let stiffest = model
        .pairs
        .iter()
        .enumerate()
        .flat_map(|(p, pr)| {
            let c0 = layout.comp_offset[p];
            (c0..c0 + layout.forms[p].components()).map(move |c| s_inv[(c, c)] / pr.length)
        })
        .filter(|v| v.is_finite())
        .fold(0.0_f64, f64::max);
    stiffest * d_scale
}
