//! Tangent cones (docs/METHOD.md sections 1-2): the sensed elements of one obstacle, enlarged,
//! grouped into the disjoint cones of directions that hit them.

use super::angular_interval::merge_circular;
use crate::geometry::{angle_of, wrap_angle};
use crate::model::{Extent, PerceivedObstacle, SensedElement};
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
    let mut arcs = Vec::with_capacity(elements.len());
    let mut inside = Vec::with_capacity(elements.len());
    for el in elements {
        match el.extent(rho) {
            Extent::Cone { start_rad, width_rad } => {
                arcs.push((start_rad, width_rad));
                inside.push(false);
            }
            Extent::Inside { toward_rad } => {
                arcs.push((toward_rad - FRAC_PI_2, PI));
                inside.push(true);
            }
        }
    }
    merge_circular(&arcs)
        .into_iter()
        .map(|arc| {
            let members: Vec<SensedElement> = arc.members.iter().map(|&i| elements[i].clone()).collect();
            let is_inside = arc.members.iter().any(|&i| inside[i]);
            let (distance_m, nearest) = members
                .iter()
                .map(|e| (e.distance(), e.nearest_point()))
                .fold((f64::INFINITY, None), |acc, (d, p)| if d < acc.0 { (d, Some(p)) } else { acc });
            let (center_rad, half_width_rad) = if arc.width_rad >= TAU {
                (nearest.map_or(0.0, angle_of), PI)
            } else {
                (wrap_angle(arc.start_rad + arc.width_rad / 2.0), arc.width_rad / 2.0)
            };
            ConeGroup { center_rad, half_width_rad, inside: is_inside, distance_m, elements: members }
        })
        .collect()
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
        PerceivedObstacle {
            name: name.to_string(),
            part,
            is_static,
            is_robot: false,
            velocity,
            acceleration: Vec2::ZERO,
            cone_center_rad: cone.center_rad,
            cone_half_width_rad: cone.half_width_rad,
            inside: cone.inside,
            distance_m: cone.distance_m,
            enlarge_m,
            elements: cone.elements,
        }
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
