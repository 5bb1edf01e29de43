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
    assert!(checked.len() >= 2, "expected sdf.wgsl and fill.wgsl, found {checked:?}");
}
