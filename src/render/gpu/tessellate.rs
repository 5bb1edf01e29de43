//! Triangulation of simple (possibly non-convex) polygons with lyon, in pixel space.
use lyon_tessellation::geom::point;
use lyon_tessellation::path::Polygon;
use lyon_tessellation::{BuffersBuilder, FillOptions, FillTessellator, FillVertex, VertexBuffers};

/// Triangles (three points each, flattened) covering `polygon_px` by the non-zero rule, or the
/// lyon error text.
pub(crate) fn fill_triangles_px(
    tessellator: &mut FillTessellator,
    polygon_px: &[[f32; 2]],
) -> Result<Vec<[f32; 2]>, String> {
    if polygon_px.len() < 3 {
        return Ok(Vec::new());
    }
    let points: Vec<_> = polygon_px.iter().map(|p| point(p[0], p[1])).collect();
    let mut buffers: VertexBuffers<[f32; 2], u32> = VertexBuffers::new();
    tessellator
        .tessellate_polygon(
            Polygon { points: &points, closed: true },
            &FillOptions::non_zero(),
            &mut BuffersBuilder::new(&mut buffers, |v: FillVertex| v.position().to_array()),
        )
        .map_err(|e| format!("{e:?}"))?;
    Ok(buffers.indices.iter().filter_map(|&i| buffers.vertices.get(i as usize).copied()).collect())
}

/// Triangles of a convex polygon as a fan from its first vertex.
pub(crate) fn fan_triangles_px(polygon_px: &[[f32; 2]]) -> Vec<[f32; 2]> {
    let mut out = Vec::with_capacity(polygon_px.len().saturating_sub(2) * 3);
    for i in 1..polygon_px.len().saturating_sub(1) {
        out.extend_from_slice(&[polygon_px[0], polygon_px[i], polygon_px[i + 1]]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(triangles: &[[f32; 2]]) -> f32 {
        triangles
            .chunks(3)
            .map(|t| {
                0.5 * ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1])).abs()
            })
            .sum()
    }

    #[test]
    fn non_convex_l_shape_keeps_its_area() {
        let l_shape = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]];
        let triangles = fill_triangles_px(&mut FillTessellator::new(), &l_shape).unwrap();
        assert!((area(&triangles) - 3.0).abs() < 1e-4, "area {}", area(&triangles));
    }

    #[test]
    fn fan_of_square_is_two_triangles() {
        let fan = fan_triangles_px(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!(fan.len(), 6, "two triangles");
        assert!((area(&fan) - 1.0).abs() < 1e-6, "unit area");
    }
}
