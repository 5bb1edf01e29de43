//! Tangent cones (docs/METHOD.md sections 1-2): the sensed elements of one obstacle, enlarged,
//! grouped into the disjoint cones of directions that hit them.

use super::angular_interval::{merge_circular_into, merge_one, MergedArc};
use crate::geometry::{angle_of, wrap_angle};
use crate::model::{Extent, PerceivedObstacle, SensedElement};
use crate::scratch::ScratchVec;
use crate::Vec2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// A cone of directions from the robot's centre that hit an enlarged sensed piece.
#[derive(Debug, Clone, PartialEq)]
pub struct ConeGroup {
    /// Direction of the cone's centre line (world angle, wrapped).
    pub center_rad: f64,
    /// Half of the cone's opening; π when the cone is every direction.
    pub half_width_rad: f64,
    /// The robot's centre is inside the enlargement (C-distance 0).
    pub inside: bool,
    /// Distance from the robot's centre to the true (not enlarged) sensed boundary.
    pub distance_m: f64,
    /// The sensed elements that make the cone.
    pub elements: Vec<SensedElement>,
}

/// Groups the elements of one obstacle into cones. Where the robot's centre is inside an
/// element's enlargement, that element blocks the half-plane of directions towards its nearest
/// point (a choice the paper leaves open: moving away stays possible).
pub fn tangent_cones(elements: &[SensedElement], rho: f64) -> Vec<ConeGroup> {
    let mut out = Vec::new();
    each_tangent_cone(elements, rho, |cone, members| {
        out.push(ConeGroup {
            center_rad: cone.center_rad,
            half_width_rad: cone.half_width_rad,
            inside: cone.inside,
            distance_m: cone.distance_m,
            elements: members.to_vec(),
        })
    });
    out
}

/// A cone of [`each_tangent_cone`]: a [`ConeGroup`] without its elements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    /// Direction of the cone's centre line (world angle, wrapped).
    pub center_rad: f64,
    /// Half of the cone's opening; π when the cone is every direction.
    pub half_width_rad: f64,
    /// The robot's centre is inside the enlargement (C-distance 0).
    pub inside: bool,
    /// Distance from the robot's centre to the true (not enlarged) sensed boundary.
    pub distance_m: f64,
}

crate::scratch::pooled!(SensedElement, (f64, f64));

/// As [`tangent_cones`], handing each cone and its elements to `f` in order, with reused
/// working lists (nothing is allocated once this thread's lists have grown). Each element's
/// nearest point is found once, for its extent and for its cone's distance; an obstacle of
/// one element (a disc: every robot) is one cone and needs no lists at all.
pub fn each_tangent_cone(elements: &[SensedElement], rho: f64, mut f: impl FnMut(Cone, &[SensedElement])) {
    if let [el] = elements {
        let nearest = el.nearest();
        let (arc, is_inside) = arc_of(el.extent_from(rho, nearest));
        let (distance_m, near) = closest([nearest.point]);
        f(cone_of(&merge_one(arc), distance_m, near, is_inside), elements);
        return;
    }
    let mut arcs: ScratchVec<(f64, f64)> = ScratchVec::new();
    let mut inside: ScratchVec<bool> = ScratchVec::new();
    let mut nearest: ScratchVec<Vec2> = ScratchVec::new();
    for el in elements {
        let near = el.nearest();
        let (arc, is_inside) = arc_of(el.extent_from(rho, near));
        arcs.push(arc);
        inside.push(is_inside);
        nearest.push(near.point);
    }
    let mut merged = ScratchVec::new();
    let mut indices = ScratchVec::new();
    merge_circular_into(&arcs, &mut merged, &mut indices);
    let mut members: ScratchVec<SensedElement> = ScratchVec::new();
    for arc in merged.iter() {
        let of_arc = &indices[arc.members.0 as usize..arc.members.1 as usize];
        members.clear();
        members.extend(of_arc.iter().map(|&i| elements[i]));
        let is_inside = of_arc.iter().any(|&i| inside[i]);
        let (distance_m, near) = closest(of_arc.iter().map(|&i| nearest[i]));
        f(cone_of(arc, distance_m, near, is_inside), &members);
    }
}

/// An element's extent as an arc of directions `(start, width)`, and whether the robot's
/// centre is inside the enlargement (then the half-plane towards the nearest point).
fn arc_of(extent: Extent) -> ((f64, f64), bool) {
    match extent {
        Extent::Cone { start_rad, width_rad } => ((start_rad, width_rad), false),
        Extent::Inside { toward_rad } => ((toward_rad - FRAC_PI_2, PI), true),
    }
}

