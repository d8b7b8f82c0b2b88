#![no_main]
use libfuzzer_sys::fuzz_target;
#[path = "common.rs"]
mod common;

use lightcuts::textures::bitmap::Image;
use lightcuts::Diagnostics;

fuzz_target!(|data: &[u8]| {
    // The format is guessed from the content by the texture loader; the extension is a hint
    // for the film reader, picked from the magic bytes.
    let ext = match data.get(..4) {
        Some([0x76, 0x2f, 0x31, 0x01]) => "exr",
        Some([0x89, b'P', b'N', b'G']) => "png",
        Some([b'#', b'?', ..]) => "hdr",
        Some([0xff, 0xd8, ..]) => "jpg",
        Some([b'B', b'M', ..]) => "bmp",
        _ => "png",
    };
    let path = common::write_input(data, ext);
    let diag = Diagnostics::new(false);
    common::check_err(Image::load(&path, false, &diag), &path);
    common::check_err(lightcuts::film::read_image(&path), &path);
});
