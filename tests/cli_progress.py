"""Progress lines (issue 28): on a terminal, bsfit and bsinfo show where they are on stderr, one
line overwritten in place; -q silences it, as it silences the summary; off a terminal (a pipe, a
file) there is none. stderr is a pseudo-terminal here (pty)."""
import os
import pty
import subprocess

from clitest import args, check, finish

a = args()
w = a.work
soleus = os.path.join(a.data, "soleus-contours.json")
solid = os.path.join(w, "soleus.json")


def on_terminal(tool, *argv):
    """Runs `tool argv` with stderr a pseudo-terminal; returns (exit code, what stderr showed)."""
    master, slave = pty.openpty()
    proc = subprocess.Popen([os.path.join(a.bin, tool), *argv], stdout=subprocess.PIPE,
                            stderr=slave, stdin=subprocess.DEVNULL)
    os.close(slave)
    shown = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:  # EIO: the tool closed its end
            break
        if not chunk:
            break
        shown += chunk
    proc.communicate()
    os.close(master)
    return proc.returncode, shown.decode(errors="replace")


rc, shown = on_terminal("bsfit", soleus, "-o", solid)
check(rc == 0, f"bsfit failed ({rc}): {shown}")
check("bsfit: fitting" in shown and "\r\033[K" in shown,
      f"bsfit showed no progress line on a terminal:\n{shown!r}")
rc, shown = on_terminal("bsfit", soleus, "-o", solid, "-q")
check(rc == 0 and shown == "", f"bsfit -q showed something on the terminal ({rc}):\n{shown!r}")
rc, shown = on_terminal("bsinfo", solid)
check(rc == 0 and "bsinfo: measuring" in shown, f"bsinfo showed no progress line ({rc}):\n{shown!r}")
rc, shown = on_terminal("bsinfo", solid, "-q")
check(rc == 0 and shown == "", f"bsinfo -q showed something on the terminal ({rc}):\n{shown!r}")
r = subprocess.run([os.path.join(a.bin, "bsinfo"), solid, "-q"], capture_output=True, text=True)
check(r.returncode == 0 and "volume" in r.stdout, f"bsinfo -q printed no measures:\n{r.stdout!r}")
r = subprocess.run([os.path.join(a.bin, "bsfit"), soleus, "-o", solid], capture_output=True,
                   text=True)
check(r.returncode == 0 and "\r" not in r.stderr, f"progress off a terminal:\n{r.stderr!r}")
print("progress lines: shown on a terminal, silenced by -q, none on a pipe")
finish("cli_progress")
