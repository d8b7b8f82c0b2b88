#![no_main]
use libfuzzer_sys::fuzz_target;
#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let path = common::write_input(data, "ply");
    common::check_err(lightcuts::shapes::read_ply(&path), &path);
});
