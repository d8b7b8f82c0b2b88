#![no_main]
use libfuzzer_sys::fuzz_target;
#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let path = common::write_input(data, "obj");
    let flip = data.first().is_some_and(|b| b & 1 == 1);
    common::check_err(lightcuts::shapes::read_obj(&path, flip), &path);
});
