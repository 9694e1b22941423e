# A one-node Slurm cluster on localhost for the Slurm tests, sourced by tests/integration/slurm_test.sh
# (describe arrays) and tests/integration/slurm_sweep_test.sh (cylhon sweep): munged + slurmctld +
# slurmd with everything in a private temp folder $T (key, sockets, state, spool, logs, ports chosen
# free), SLURM_CONF exported, the daemons stopped on exit whatever happens. Skips (exit 77, the reason
# on stdout) when they cannot start here: not installed, not root, ...
# Defines skip, fail, say, logs, wait_jobs JOB[,JOB...], job_state JOB; JOBS+=(id) scancels on exit.
# The sourcing script sets TEST_NAME and TIMEOUT_S first.
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
say() { echo "[$TEST_NAME] $*"; }

for tool in munged slurmctld slurmd sbatch squeue scontrol scancel; do
  command -v "$tool" >/dev/null ||
    skip "'$tool' is not installed (Debian: apt-get install slurm-wlm munge; scripts/install_deps.sh)"
done
[[ $(id -u) == 0 ]] || skip "slurmd must run as root to start jobs (this test runs as $(id -un))"

T=$(mktemp -d /tmp/cylhon_slurm.XXXXXX) || fail "mktemp failed"
PIDS=()
JOBS=()
cleanup() {
  set +e
  if [[ ${#JOBS[@]} -gt 0 ]]; then scancel "${JOBS[@]}" 2>/dev/null; sleep 1; fi
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

logs() {  # the daemons' logs, for a skip or failure message
  for log in "$T"/munged.log "$T"/slurmctld.log "$T"/slurmd.log "$T"/logs/*; do
    [[ -f $log ]] && { echo "--- $log"; tail -n 15 "$log"; }
  done
}

free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
CTLD_PORT=$(free_port) && D_PORT=$(free_port) || skip "cannot find free TCP ports (python3 missing?)"
[[ $CTLD_PORT != "$D_PORT" ]] || D_PORT=$((CTLD_PORT + 1))
CPUS=$(nproc)
MEMORY_MB=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
mkdir -p "$T/state" "$T/spool" "$T/logs" && chmod 711 "$T"

# munge: a private key and socket (the system munged, if any, is left alone).
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 status=none && chmod 400 "$T/munge.key"
munged -F -f --key-file="$T/munge.key" --socket="$T/munge.socket" --pid-file="$T/munged.pid" \
  --seed-file="$T/munged.seed" --log-file="$T/munged.log" >"$T/logs/munged.stdout" 2>&1 &
PIDS+=($!)

cat >"$T/slurm.conf" <<EOF
ClusterName=cylhontest
SlurmctldHost=localhost
SlurmctldPort=$CTLD_PORT
SlurmdPort=$D_PORT
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=600
NodeName=localhost CPUs=$CPUS RealMemory=$MEMORY_MB State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=10 State=UP
EOF
export SLURM_CONF=$T/slurm.conf

for _ in $(seq 50); do [[ -S $T/munge.socket ]] && break; sleep 0.1; done
[[ -S $T/munge.socket ]] || { logs; skip "munged did not start"; }
slurmctld -D -c -f "$SLURM_CONF" >"$T/logs/slurmctld.stdout" 2>&1 &
PIDS+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" >"$T/logs/slurmd.stdout" 2>&1 &
PIDS+=($!)

# Wait for the node to come up idle.
state=""
for _ in $(seq 60); do
  state=$(scontrol show node localhost 2>/dev/null | sed -n 's/.*State=\([A-Z+_]*\).*/\1/p' | head -n 1)
  [[ $state == IDLE* ]] && break
  for pid in "${PIDS[@]}"; do kill -0 "$pid" 2>/dev/null || { logs; skip "a Slurm daemon exited at start (pid $pid)"; }; done
  sleep 0.5
done
[[ $state == IDLE* ]] || { logs; skip "the Slurm node did not become idle in 30 s (state '$state')"; }
say "slurmctld (port $CTLD_PORT) + slurmd (port $D_PORT) up, node localhost $state, $CPUS CPUs"

wait_jobs() {  # JOB[,JOB...]: until none is queued or running
  local deadline=$((SECONDS + TIMEOUT_S))
  while [[ -n $(squeue -h -j "$1" -o %i 2>/dev/null) ]]; do
    ((SECONDS < deadline)) || { squeue; logs; fail "jobs $1 still queued/running after $TIMEOUT_S s"; }
    sleep 0.5
  done
}
job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '; }
