//! Geometric bounds of a light cluster seen from a receiver point. (Being written.)
