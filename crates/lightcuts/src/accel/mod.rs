//! Ray casting: closest hit and any-hit shadow queries over a BVH. (Being written.)
