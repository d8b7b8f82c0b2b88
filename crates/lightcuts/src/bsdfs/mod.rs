//! BSDFs, one file per Mitsuba plugin. (Being written.)