/// The distance of the nearest of `points` and that point, the first of equals (none, and an
/// infinite distance, where no distance is finite).
fn closest(points: impl IntoIterator<Item = Vec2>) -> (f64, Option<Vec2>) {
    points
        .into_iter()
        .map(|p| (p.length(), p))
        .fold((f64::INFINITY, None), |acc, (d, p)| if d < acc.0 { (d, Some(p)) } else { acc })
}

/// The cone of a merged arc whose nearest member is at `distance_m`, at `nearest`.
fn cone_of(arc: &MergedArc, distance_m: f64, nearest: Option<Vec2>, inside: bool) -> Cone {
    let (center_rad, half_width_rad) = if arc.width_rad >= TAU {
        (nearest.map_or(0.0, angle_of), PI)
    } else {
        (wrap_angle(arc.start_rad + arc.width_rad / 2.0), arc.width_rad / 2.0)
    };
    Cone { center_rad, half_width_rad, inside, distance_m }
}

impl PerceivedObstacle {
    /// One tangent cone of a sensed obstacle, enlarged by `enlarge_m`, with zero acceleration.
    pub fn from_cone(
        name: &str,
        part: usize,
        is_static: bool,
        velocity: Vec2,
        enlarge_m: f64,
        cone: ConeGroup,
    ) -> Self {
        let head = Cone {
            center_rad: cone.center_rad,
            half_width_rad: cone.half_width_rad,
            inside: cone.inside,
            distance_m: cone.distance_m,
        };
        let mut o = PerceivedObstacle {
            name: String::new(),
            part,
            is_static,
            is_robot: false,
            velocity,
            acceleration: Vec2::ZERO,
            cone_center_rad: 0.0,
            cone_half_width_rad: 0.0,
            inside: false,
            distance_m: 0.0,
            enlarge_m,
            elements: cone.elements,
        };
        o.name.push_str(name);
        o.set_cone(head);
        o
    }

    /// Makes this piece the `part`-th cone of a sensed obstacle, as [`PerceivedObstacle::from_cone`]
    /// does, reusing its name's and elements' buffers.
    #[allow(clippy::too_many_arguments)]
    pub fn refill(
        &mut self,
        name: &str,
        part: usize,
        is_static: bool,
        is_robot: bool,
        velocity: Vec2,
        enlarge_m: f64,
        cone: Cone,
        elements: &[SensedElement],
    ) {
        self.name.clear();
        self.name.push_str(name);
        self.part = part;
        self.is_static = is_static;
        self.is_robot = is_robot;
        self.velocity = velocity;
        self.acceleration = Vec2::ZERO;
        self.enlarge_m = enlarge_m;
        self.elements.clear();
        self.elements.extend_from_slice(elements);
        self.set_cone(cone);
    }

    fn set_cone(&mut self, cone: Cone) {
        self.cone_center_rad = cone.center_rad;
        self.cone_half_width_rad = cone.half_width_rad;
        self.inside = cone.inside;
        self.distance_m = cone.distance_m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec2;

    #[test]
    fn polygon_edges_merge_into_one_cone() {
        let sq = [
            SensedElement::Segment { a: Vec2::new(1.0, -0.5), b: Vec2::new(1.0, 0.5) },
            SensedElement::Segment { a: Vec2::new(1.0, 0.5), b: Vec2::new(2.0, 0.5) },
            SensedElement::Segment { a: Vec2::new(2.0, 0.5), b: Vec2::new(2.0, -0.5) },
            SensedElement::Segment { a: Vec2::new(2.0, -0.5), b: Vec2::new(1.0, -0.5) },
        ];
        let g = tangent_cones(&sq, 0.35);
        assert_eq!(g.len(), 1, "one square, one cone");
        assert!(g[0].center_rad.abs() < 1e-12, "symmetric about the x axis");
        let expect = 0.5f64.atan2(1.0) + (0.35 / 1.25f64.sqrt()).asin();
        assert!((g[0].half_width_rad - expect).abs() < 1e-12, "touches the near corners' discs");
        assert!((g[0].distance_m - 1.0).abs() < 1e-12, "nearest face at 1 m");
    }

    #[test]
    fn separate_pieces_give_separate_cones() {
        let els = [
            SensedElement::Segment { a: Vec2::new(1.0, 0.8), b: Vec2::new(1.0, 1.2) },
            SensedElement::Segment { a: Vec2::new(1.0, -0.8), b: Vec2::new(1.0, -1.2) },
        ];
        assert_eq!(tangent_cones(&els, 0.1).len(), 2, "a gap between them");
    }
}
