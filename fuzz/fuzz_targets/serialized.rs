#![no_main]
use libfuzzer_sys::fuzz_target;
#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let path = common::write_input(data, "serialized");
    // The last byte picks the shape index (0..3), the rest is the file.
    let idx = data.last().map_or(0, |b| (*b % 4) as u32);
    common::check_err(lightcuts::shapes::read_serialized(&path, idx), &path);
    common::check_err(lightcuts::shapes::serialized_shape_count(&path), &path);
});
