//! The render loop: tiles over threads, deterministic per seed. (Being written.)
