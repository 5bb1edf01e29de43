//! Every `shaders/*.wgsl` parses and validates through naga (no GPU needed).
use std::path::PathBuf;

#[test]
fn every_wgsl_file_validates() {
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut checked = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(&folder)
        .expect("shaders/ folder is readable")
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "wgsl"))
        .collect();
    entries.sort();
    for path in entries {
        let source = std::fs::read_to_string(&path).expect("shader is UTF-8 text");
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        checked.push(path);
    }
    assert!(checked.len() >= 3, "expected sdf.wgsl, fill.wgsl and text.wgsl, found {checked:?}");
}

/// Every entry point of every shader survives wgpu's pipeline-constant pass with each value of
/// the `clip_test` override (what `create_render_pipeline` runs; it once rejected a function
/// that plain validation accepted).
#[test]
fn every_entry_point_validates_with_each_override_value() {
    use naga::back::pipeline_constants::process_overrides;
    use naga::back::PipelineConstants;
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut checked = 0;
    for name in ["sdf.wgsl", "fill.wgsl"] {
        let path = folder.join(name);
        let source = std::fs::read_to_string(&path).expect("shader is UTF-8 text");
        let module = naga::front::wgsl::parse_str(&source).expect("parses (see every_wgsl_file_validates)");
        let info =
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::default())
                .validate(&module)
                .expect("validates");
        assert!(module.overrides.iter().any(|(_, o)| o.name.as_deref() == Some("clip_test")), "{name}: clip_test");
        for entry in &module.entry_points {
            for value in [0.0, 1.0] {
                let constants: PipelineConstants = [("clip_test".to_string(), value)].into_iter().collect();
                if let Err(e) = process_overrides(&module, &info, Some((entry.stage, &entry.name)), &constants) {
                    panic!("{name}: entry point {} with clip_test = {value}: {e:?}", entry.name);
                }
                checked += 1;
            }
        }
    }
    assert!(checked >= 2 * 9, "expected 7 SDF and 2 fill fragment programs plus vertex stages, checked {checked}");
}
