"""Run a subprocess and measure it: the wall time and the CPU time of the child (shared by
verify.run_csph and det1d_ref.det1d)."""
import resource
import subprocess
import time


def run_timed(cmd, merge_stderr):
    """subprocess.run(cmd) with text output; returns (completed process, wall s, CPU s). With
    merge_stderr, stderr goes into stdout."""
    t0 = time.monotonic()
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(cmd, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT if merge_stderr else subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return proc, wall, (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
