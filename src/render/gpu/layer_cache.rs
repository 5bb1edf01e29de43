//! The cached layer: the shapes a frame sequence draws identically in every frame.
//!
//! In a frame sequence most panels begin with items that do not change from frame to frame
//! (grid lines, the constraint disc, static obstacles). The renderer draws them once into a
//! texture and starts each frame from a copy of it, drawing only the rest. Nothing is marked by
//! hand: the layer is the longest run of leading items each panel shares with the previous
//! frame, checked item by item every frame, so a stale layer is never used.
//!
//! The result is pixel-identical to drawing everything: within a panel the order is kept (the
//! layer holds a prefix of its items, text excepted since all text is drawn last anyway), and
//! across panels the renderer uses the layer only where the panels' rectangles are disjoint and
//! no panel's decorations reach a later panel's rectangle (see [`reorder_is_exact`]).
use crate::render::draw::{Item, Panel, Rgba, Scene};

/// A panel's frame (rectangle, world window, aspect, background) and leading items.
#[derive(Clone, Debug, PartialEq)]
struct PanelPrefix {
    rect_px: (f32, f32, f32, f32),
    world: (f64, f64, f64, f64),
    equal_aspect: bool,
    background: Option<Rgba>,
    items: Vec<Item>,
}

impl PanelPrefix {
    fn of(panel: &Panel, len: usize) -> PanelPrefix {
        PanelPrefix {
            rect_px: panel.rect_px,
            world: panel.world,
            equal_aspect: panel.equal_aspect,
            background: panel.background,
            items: panel.items[..len.min(panel.items.len())].to_vec(),
        }
    }

    fn same_frame(&self, panel: &Panel) -> bool {
        self.rect_px == panel.rect_px
            && self.world == panel.world
            && self.equal_aspect == panel.equal_aspect
            && self.background == panel.background
    }
}

/// What a layer was drawn from: the image size and background, and per panel its frame and the
/// leading items drawn into the layer (their shapes; their text is drawn with the rest).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LayerKey {
    width_px: u32,
    height_px: u32,
    background: Rgba,
    panels: Vec<PanelPrefix>,
}

impl LayerKey {
    /// `scene` with the first `prefix[k]` items of panel `k`.
    pub(crate) fn of(scene: &Scene, prefix: &[usize]) -> LayerKey {
        LayerKey {
            width_px: scene.width_px,
            height_px: scene.height_px,
            background: scene.background,
            panels: scene
                .panels
                .iter()
                .enumerate()
                .map(|(k, p)| PanelPrefix::of(p, prefix.get(k).copied().unwrap_or(0)))
                .collect(),
        }
    }

    /// `scene` with all the items of every panel (to compare the next frame with).
    pub(crate) fn whole(scene: &Scene) -> LayerKey {
        let all: Vec<usize> = scene.panels.iter().map(|p| p.items.len()).collect();
        LayerKey::of(scene, &all)
    }

    fn same_image(&self, scene: &Scene) -> bool {
        self.width_px == scene.width_px
            && self.height_px == scene.height_px
            && self.background == scene.background
            && self.panels.len() == scene.panels.len()
    }

    /// Whether `scene` begins with this layer: the same image and panel frames, and each
    /// panel's items starting with the layer's.
    pub(crate) fn matches(&self, scene: &Scene) -> bool {
        self.same_image(scene)
            && self
                .panels
                .iter()
                .zip(&scene.panels)
                .all(|(cached, panel)| cached.same_frame(panel) && panel.items.starts_with(&cached.items))
    }

    /// Per panel, how many leading items `scene` shares with this key (0 for a panel whose
    /// frame changed); `None` when the image itself changed.
    pub(crate) fn common_prefix(&self, scene: &Scene) -> Option<Vec<usize>> {
        if !self.same_image(scene) {
            return None;
        }
        Some(
            self.panels
                .iter()
                .zip(&scene.panels)
                .map(|(old, panel)| {
                    if !old.same_frame(panel) {
                        return 0;
                    }
                    old.items.iter().zip(&panel.items).take_while(|(a, b)| a == b).count()
                })
                .collect(),
        )
    }

    /// Per panel, the number of leading items in the layer.
    pub(crate) fn prefix(&self) -> Vec<usize> {
        self.panels.iter().map(|p| p.items.len()).collect()
    }

    /// Shapes (items other than text) in the layer: a layer of none is not worth a copy.
    pub(crate) fn shapes(&self) -> usize {
        self.panels.iter().flat_map(|p| &p.items).filter(|i| !matches!(i, Item::Text { .. })).count()
    }
}

