#!/usr/bin/env bash
# `mpirun -n 2 granfd simulate` (dynamic and static schedules) writes the files a serial run writes
# (particles, observables, run parameters: h5diff finds no difference), and rank 0 prints every
# realization's summary, in realization order, with what each rank ran; `mpirun -n 2 granfd analyze` (and -n 3: shares of
# 1 and 2 files) prints the serial analysis's table and JSON (the same numbers to the last digit:
# every rank's products reduced on rank 0 in file order), and `mpirun -n 2 granfd measure` the serial
# measure's measure.json.
# usage: simulate_over_ranks.sh GRANFD MPIEXEC WORKDIR
set -eu
granfd="${1:?granfd}"; mpiexec="${2:?mpiexec}"; work="${3:?work dir}"
rm -rf "$work" && mkdir -p "$work/serial"
cat > "$work/scene.toml" <<'SCENE'
method = "dsmc-cells"
seed = 3
realizations = 5
measurements = ["temperature", "msd", "mobility"]
[box]
number_density = 0.1
[[species]]
name = "A"
count = 100
mass = 1.0
[[species]]
name = "B"
count = 100
mass = 3.0
[restitution]
all = 0.8
[thermostat]
kind = "white-noise"
xi0_squared = 0.01
[perturbation.drag]
amplitude = 0.02
tagged = 20
segment = 10.0
[time]
dt = 0.05
equilibration = 5
production = 30
SCENE
root=(); [ "$(id -u)" = 0 ] && root=(--allow-run-as-root)
"$granfd" simulate "$work/scene.toml" -o "$work/serial/run.h5" --quiet > "$work/serial.txt"
status=0
for schedule in dynamic static; do
  mkdir -p "$work/mpi-$schedule"
  "$mpiexec" -n 2 --oversubscribe "${root[@]}" "$granfd" simulate "$work/scene.toml" -o "$work/mpi-$schedule/run.h5" \
    --schedule $schedule --quiet > "$work/mpi-$schedule.txt"
  for r in 0 1 2 3 4; do
    for group in /particles /observables /parameters/granfd/physics /parameters/granfd/perturbation; do
      if ! h5diff -q "$work/serial/run.r000$r.h5" "$work/mpi-$schedule/run.r000$r.h5" "$group"; then
        echo "$schedule: realization $r: $group differs between the serial and the MPI run" >&2
        status=1
      fi
    done
  done
  order=$(grep -o '^realization [0-9]*' "$work/mpi-$schedule.txt" | awk '{print $2}' | tr '\n' ' ')
  if [ "$order" != "0 1 2 3 4 " ]; then
    echo "$schedule: rank 0 printed the realizations as '$order', not 0 1 2 3 4 in order" >&2
    status=1
  fi
  ranks=$(grep '^2 MPI ranks:' "$work/mpi-$schedule.txt" | sed -E 's/.*rank 0 ran ([0-9]+) .*rank 1 ran ([0-9]+) .*/\1 \2/')
  expected=$([ $schedule = static ] && echo "3 2" || echo "$ranks")
  if [ -z "$ranks" ] || [ $(( ${ranks% *} + ${ranks#* } )) -ne 5 ] || [ "$ranks" != "$expected" ]; then
    echo "$schedule: the per-rank line says '$ranks' (static: 3 2; dynamic: 5 in all):" >&2
    tail -1 "$work/mpi-$schedule.txt" >&2
    status=1
  fi
done
"$granfd" analyze "$work/serial/run.r000*.h5" --overwrite --json "$work/serial.json" > "$work/serial-table.txt" 2>/dev/null
for ranks in 2 3; do
  "$mpiexec" -n $ranks --oversubscribe "${root[@]}" "$granfd" analyze "$work/serial/run.r000*.h5" --overwrite \
    --json "$work/mpi-$ranks.json" > "$work/mpi-table-$ranks.txt" 2>/dev/null
  if ! diff -q "$work/serial-table.txt" "$work/mpi-table-$ranks.txt" > /dev/null; then
    echo "mpirun -n $ranks analyze printed another table than the serial analysis" >&2
    status=1
  fi
  if ! diff <(grep -v granfd_version "$work/serial.json") <(grep -v granfd_version "$work/mpi-$ranks.json") > /dev/null; then
    echo "mpirun -n $ranks analyze wrote another JSON than the serial analysis" >&2
    status=1
  fi
done
# measure: 2 realizations at a time in both (--jobs 2 serially, one per rank over 2 ranks), so the
# same rounds run the same realizations, and the same numbers come out.
"$granfd" measure "$work/scene.toml" --target temperature=0.05 -o "$work/measure" --jobs 2 --quiet > /dev/null
cp "$work/measure/measure.json" "$work/measure-serial.json"
"$mpiexec" -n 2 --oversubscribe "${root[@]}" "$granfd" measure "$work/scene.toml" --target temperature=0.05 \
  -o "$work/measure" --overwrite --quiet > "$work/measure-mpi.txt"
skip='"(granfd_version|wall_seconds|cpu_seconds|mpi_ranks)"'
if ! diff <(grep -Ev "$skip" "$work/measure-serial.json") <(grep -Ev "$skip" "$work/measure/measure.json") > /dev/null; then
  echo "mpirun -n 2 measure wrote another measure.json than the serial measure" >&2
  status=1
fi
grep -q "over 2 MPI ranks" "$work/measure-mpi.txt" || { echo "measure did not run over 2 ranks" >&2; status=1; }
[ $status -eq 0 ] && echo "5 realizations over 2 ranks: the serial run's files, summaries in order; analyze over 2 and 3 ranks, measure over 2: the serial numbers"
exit $status
