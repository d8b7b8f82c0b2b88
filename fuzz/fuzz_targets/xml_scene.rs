#![no_main]
use libfuzzer_sys::fuzz_target;
#[path = "common.rs"]
mod common;

use lightcuts::scene::{self, LoadOptions};
use lightcuts::Diagnostics;

fuzz_target!(|data: &[u8]| {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    // Refuse inputs that name device files or absolute paths: the fuzzer must not read
    // /dev/zero or the machine's files (hostile_inputs covers those by hand).
    if xml.contains("/dev") || xml.contains("/proc") || xml.contains("/sys") {
        return;
    }
    let base = common::write_input(b"", "xml");
    // Small valid data files beside the scene, so that scenes naming them reach the shape
    // and texture builders (seeds/xml_scene/old.xml names them).
    static FILES: std::sync::Once = std::sync::Once::new();
    FILES.call_once(|| {
        let dir = base.parent().unwrap();
        for (name, data) in [
            ("input.obj", &include_bytes!("../seeds/obj/quad.obj")[..]),
            ("input.ply", &include_bytes!("../seeds/ply/binle.ply")[..]),
            ("input.serialized", &include_bytes!("../seeds/serialized/two.serialized")[..]),
            ("input.png", &include_bytes!("../seeds/image/rgb.png")[..]),
            ("input.exr", &include_bytes!("../seeds/image/half.exr")[..]),
        ] {
            std::fs::write(dir.join(name), data).expect("write data file");
        }
    });
    let diag = Diagnostics::new(data.len() % 2 == 0);
    let opts = LoadOptions {
        width: Some(8),
        height: Some(8),
        ..Default::default()
    };
    common::check_err(scene::load_str(xml, &base, &opts, &diag), &base);
});
