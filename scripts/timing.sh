# Shell helpers for the timing scripts (sourced by cold-start.sh and peers.sh).

# Wall time in microseconds of the command given (its output discarded).
wall() {
    local start end
    start=$(date +%s%N)
    "$@" >/dev/null 2>&1
    end=$(date +%s%N)
    echo $(( (end - start) / 1000 ))
}

# The median of the numbers on stdin, one a line.
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

# "WALL CPU": the wall time and the CPU time (user + system, all its threads) in
# microseconds of the command given (its output discarded). The CPU time is what a loaded
# machine does not inflate: other work makes a command wait, not work more.
wall_cpu() {
    python3 - "$@" <<'PY'
import os, sys, time
start = time.perf_counter()
pid = os.fork()
if pid == 0:
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.dup2(null, 2)
    os.execvp(sys.argv[1], sys.argv[1:])
_, _, usage = os.wait4(pid, 0)
wall = time.perf_counter() - start
print(round(wall * 1e6), round((usage.ru_utime + usage.ru_stime) * 1e6))
PY
}
