//! Film: pixel filters, EXR/PNG output, image comparison. (Being written.)
