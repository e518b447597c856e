"""A throw-away single-node Slurm cluster on this machine, for the Slurm profile test.

Every daemon (munged, mariadbd, slurmdbd, slurmctld, slurmd) runs in the foreground as a child
of this process, with its configuration, state, sockets, pid and log files under one temporary
folder and on free loopback ports. Nothing under /etc, /run or /var is read or written, so a
system Slurm (or munge, or MariaDB) on the same machine is left alone, and no init system is
needed (this sandbox has no systemd; apt's policy-rc.d does not start the packages' services).

Accounting runs through slurmdbd on a private MariaDB because snakemake-executor-plugin-slurm
asks `sacct` for job states and the test checks the jobs with `sacct` too: Slurm 22.05 with
`accounting_storage/none` answers sacct with "Slurm accounting storage is disabled".

Used as a context manager:

    with LocalSlurm(Path(tmp)) as cluster:
        subprocess.run(["sinfo"], env=cluster.env)

or by hand, to try the profile: `python tests/slurm_cluster.py /tmp/slurm` prints the
environment to export and keeps the cluster up until Ctrl-C.
"""
from __future__ import annotations

import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

# Binaries of Debian's packages slurmctld, slurmd, slurm-client, slurmdbd, munge, mariadb-server.
DAEMONS = ("munged", "mariadbd", "mariadb-install-db", "slurmdbd", "slurmctld", "slurmd")
CLIENTS = ("munge", "unmunge", "mariadb", "sacctmgr", "sbatch", "sinfo", "squeue", "sacct", "scancel", "srun")

CLUSTER = "pentest"
PARTITION = "debug"
ACCOUNT = "penetration"
NODE = "node1"


def missing_binaries() -> list[str]:
    """Names of the binaries this cluster needs that are not installed (daemons live in sbin)."""
    path = os.pathsep.join([os.environ.get("PATH", ""), "/usr/sbin", "/sbin"])
    return [name for name in DAEMONS + CLIENTS if shutil.which(name, path=path) is None]


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


class ClusterError(RuntimeError):
    """A daemon did not come up; the message carries the tail of its log."""


