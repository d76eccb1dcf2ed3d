#!/usr/bin/env bash
# slurm-localhost.sh -- a real one-node Slurm cluster on this machine, for lptfoam's sweep tests
# (Debian 12: slurmctld, slurmd, slurm-client and munge from apt; no systemd needed).
#
#   scripts/slurm-localhost.sh start    install what is missing, write slurm.conf, start munged,
#                                       slurmctld and slurmd, wait for the node, srun smoke test
#   scripts/slurm-localhost.sh stop     cancel our jobs, end the daemons we started (by PID)
#   scripts/slurm-localhost.sh status   daemons, node state; exit 0 only if the node takes jobs
#
# Idempotent: `start` on a cluster that already answers (ours or anyone's) only checks it.
# No accounting (no slurmdbd): job state comes from squeue/scontrol (MinJobAge keeps finished
# jobs listed for an hour). No cgroups: proctrack/linuxproc + task/none (cgroup plugins break
# job steps in containers and micro-VMs without systemd).
#
# Environment (optional):
#   LPTFOAM_SLURM_CPUS=N       CPUs the node offers (default: what `slurmd -C` detects)
#   LPTFOAM_SLURM_TIMEOUT=S    seconds to wait for each daemon / the node (default 60)
#   LPTFOAM_SLURM_NO_INSTALL=1 never call apt-get (fail if a package is missing)
#
# Files: /etc/slurm/slurm.conf (written with a marker line; a foreign one is backed up first),
#        /run/lptfoam-slurm/*.pid, /var/spool/lptfoam-slurm/, /var/log/lptfoam-slurm/*.log
set -uo pipefail
trap '' PIPE

CONF=/etc/slurm/slurm.conf
MARK="# lptfoam slurm-localhost.sh"
RUN=/run/lptfoam-slurm
SPOOL=/var/spool/lptfoam-slurm
LOGS=/var/log/lptfoam-slurm
MUNGE_DIR=/run/munge
MUNGE_PIDFILE=$MUNGE_DIR/munged.pid
TIMEOUT=${LPTFOAM_SLURM_TIMEOUT:-60}

say() { printf 'slurm-localhost: %s\n' "$*" >&2 || true; }
tail_logs() {
    local f
    for f in "$LOGS/slurmctld.log" "$LOGS/slurmd.log" "$LOGS/daemons.err" /var/log/munge/munged.log; do
        if [ -s "$f" ]; then printf -- '--- tail %s ---\n' "$f" >&2; tail -n 20 "$f" >&2; fi
    done
}
die() { say "ERROR: $*"; tail_logs; exit 1; }

# is_ours PIDFILE NAME: the pid in PIDFILE is a live (non-zombie) process called NAME
is_ours() {
    local pid state
    [ -r "$1" ] || return 1
    pid=$({ tr -dc '0-9' <"$1"; } 2>/dev/null) || return 1
    [ -n "$pid" ] && [ -r "/proc/$pid/stat" ] || return 1
    state=$(cut -d' ' -f3 "/proc/$pid/stat" 2>/dev/null)
    [ "$state" != Z ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$2" ]
}

# end PIDFILE NAME: SIGTERM, up to 20 s, then SIGKILL -- only that PID, never by name
end() {
    local pf=$1 name=$2 pid n
    if ! is_ours "$pf" "$name"; then rm -f "$pf"; return 0; fi
    pid=$({ tr -dc '0-9' <"$pf"; } 2>/dev/null)
    say "stopping $name (pid $pid)"
    kill -TERM "$pid" 2>/dev/null
    for n in $(seq 100); do is_ours "$pf" "$name" || break; sleep 0.2; done
    if is_ours "$pf" "$name"; then say "$name ignored SIGTERM: SIGKILL"; kill -KILL "$pid"; fi
    rm -f "$pf"
}

ctld_up() { scontrol ping 2>/dev/null | grep -q 'is UP'; }
node_state() { sinfo -h -n localhost -o %T 2>/dev/null | head -n 1; }
node_ok() { case "$(node_state)" in idle|mixed|allocated|completing) return 0 ;; esac; return 1; }

