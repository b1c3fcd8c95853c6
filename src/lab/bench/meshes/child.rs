//! A watched child process for `bench --suite meshes`: spawned with stderr to a log,
//! killed by a watchdog thread once its resident memory passes a cap or it runs too long,
//! and reaped with `wait4` for its peak resident memory. [`super::measure`] runs each
//! tool's render through [`run_child`].

use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::time::{Duration, Instant};

/// Why a child was killed.
const KILLED_MEMORY: u8 = 1;
const KILLED_TIME: u8 = 2;

/// Limits a child is held to.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limits {
    pub max_rss: u64,
    pub max_time: Duration,
}

impl Limits {
    /// 8 GiB or 60% of the memory available now, whichever is less; 10 minutes.
    pub(super) fn for_this_machine() -> Self {
        let available = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .and_then(|t| kib_field(&t, "MemAvailable"))
            .unwrap_or(u64::MAX / 2);
        Limits {
            max_rss: (8u64 << 30).min(available / 10 * 6),
            max_time: Duration::from_secs(600),
        }
    }
}

/// `Key:   123 kB` of a /proc file, in bytes.
fn kib_field(text: &str, key: &str) -> Option<u64> {
    text.lines()
        .find_map(|l| l.strip_prefix(key)?.strip_prefix(':'))
        .and_then(|v| v.trim().strip_suffix("kB"))
        .and_then(|v| v.trim().parse::<u64>().ok())
        .map(|kb| kb * 1024)
}

/// Runs `cmd` (stdout discarded, stderr to `log`), watched: killed over `limits`. Returns
/// the wall time and the peak resident memory in bytes, or, unless it exited 0, why not
/// (the program's name, what happened, the log). The `unsafe` is libc's: `kill`, `waitid` (without reaping) and `wait4`
/// (reaping, for the rusage), none of which std offers.
#[allow(unsafe_code)]
pub(super) fn run_child(
    cmd: &mut Command,
    log: &Path,
    limits: Limits,
) -> std::result::Result<(Duration, u64), String> {
    let what = Path::new(cmd.get_program())
        .file_name()
        .unwrap_or(cmd.get_program())
        .to_string_lossy()
        .into_owned();
    let err_file = std::fs::File::create(log).map_err(|e| format!("{}: {e}", log.display()))?;
    let start = Instant::now();
    let child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(err_file)
        .spawn()
        .map_err(|e| format!("{what}: {e}"))?;
    let pid = child.id() as libc::pid_t;
    let (done, killed) = (Arc::new(AtomicBool::new(false)), Arc::new(AtomicU8::new(0)));
    let watchdog = {
        let (done, killed) = (done.clone(), killed.clone());
        std::thread::spawn(move || {
            let status = format!("/proc/{pid}/status");
            while !done.load(Ordering::Acquire) {
                let rss = std::fs::read_to_string(&status)
                    .ok()
                    .and_then(|t| kib_field(&t, "VmRSS"))
                    .unwrap_or(0);
                let why = if rss > limits.max_rss {
                    KILLED_MEMORY
                } else if start.elapsed() > limits.max_time {
                    KILLED_TIME
                } else {
                    0
                };
                if why != 0 {
                    killed.store(why, Ordering::Release);
                    // The child is not reaped before `done` is set (waitid WNOWAIT below),
                    // so the pid is still the child's, at worst a zombie.
                    // SAFETY: kill has no memory-safety preconditions.
                    unsafe { libc::kill(pid, libc::SIGKILL) };
                    return;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
        })
    };
    // Wait for the exit without reaping, so the watchdog cannot signal a reused pid.
    loop {
        // SAFETY: siginfo_t is plain data; waitid writes it.
        let mut info: libc::siginfo_t = unsafe { std::mem::zeroed() };
        // SAFETY: a valid pointer to a siginfo_t.
        let r = unsafe {
            libc::waitid(
                libc::P_PID,
                pid as libc::id_t,
                &mut info,
                libc::WEXITED | libc::WNOWAIT,
            )
        };
        if r == 0 || std::io::Error::last_os_error().kind() != std::io::ErrorKind::Interrupted {
            break;
        }
    }
    let wall = start.elapsed();
    done.store(true, Ordering::Release);
    let _ = watchdog.join();
    let mut status = 0;
    // SAFETY: rusage is plain data; wait4 writes it.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: valid pointers; reaps the child waited for above.
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    drop(child);
    if r != pid {
        return Err(format!(
            "{what}: wait4: {}",
            std::io::Error::last_os_error()
        ));
    }
    let peak = u64::try_from(usage.ru_maxrss).unwrap_or(0) * 1024;
    let failure = match killed.load(Ordering::Acquire) {
        KILLED_MEMORY => Some(format!(
            "killed over {} MiB after {:.1} s",
            limits.max_rss >> 20,
            wall.as_secs_f64()
        )),
        KILLED_TIME => Some(format!("killed after {:.0} s", wall.as_secs_f64())),
        _ if libc::WIFSIGNALED(status) => Some(format!(
            "killed by signal {} after {:.1} s",
            libc::WTERMSIG(status),
            wall.as_secs_f64()
        )),
        _ if libc::WEXITSTATUS(status) != 0 => {
            Some(format!("exit status {}", libc::WEXITSTATUS(status)))
        }
        _ => None,
    };
    match failure {
        None => Ok((wall, peak)),
        Some(f) => Err(format!("{what}: {f} (log: {})", log.display())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_child_over_its_memory_cap_is_killed() {
        let dir = std::env::temp_dir().join(format!("bp-meshes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let log = dir.join("child.log");
        let limits = Limits {
            max_rss: 64 << 20,
            max_time: Duration::from_secs(20),
        };
        // python is not everywhere; `sh` growing a string is.
        let mut cmd = Command::new("sh");
        cmd.args([
            "-c",
            "x=aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa; while true; do x=$x$x; done",
        ]);
        let e = run_child(&mut cmd, &log, limits).unwrap_err();
        assert!(e.starts_with("sh: killed over 64 MiB after "), "{e}");
        let mut ok = Command::new("sh");
        ok.args(["-c", "echo hi >&2"]);
        let (wall, peak) = run_child(&mut ok, &log, limits).unwrap();
        assert!(wall < Duration::from_secs(20) && peak > 0);
        assert_eq!(std::fs::read_to_string(&log).unwrap(), "hi\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