class LocalSlurm:
    def __init__(self, root: Path, cpus: int | None = None):
        self.root = Path(root).resolve()
        self.cpus = cpus or os.cpu_count() or 1
        self.processes: dict[str, subprocess.Popen] = {}
        self.etc = self.root / "etc"
        self.log_dir = self.root / "log"
        self.conf = self.etc / "slurm.conf"
        self.munge_socket = self.root / "munge" / "munge.socket"
        self.db_socket = self.root / "mysql" / "mysqld.sock"
        self.ports = {name: _free_port() for name in ("mysql", "slurmdbd", "slurmctld", "slurmd")}
        self.bin = self.root / "bin"
        path = os.pathsep.join([str(self.bin), os.environ.get("PATH", ""), "/usr/sbin", "/sbin"])
        # Every Slurm command (and the jobs, which inherit it) finds this cluster through SLURM_CONF.
        self.env = os.environ | {"SLURM_CONF": str(self.conf), "PATH": path}
        for name in list(self.env):
            if name.startswith(("SLURM_", "SBATCH_", "SRUN_", "SQUEUE_", "SACCT_")) and name != "SLURM_CONF":
                del self.env[name]

    # --- running things ---------------------------------------------------------------------

    def run(self, *args: str, check: bool = True, timeout: float = 60) -> subprocess.CompletedProcess:
        result = subprocess.run(list(args), env=self.env, capture_output=True, text=True, timeout=timeout)
        if check and result.returncode != 0:
            raise ClusterError(f"{' '.join(args)} failed ({result.returncode}): {result.stderr.strip()}"
                               f"\n{self.log_tails()}")
        return result

    def _start(self, name: str, args: list[str]) -> None:
        log = open(self.log_dir / f"{name}.out", "w")
        # Own session: a Ctrl-C on the test does not reach the daemons before stop() does.
        self.processes[name] = subprocess.Popen(args, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                                stdin=subprocess.DEVNULL, start_new_session=True)

    def _wait_for(self, what: str, ready, timeout: float = 60) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for name, process in self.processes.items():
                if process.poll() is not None:
                    raise ClusterError(f"{name} exited with {process.returncode} while waiting for {what}\n"
                                       f"{self.log_tails()}")
            try:
                if ready():
                    return
            except (OSError, subprocess.SubprocessError):
                pass
            time.sleep(0.3)
        raise ClusterError(f"timed out waiting for {what}\n{self.log_tails()}")

    def log_tails(self, lines: int = 15) -> str:
        parts = []
        for log in sorted(self.log_dir.glob("*")) if self.log_dir.exists() else []:
            text = log.read_text(errors="replace").strip().splitlines()[-lines:]
            if text:
                parts.append(f"--- {log.name}\n" + "\n".join(text))
        return "\n".join(parts)

    # --- the daemons, in start order ----------------------------------------------------------

    def _munge(self) -> None:
        home = self.munge_socket.parent
        home.mkdir(mode=0o700)
        key = home / "munge.key"
        key.write_bytes(secrets.token_bytes(1024))
        key.chmod(0o400)
        # --force: munged refuses to run as root, or with sockets under /tmp, without it.
        self._start("munged", ["munged", "--foreground", "--force", f"--socket={self.munge_socket}",
                               f"--key-file={key}", f"--log-file={self.log_dir / 'munged.log'}",
                               f"--pid-file={home / 'munged.pid'}", f"--seed-file={home / 'munged.seed'}"])

        def credential_round_trip():
            cred = subprocess.run(["munge", "-n", "-S", str(self.munge_socket)], capture_output=True, check=True)
            return subprocess.run(["unmunge", "-S", str(self.munge_socket)], input=cred.stdout,
                                  capture_output=True).returncode == 0
        self._wait_for("munge", credential_round_trip)

    def _mariadb(self) -> str:
        data = self.root / "mysql" / "data"
        data.parent.mkdir()
        self.run("mariadb-install-db", "--no-defaults", f"--datadir={data}", "--user=root",
                 "--auth-root-authentication-method=socket", "--skip-test-db", "--skip-name-resolve",
                 timeout=180)
        # Small buffers: this database holds a few dozen job records.
        self._start("mariadbd", ["mariadbd", "--no-defaults", f"--datadir={data}", "--user=root",
                                 f"--socket={self.db_socket}", f"--port={self.ports['mysql']}",
                                 "--bind-address=127.0.0.1", f"--pid-file={self.root / 'mysql' / 'mysqld.pid'}",
                                 f"--log-error={self.log_dir / 'mariadbd.log'}", "--skip-log-bin",
                                 "--innodb-buffer-pool-size=16M", "--key-buffer-size=1M",
                                 "--performance-schema=OFF", "--skip-name-resolve"])
        self._wait_for("mariadb", lambda: self.db_socket.exists() and self.run(
            "mariadb", "--no-defaults", f"--socket={self.db_socket}", "-e", "select 1", check=False).returncode == 0)
        password = secrets.token_hex(12)
        sql = (f"CREATE USER 'slurm'@'127.0.0.1' IDENTIFIED BY '{password}'; "
               "GRANT ALL ON slurm_acct_db.* TO 'slurm'@'127.0.0.1'; FLUSH PRIVILEGES;")
        self.run("mariadb", "--no-defaults", f"--socket={self.db_socket}", "-e", sql)
        return password

    def _write_configs(self, db_password: str) -> None:
        state = self.root / "state"
        spool = self.root / "spool"
        state.mkdir()
        spool.mkdir()
        auth = f"AuthType=auth/munge\nAuthInfo=socket={self.munge_socket}\n"
        # slurmdbd reads slurmdbd.conf from the folder of SLURM_CONF; it must be mode 600.
        dbd = self.etc / "slurmdbd.conf"
        dbd.write_text(
            auth
            + f"DbdHost=localhost\nDbdAddr=127.0.0.1\nDbdPort={self.ports['slurmdbd']}\nSlurmUser=root\n"
            f"PidFile={self.root / 'slurmdbd.pid'}\nLogFile={self.log_dir / 'slurmdbd.log'}\nDebugLevel=info\n"
            f"StorageType=accounting_storage/mysql\nStorageHost=127.0.0.1\nStoragePort={self.ports['mysql']}\n"
            f"StorageUser=slurm\nStoragePass={db_password}\nStorageLoc=slurm_acct_db\n")
        dbd.chmod(0o600)
        memory_mb = int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**20 * 0.9)
        host = socket.gethostname().split(".")[0]
        self.conf.write_text(
            auth
            + f"ClusterName={CLUSTER}\nSlurmctldHost={host}(127.0.0.1)\n"
            f"SlurmUser=root\nSlurmdUser=root\n"
            f"SlurmctldPort={self.ports['slurmctld']}\nSlurmdPort={self.ports['slurmd']}\n"
            f"StateSaveLocation={state}\nSlurmdSpoolDir={spool}\n"
            f"SlurmctldPidFile={self.root / 'slurmctld.pid'}\nSlurmdPidFile={self.root / 'slurmd.pid'}\n"
            f"SlurmctldLogFile={self.log_dir / 'slurmctld.log'}\nSlurmdLogFile={self.log_dir / 'slurmd.log'}\n"
            # No cgroups in this sandbox: track job processes through /proc, no task binding.
            "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n"
            "MpiDefault=none\nSwitchType=switch/none\nReturnToService=2\n"
            "SchedulerType=sched/backfill\nSelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
            f"AccountingStorageType=accounting_storage/slurmdbd\nAccountingStorageHost=127.0.0.1\n"
            f"AccountingStoragePort={self.ports['slurmdbd']}\nAccountingStoreFlags=job_comment\n"
            # For accounting connections Slurm takes the munge socket from here, not AuthInfo.
            f"AccountingStoragePass={self.munge_socket}\n"
            "JobCompType=jobcomp/none\n"
            # Short polling so that finished jobs are reported within a second or two.
            "SchedulerParameters=batch_sched_delay=0,sched_min_interval=100000\nMessageTimeout=30\n"
            f"NodeName={NODE} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={memory_mb} State=UNKNOWN\n"
            f"PartitionName={PARTITION} Nodes={NODE} Default=YES MaxTime=INFINITE State=UP\n")

    def _srun_shim(self) -> None:
        """srun that finds this cluster's slurm.conf even without SLURM_CONF.

        In each job, snakemake-executor-plugin-slurm-jobstep runs the rule through a nested
        `srun` and first drops every SLURM_* variable except the job's identity, SLURM_CONF
        included. Real clusters keep slurm.conf in /etc/slurm or run configless, where srun finds
        it anyway; this one keeps it in a temporary folder, so srun gets the path back here.
        (Configless does not serve: slurmd would need the munge socket before it has the config.)
        """
        srun = shutil.which("srun", path=os.environ.get("PATH", "") + os.pathsep + "/usr/bin")
        self.bin.mkdir()
        shim = self.bin / "srun"
        shim.write_text(f'#!/bin/sh\nSLURM_CONF="${{SLURM_CONF:-{self.conf}}}" exec {srun} "$@"\n')
        shim.chmod(0o755)

    def start(self) -> "LocalSlurm":
        if os.geteuid() != 0:
            # slurmd starts every job as its user; here all daemons and jobs run as root.
            raise ClusterError("the local Slurm cluster needs root (CI and `make test` run as root here)")
        self.root.mkdir(parents=True, exist_ok=True)
        self.root.chmod(0o700)
        self.etc.mkdir()
        self.log_dir.mkdir()
        self._srun_shim()
        try:
            self._munge()
            password = self._mariadb()
            self._write_configs(password)
            self._start("slurmdbd", ["slurmdbd", "-D"])
            self._wait_for("slurmdbd", lambda: self.run("sacctmgr", "-n", "list", "cluster",
                                                        check=False).returncode == 0)
            # The cluster must be known to slurmdbd before slurmctld registers with it.
            self.run("sacctmgr", "-i", "add", "cluster", CLUSTER)
            self.run("sacctmgr", "-i", "add", "account", ACCOUNT, f"Cluster={CLUSTER}")
            self.run("sacctmgr", "-i", "add", "user", "root", f"Account={ACCOUNT}", f"Cluster={CLUSTER}")
            self._start("slurmctld", ["slurmctld", "-D", "-i"])
            self._wait_for("slurmctld", lambda: self.run("sinfo", "-h", check=False).returncode == 0)
            self._start("slurmd", ["slurmd", "-D", "-N", NODE])
            self._wait_for("node idle", lambda: self.run("sinfo", "-h", "-n", NODE, "-o", "%T",
                                                         check=False).stdout.strip() == "idle")
        except BaseException:
            self.stop()
            raise
        return self

    def stop(self) -> None:
        """Cancel every job, then stop the daemons in reverse order (SIGTERM, then SIGKILL)."""
        if "slurmctld" in self.processes and self.processes["slurmctld"].poll() is None:
            self.run("scancel", "--full", "-u", "root", check=False)
        for name in reversed(list(self.processes)):
            process = self.processes[name]
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
                try:
                    process.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    os.killpg(process.pid, signal.SIGKILL)
                    process.wait()
        self.processes.clear()

    def __enter__(self) -> "LocalSlurm":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()


if __name__ == "__main__":
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/slurm-local")
    if root.exists():
        sys.exit(f"{root} exists; give a new folder")
    # Ctrl-C or kill: either way the daemons are stopped on the way out.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    with LocalSlurm(root) as cluster:
        print(f"export SLURM_CONF={cluster.conf} PATH={cluster.bin}:$PATH:/usr/sbin\n"
              f"partition {PARTITION}, account {ACCOUNT}; Ctrl-C stops the cluster", flush=True)
        try:
            signal.pause()
        except KeyboardInterrupt:
            pass