install_missing() {
    local want=() cmd pkg
    for cmd in slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client munged:munge; do
        command -v "${cmd%%:*}" >/dev/null 2>&1 || want+=("${cmd#*:}")
    done
    [ ${#want[@]} -eq 0 ] && return 0
    [ "${LPTFOAM_SLURM_NO_INSTALL:-0}" = 1 ] && die "missing packages: ${want[*]}"
    say "apt-get install ${want[*]}"
    # No init system: the postinst scripts must not try to start daemons without a config.
    local policy=""
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d; chmod 755 /usr/sbin/policy-rc.d
        policy=/usr/sbin/policy-rc.d
    fi
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y --no-install-recommends "${want[@]}" >"$LOGS/apt.log" 2>&1 \
        || { apt-get update >>"$LOGS/apt.log" 2>&1
             apt-get install -y --no-install-recommends "${want[@]}" >>"$LOGS/apt.log" 2>&1; }
    local rc=$?
    [ -n "$policy" ] && rm -f "$policy"
    [ $rc = 0 ] || { tail -n 20 "$LOGS/apt.log" >&2; die "apt-get install failed ($LOGS/apt.log)"; }
}

write_conf() {   # CHANGED=1 when the file was rewritten
    CHANGED=0
    local hw val node text
    hw=$(slurmd -C 2>/dev/null | head -n 1)
    [ -n "$hw" ] || die "slurmd -C printed nothing"
    val() { grep -o "\b$1=[0-9]*" <<<"$hw" | cut -d= -f2; }
    local mem; mem=$(( $(val RealMemory) * 9 / 10 ))   # below the detected size: never 'Low RealMemory'
    if [ -n "${LPTFOAM_SLURM_CPUS:-}" ]; then
        node="CPUs=$LPTFOAM_SLURM_CPUS"
    else
        node="CPUs=$(val CPUs) Sockets=$(val SocketsPerBoard) CoresPerSocket=$(val CoresPerSocket) ThreadsPerCore=$(val ThreadsPerCore)"
    fi
    text="$MARK (rewritten on every start)
ClusterName=lptfoam
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$LOGS/jobcomp.log
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=3600
KillWait=5
MailProg=/bin/true
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
StateSaveLocation=$SPOOL/ctld
SlurmdSpoolDir=$SPOOL/d
SlurmctldLogFile=$LOGS/slurmctld.log
SlurmdLogFile=$LOGS/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 $node RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP"
    mkdir -p /etc/slurm
    [ -f "$CONF" ] && [ "$(cat "$CONF")" = "$text" ] && return 0
    if [ -f "$CONF" ] && ! grep -q "^$MARK" "$CONF"; then
        cp -p "$CONF" "$CONF.bak.$(date +%Y%m%d%H%M%S)"; say "backed up the existing $CONF"
    fi
    printf '%s\n' "$text" >"$CONF.new" && mv "$CONF.new" "$CONF"
    CHANGED=1
}

start_munge() {
    install -d -o munge -g munge -m 0755 "$MUNGE_DIR"
    install -d -o munge -g munge -m 0700 /etc/munge /var/log/munge
    install -d -o munge -g munge -m 0711 /var/lib/munge
    if [ ! -s /etc/munge/munge.key ]; then
        runuser -u munge -- mungekey --create --keyfile=/etc/munge/munge.key 2>>"$LOGS/daemons.err" \
            || die "mungekey --create failed"
    fi
    if ! is_ours "$MUNGE_PIDFILE" munged; then
        rm -f "$MUNGE_PIDFILE"
        say "starting munged"
        runuser -u munge -- /usr/sbin/munged --pid-file="$MUNGE_PIDFILE" \
            --log-file=/var/log/munge/munged.log 2>>"$LOGS/daemons.err" || die "munged failed to start"
        local n; for n in $(seq 50); do is_ours "$MUNGE_PIDFILE" munged && break; sleep 0.1; done
        is_ours "$MUNGE_PIDFILE" munged || die "munged is not running"
        cp "$MUNGE_PIDFILE" "$RUN/munged.pid"   # marks munged as started by this script
    fi
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 || die "munge credential round trip failed"
}

start_daemons() {
    local n t0
    if [ "$CHANGED" = 1 ]; then end "$RUN/slurmd.pid" slurmd; end "$RUN/slurmctld.pid" slurmctld; fi
    if ! is_ours "$RUN/slurmctld.pid" slurmctld; then
        say "starting slurmctld"
        (cd / && /usr/sbin/slurmctld) 2>>"$LOGS/daemons.err" || die "slurmctld failed to start"
        for n in $(seq $((TIMEOUT * 5))); do ctld_up && break; sleep 0.2; done
        ctld_up || die "slurmctld does not answer after ${TIMEOUT}s"
    fi
    if ! is_ours "$RUN/slurmd.pid" slurmd; then
        say "starting slurmd"
        t0=$(date +%s)
        (cd / && /usr/sbin/slurmd -N localhost) 2>>"$LOGS/daemons.err" || die "slurmd failed to start"
        # wait for this slurmd's registration, not a node state the controller remembers
        for n in $(seq $((TIMEOUT * 5))); do
            local st; st=$(scontrol show node localhost 2>/dev/null | grep -o 'SlurmdStartTime=[^ ]*' | cut -d= -f2)
            if [ -n "$st" ] && [ "$st" != None ] && [ "$(date -d "$st" +%s 2>/dev/null || echo 0)" -ge $((t0 - 1)) ] \
                && node_ok; then break; fi
            case "$(node_state)" in down*|drain*|inval*) scontrol update nodename=localhost state=resume 2>/dev/null ;; esac
            sleep 0.2
        done
    fi
    node_ok || die "node localhost is '$(node_state)' ($(sinfo -h -n localhost -o %E 2>/dev/null))"
}

smoke() {
    local out
    out=$(cd /tmp && timeout 60 srun -N1 -n1 -t 1 -J lptfoam-smoke /bin/echo ok 2>&1)
    [ "$out" = ok ] || die "srun smoke test failed: $out"
}

do_start() {
    [ "$(id -u)" = 0 ] || die "start needs root"
    mkdir -p "$RUN" "$SPOOL/ctld" "$SPOOL/d" "$LOGS"
    if command -v scontrol >/dev/null 2>&1 && ctld_up && node_ok; then
        say "a Slurm cluster already answers (node $(node_state)); nothing to do"
        return 0
    fi
    install_missing
    write_conf
    start_munge
    start_daemons
    smoke
    say "ready: $(sinfo -h -o '%P %a %D %T %N' | head -n 1)"
}

do_stop() {
    [ "$(id -u)" = 0 ] || die "stop needs root"
    if is_ours "$RUN/slurmctld.pid" slurmctld; then
        local ids n
        ids=$(squeue -h -o %A -t PD,R,CG,S,CF 2>/dev/null | sort -u | tr '\n' ' ')
        if [ -n "${ids// /}" ]; then
            say "cancelling jobs $ids"
            # shellcheck disable=SC2086
            scancel $ids 2>/dev/null
            for n in $(seq 150); do [ -z "$(squeue -h -t PD,R,CG 2>/dev/null)" ] && break; sleep 0.2; done
        fi
    fi
    end "$RUN/slurmd.pid" slurmd
    end "$RUN/slurmctld.pid" slurmctld
    if [ -f "$RUN/munged.pid" ]; then   # only the munged this script started
        if [ "$(cat "$RUN/munged.pid")" = "$(cat "$MUNGE_PIDFILE" 2>/dev/null)" ]; then
            end "$MUNGE_PIDFILE" munged
        fi
        rm -f "$RUN/munged.pid"
    fi
    say "stopped"
}

do_status() {
    local f
    for f in slurmctld slurmd; do
        if is_ours "$RUN/$f.pid" "$f"; then echo "$f: pid $(cat "$RUN/$f.pid")"; else echo "$f: not started by this script"; fi
    done
    if is_ours "$MUNGE_PIDFILE" munged; then echo "munged: pid $(cat "$MUNGE_PIDFILE")"; else echo "munged: not running"; fi
    if command -v scontrol >/dev/null 2>&1 && ctld_up; then
        echo "node localhost: $(node_state)"; node_ok
    else
        echo "controller: not answering"; return 1
    fi
}

case "${1:-start}" in
    start) do_start ;;
    stop) do_stop ;;
    status) do_status ;;
    *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