/// The scissor rectangle `[x0, y0, x1, y1)` of a panel, as the lowering rounds it.
fn panel_scissor(panel: &Panel, width_px: u32, height_px: u32) -> [f32; 4] {
    let (x, y, w, h) = panel.rect_px;
    let (iw, ih) = (width_px as f32, height_px as f32);
    [x.floor().clamp(0.0, iw), y.floor().clamp(0.0, ih), (x + w).ceil().clamp(0.0, iw), (y + h).ceil().clamp(0.0, ih)]
}

fn overlaps(a: [f32; 4], b: [f32; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Whether drawing every panel's layer first and then every panel's rest gives the same pixels
/// as drawing panel after panel: true when no two panels' rectangles overlap and no panel's
/// decorations (`decoration_bounds[k]`, the pixel box of their shapes) reach a later panel's
/// rectangle. Text is drawn last in both orders.
pub(crate) fn reorder_is_exact(scene: &Scene, decoration_bounds: &[Option<[f32; 4]>]) -> bool {
    let rects: Vec<[f32; 4]> = scene.panels.iter().map(|p| panel_scissor(p, scene.width_px, scene.height_px)).collect();
    let empty = |r: &[f32; 4]| r[2] <= r[0] || r[3] <= r[1];
    for (j, a) in rects.iter().enumerate() {
        for b in rects.iter().skip(j + 1) {
            if !empty(a) && !empty(b) && overlaps(*a, *b) {
                return false;
            }
            if let Some(Some(deco)) = decoration_bounds.get(j) {
                if !empty(b) && overlaps(*deco, *b) {
                    return false;
                }
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::draw::Rgba;

    fn line(y: f64) -> Item {
        Item::Line { points: vec![[0.0, y], [1.0, y]], width_px: 1.0, color: Rgba::BLACK, dash: None, closed: false }
    }

    fn scene(left: Vec<Item>, right: Vec<Item>) -> Scene {
        let mut a = Panel::new((10.0, 10.0, 100.0, 100.0), (0.0, 1.0, 0.0, 1.0));
        a.items = left;
        let mut b = Panel::new((130.0, 10.0, 100.0, 100.0), (0.0, 1.0, 0.0, 1.0));
        b.items = right;
        Scene { width_px: 240, height_px: 120, background: Rgba::WHITE, panels: vec![a, b], font: Default::default() }
    }

    #[test]
    fn common_prefix_stops_at_the_first_difference_per_panel() {
        let before = scene(vec![line(0.1), line(0.2), line(0.3)], vec![line(0.5)]);
        let after = scene(vec![line(0.1), line(0.2), line(0.9)], vec![line(0.6)]);
        let key = LayerKey::whole(&before);
        assert_eq!(key.common_prefix(&after), Some(vec![2, 0]));
        let layer = LayerKey::of(&after, &[2, 0]);
        assert_eq!(layer.shapes(), 2);
        assert!(layer.matches(&after));
        assert!(!layer.matches(&scene(vec![line(0.1), line(0.25)], vec![])), "second item differs");
        let mut moved = after.clone();
        moved.panels[0].world = (0.0, 2.0, 0.0, 1.0);
        assert!(!layer.matches(&moved), "a panel whose world window moved is redrawn");
        assert_eq!(key.common_prefix(&moved), Some(vec![0, 0]));
        let mut resized = after.clone();
        resized.width_px = 300;
        assert_eq!(key.common_prefix(&resized), None);
    }

    #[test]
    fn text_is_not_a_reason_to_keep_a_layer() {
        let text = Item::Text {
            pos: crate::render::draw::TextPos::Px([0.0, 0.0]),
            text: "t".to_string(),
            size_px: 10.0,
            color: Rgba::BLACK,
            anchor: crate::render::draw::Anchor::CENTER,
        };
        let s = scene(vec![text], vec![]);
        assert_eq!(LayerKey::of(&s, &[1, 0]).shapes(), 0);
    }

    #[test]
    fn reordering_is_refused_where_panels_or_decorations_overlap() {
        let s = scene(vec![], vec![]);
        assert!(reorder_is_exact(&s, &[Some([0.0, 0.0, 120.0, 120.0]), None]), "decorations in the gap");
        assert!(!reorder_is_exact(&s, &[Some([0.0, 0.0, 131.0, 120.0]), None]), "reaches the right panel");
        assert!(reorder_is_exact(&s, &[None, Some([0.0, 0.0, 240.0, 120.0])]), "the last panel's may go anywhere");
        let mut overlapping = s.clone();
        overlapping.panels[1].rect_px = (100.0, 10.0, 100.0, 100.0);
        assert!(!reorder_is_exact(&overlapping, &[None, None]));
    }
}
