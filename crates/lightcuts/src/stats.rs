//! Process statistics: CPU seconds and peak memory. (Being written.)
