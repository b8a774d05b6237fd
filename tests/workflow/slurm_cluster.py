"""A one-node SLURM cluster on localhost for a test: munged with its own key and socket, slurmctld
and slurmd from a generated slurm.conf (free ports, every file under one folder, no accounting
database, no cgroups), started and stopped by the test (each daemon by the pid it wrote). Needs
Debian's slurm-wlm and munge (scripts/install-deps.sh) and root, as slurmd starts jobs as their
user. start() returns the environment for the client commands, or raises Unavailable saying why
(also when BSOLID_NO_SLURM is set, to try the fallback)."""
import os
import shutil
import signal
import socket
import subprocess
import time


class Unavailable(Exception):
    pass


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    def __init__(self, folder, cpus=2, memory_mb=4000):
        self.dir = os.path.abspath(folder)
        self.cpus, self.memory_mb = cpus, memory_mb
        self.pid_files = []
        self.conf = os.path.join(self.dir, "slurm.conf")

    def _need(self, *programs):
        missing = [p for p in programs if not shutil.which(p, path=os.environ.get("PATH", "") + ":/usr/sbin:/sbin")]
        if missing:
            raise Unavailable(f"{', '.join(missing)} not installed (Debian: slurm-wlm munge, scripts/install-deps.sh)")

    def _wait(self, what, ready, seconds=30, log=None):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if ready():
                return
            time.sleep(0.25)
        tail = ""
        if log and os.path.exists(log):
            with open(log, errors="replace") as f:
                tail = "".join(f.readlines()[-8:])
        raise Unavailable(f"{what} did not come up within {seconds} s{': ' + tail if tail else ''}")

    def start(self):
        if os.environ.get("BSOLID_NO_SLURM"):
            raise Unavailable("BSOLID_NO_SLURM is set")
        self._need("munged", "munge", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "srun")
        if os.geteuid() != 0:
            raise Unavailable("not root: slurmd must start jobs as their user")
        shutil.rmtree(self.dir, ignore_errors=True)
        d = self.dir
        for sub in ("munge", "state", "spool", "log", "bin"):
            os.makedirs(os.path.join(d, sub))
        os.chmod(d, 0o755)
        os.chmod(os.path.join(d, "munge"), 0o755)
        key = os.path.join(d, "munge", "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        sock = os.path.join(d, "munge", "munge.socket")
        munge_pid = os.path.join(d, "munge", "munged.pid")
        r = subprocess.run([shutil.which("munged", path="/usr/sbin:/sbin:" + os.environ.get("PATH", "")), "--force",
                            f"--key-file={key}", f"--socket={sock}", f"--pid-file={munge_pid}",
                            f"--log-file={os.path.join(d, 'log', 'munged.log')}",
                            f"--seed-file={os.path.join(d, 'munge', 'munged.seed')}"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise Unavailable(f"munged did not start: {r.stderr.strip()}")
        self.pid_files.append(munge_pid)
        self._wait("munged", lambda: subprocess.run(["munge", "-n", f"--socket={sock}"],
                                                     capture_output=True).returncode == 0)
        host = socket.gethostname().split(".")[0]
        with open(self.conf, "w") as f:
            f.write(f"""# A one-node test cluster (tests/workflow/slurm_cluster.py)
ClusterName=bsolidtest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={sock}
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
# squeue reports finished jobs for 10 minutes (the executor's status command without sacct).
MinJobAge=600
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
NodeName={host} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={self.memory_mb} State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
""")
        env = dict(os.environ, SLURM_CONF=self.conf)
        # The jobstep executor drops SLURM_* from its srun's environment, and this cluster's
        # slurm.conf is not in /etc/slurm: an srun on PATH that names it.
        srun = os.path.join(d, "bin", "srun")
        with open(srun, "w") as f:
            f.write(f"#!/bin/sh\nSLURM_CONF={self.conf} exec {shutil.which('srun')} \"$@\"\n")
        os.chmod(srun, 0o755)
        env["PATH"] = os.path.join(d, "bin") + os.pathsep + env.get("PATH", "")
        for daemon, pid in (("slurmctld", "slurmctld.pid"), ("slurmd", "slurmd.pid")):
            exe = shutil.which(daemon, path="/usr/sbin:/sbin:" + os.environ.get("PATH", ""))
            r = subprocess.run([exe, "-f", self.conf], env=env, capture_output=True, text=True)
            if r.returncode != 0:
                raise Unavailable(f"{daemon} did not start: {r.stderr.strip()}")
            self.pid_files.append(os.path.join(d, pid))
            self._wait(f"{daemon}'s pid file", lambda: os.path.exists(os.path.join(d, pid)),
                       log=os.path.join(d, "log", daemon + ".log"))

        def idle():
            r = subprocess.run(["sinfo", "-h", "-o", "%t"], env=env, capture_output=True, text=True)
            return r.returncode == 0 and r.stdout.strip() in ("idle", "mix", "alloc")

        self._wait("the node (sinfo idle)", idle, log=os.path.join(d, "log", "slurmd.log"))
        self.env = env
        return env

    def stop(self):
        """Ends the daemons this cluster started, by their pid files, last started first."""
        for pid_file in reversed(self.pid_files):
            try:
                with open(pid_file) as f:
                    pid = int(f.read().strip())
                os.kill(pid, signal.SIGTERM)
                for _ in range(40):
                    os.kill(pid, 0)  # raises once it has gone
                    time.sleep(0.25)
                os.kill(pid, signal.SIGKILL)
            except (OSError, ValueError):
                pass
        self.pid_files = []
