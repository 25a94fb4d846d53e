/// A planar pose in the base frame's x–y plane.
///
/// `x`, `y` in metres; `phi` in radians, the angle from the base x axis to the frame's x axis,
/// counter-clockwise about base z.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose2<T = f64> {
    pub x: T,
    pub y: T,
    pub phi: T,
}
