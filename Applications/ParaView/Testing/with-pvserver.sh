#!/bin/sh
# Runs a ParaView client against a pvserver on N MPI ranks on this machine, as the GUI connected to a
# cluster: starts `mpiexec -n N pvserver` on a free port, waits until it accepts connections, runs
# CLIENT ARGS... --server localhost:PORT, then waits for the server to end (it ends when its client leaves).
#   with-pvserver.sh N CLIENT ARGS...
ranks=$1
shift
log=$(mktemp)
trap 'rm -f "$log"' EXIT
port=$((20000 + $$ % 20000))
mpiexec -n "$ranks" pvserver --server-port="$port" >"$log" 2>&1 &
server=$!
ready=no
for _ in $(seq 1 150); do
  if grep -q "Accepting connection" "$log"; then ready=yes; break; fi
  kill -0 "$server" 2>/dev/null || break
  sleep 0.2
done
if [ "$ready" != yes ]; then
  echo "with-pvserver.sh: pvserver on $ranks ranks did not start on port $port:"
  cat "$log"
  kill "$server" 2>/dev/null
  exit 1
fi
"$@" --server "localhost:$port"
rc=$?
for _ in $(seq 1 50); do kill -0 "$server" 2>/dev/null || break; sleep 0.2; done
kill "$server" 2>/dev/null
wait "$server" 2>/dev/null
sed 's/^/pvserver: /' "$log"
exit "$rc"
