//! Process statistics for benchmarks and render logs: CPU time (which, unlike wall time,
//! means something on a shared machine) and peak resident memory.

/// User + system CPU seconds consumed so far by the whole process (all threads).
/// 0 where the platform does not say.
pub fn cpu_seconds() -> f64 {
    #[cfg(unix)]
    {
        let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
        // SAFETY: getrusage only writes the struct we pass; it is fully initialised
        // (zeroed) beforehand, so it is valid to read even if the call fails.
        let rc = unsafe { libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr()) };
        if rc != 0 {
            return 0.0;
        }
        // SAFETY: zero-initialised above, and rusage is plain integers.
        let usage = unsafe { usage.assume_init() };
        let secs = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
        secs(usage.ru_utime) + secs(usage.ru_stime)
    }
    #[cfg(not(unix))]
    {
        0.0
    }
}

/// Peak resident set size of the process in bytes (Linux `VmHWM`); 0 where unavailable.
pub fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| parse_vm_hwm(&s))
        .unwrap_or(0)
}

/// The `VmHWM:   1234 kB` line of /proc/self/status, in bytes.
fn parse_vm_hwm(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut words = line["VmHWM:".len()..].split_whitespace();
    let value: u64 = words.next()?.parse().ok()?;
    let scale = match words.next() {
        Some("kB") | None => 1024,
        Some("mB") | Some("MB") => 1024 * 1024,
        Some("B") => 1,
        Some(_) => return None,
    };
    value.checked_mul(scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_vm_hwm() {
        let s = "Name:\tx\nVmPeak:\t  999 kB\nVmHWM:\t    2048 kB\nVmRSS:\t 1 kB\n";
        assert_eq!(parse_vm_hwm(s), Some(2048 * 1024));
        assert_eq!(parse_vm_hwm("VmRSS: 5 kB\n"), None);
        assert_eq!(parse_vm_hwm("VmHWM: lots kB\n"), None);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn cpu_seconds_grow_with_work() {
        let before = cpu_seconds();
        assert!(before > 0.0);
        // Spin until the clock visibly moves (getrusage has microsecond resolution).
        let mut x = 0u64;
        while cpu_seconds() < before + 0.01 {
            for i in 0..100_000u64 {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(i);
            }
        }
        std::hint::black_box(x);
        assert!(cpu_seconds() >= before + 0.01);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn peak_rss_is_positive_and_monotone() {
        // The kernel's RSS counters are per-CPU approximations that are folded in lazily,
        // so successive readings may wobble by a few MiB; monotone within that slack.
        const SLACK: u64 = 8 << 20;
        let before = peak_rss_bytes();
        assert!(before > 0);
        // Touch 64 MiB so the high-water mark must reach about that.
        let big = vec![1u8; 64 << 20];
        std::hint::black_box(&big);
        let after = peak_rss_bytes();
        assert!(after + SLACK >= before, "{before} {after}");
        assert!(after + SLACK >= 64 << 20, "{after}");
        drop(big);
        let last = peak_rss_bytes();
        assert!(last + SLACK >= after, "{after} {last}");
    }
}
