#!/usr/bin/env bash
# Hostile command lines and inputs for every stage binary. Each must
# end with exit 1..127 (no signal; 1 = error, 2 = usage), print exactly one
# line on stderr when it is an error (exit 1), leave no output or temporary
# file behind, never replace /dev/null, and finish within 20 s.
#
# usage: hostile_cli_test.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
B=$1; S=$2; W=$3
T=$S/tables/acrylic.h5; C=$S/configs/smoke.yaml
rm -rf "$W"; mkdir -p "$W"; cd "$W" || exit 1
printf '0.01,0\n0.02,0.1\n' > ok.csv; printf '1e300,0\n' > huge.csv; printf '0.01,nan\n' > nan.csv; printf '0.01,1e300\n' > hphi.csv
printf '50,0\n' > long1.csv; for i in $(seq 300); do echo "50,0"; done > long.csv
sed 's/width: 0.09/width: 1.0e+308/' $C > wide.yaml; sed 's/grid_spacing: 0.012/grid_spacing: 1.0e-7/' $C > fine.yaml
sed 's/count: 17}/count: 999999}/' $C > rho.yaml; sed 's/count: 3}/count: 100000}/' $C > contacts.yaml
sed 's/check_factor: 4/check_factor: 1e9/' $C > cf.yaml; sed 's/max_order: 12/max_order: 1e300/' $C > mo.yaml
sed 's/tolerance: 1.0e-10/tolerance: -1/' $C > tol.yaml; head -c 100 $C > cut.yaml; printf '\x00\x01\x02' > bin.yaml
head -c 5000 $T > trunc.h5; cp $T flip.h5
# Damage: a byte flipped at five offsets through the file (one flip alone
# can land in bytes no reader uses, e.g. free space in a heap, and change
# nothing; these reach dataset chunks whatever the layout).
for at in 300000 600000 900000 1200000 1500000; do printf '\xff' | dd of=flip.h5 bs=1 seek=$at conv=notrunc 2>/dev/null; done
mkfifo fifo.h5 2>/dev/null
# Config strictness: a duplicate key, a second document, an empty object name.
sed 's/^rho: {count: 17}/rho: {count: 17}\nrho: {count: 9}/' $C > dup.yaml
{ cat $C; printf -- '---\nname: other\n'; } > twodoc.yaml
sed 's/{name: square,/{name: "",/' $C > noname.yaml
# A sweep to fit, for the full-disk cases (a file-size limit makes writes fail
# with EFBIG, as ENOSPC would; SIGXFSZ ignored so that the write returns).
$B/pullbounds-sweep $C -o sm.sweep.h5 > /dev/null 2>&1
FULL="trap '' XFSZ; ulimit -f 16;"
SIM="$B/pullbounds-simulate --table $T --object acrylic --class fraction:0.25 --start 0,0,0"
PLAN="$B/pullbounds-plan --table $T --start 0.3,0.3,0 --goal 0.5,0.3,0.5"
Q="$B/pullbounds-query --config $C --object square --class exact"
cases=(
"$B/pullbounds-sweep $C -o o.h5 --threads 100000"
"$B/pullbounds-sweep $C -o o.h5 --threads 1e12"
"$B/pullbounds-sweep $C -o o.h5 --threads -3"
"$B/pullbounds-sweep $C -o o.h5 --threads 2.5"
"$B/pullbounds-sweep $C -o o.h5 --shard 5/4"
"$B/pullbounds-sweep $C -o o.h5 --shard 0/1e9"
"$B/pullbounds-sweep $C -o /dev/null"
"$B/pullbounds-sweep $C -o fifo.h5"
"$B/pullbounds-sweep $C -o ."
"$B/pullbounds-sweep wide.yaml -o o.h5"
"$B/pullbounds-sweep fine.yaml -o o.h5"
"$B/pullbounds-sweep rho.yaml -o o.h5"
"$B/pullbounds-sweep contacts.yaml -o o.h5"
"$B/pullbounds-sweep cf.yaml -o o.h5"
"$B/pullbounds-sweep mo.yaml -o o.h5"
"$B/pullbounds-sweep tol.yaml -o o.h5"
"$B/pullbounds-sweep cut.yaml -o o.h5"
"$B/pullbounds-sweep bin.yaml -o o.h5"
"$B/pullbounds-sweep /nonexistent.yaml -o o.h5"
"$B/pullbounds-fit $C trunc.h5 -o o.h5"
"$B/pullbounds-fit $C $C -o o.h5"
"$B/pullbounds-fit $C trunc.h5 -o trunc.h5"
"$B/pullbounds-fit $C flip.h5 -o o.h5 --threads 0"
"$B/pullbounds-verify trunc.h5"
"$B/pullbounds-verify flip.h5"
"$B/pullbounds-diff $T trunc.h5"
"$B/pullbounds-diff $T $T --tol -1"
"$B/pullbounds-diff $T $T --tol nan"
"$B/pullbounds-diff $T $T --max-listed 1e300"
"$Q --contact 1e300 --rho 0.5"
"$Q --contact -1 --rho 0.5"
"$Q --contact 0.5 --rho 0.5"
"$Q --contact 0 --rho 1e300"
"$Q --contact 0 --rho inf"
"$Q --contact 0 --rho 0.5 --tolerance 0"
"$Q --contact 0 --rho 0.5 --tolerance 1e300"
"$Q --contact 0 --rho 0.5 --support-csv $C"
"$Q --contact 0 --rho 0.5 --csv $C"
"$Q --contact 0 --rho-count 1e9"
"$Q --contact 0 --rho 0.5,nan"
"$Q --contact 0 --rho 0.5 --rho-count 5"
"$Q --contact 0 --rho 0.5 --polygon 0,0"
"$B/pullbounds-query --polygon 0,0_1,0_0,1 --contact 0,0 --rho 1 --class exact"
"$B/pullbounds-query --polygon '' --contact 0,0 --rho 1 --class exact"
"$B/pullbounds-query --polygon 1e300,0 --contact 0,0 --rho 1 --class exact"
"$B/pullbounds-query --polygon 0,0 --contact 0,0 --rho 1 --class exact --grid-spacing 0"
"$Q --contact 0 --rho 0.5 --class bogus"
"$SIM --contact 0 --path huge.csv"
"$SIM --contact 0 --path nan.csv"
"$SIM --contact 0 --path hphi.csv"
"$SIM --contact 0 --path long.csv"
"$SIM --contact 1e300 --path ok.csv"
"$SIM --contact 0 --path ok.csv --tolerance 1e-300"
"$SIM --contact 0 --path ok.csv --start-bounds nan,1"
"$SIM --contact 0 --path ok.csv -o ok.csv"
"$SIM --contact 0 --path ok.csv -o $T"
"$PLAN --steps 1e12"
"$PLAN --steps 0"
"$PLAN --d-max 1e300"
"$PLAN --weights 1e300,1,1,1"
"$PLAN --radii 1e300"
"$PLAN --radii 0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1,0.1"
"$PLAN --lambda -1"
"$PLAN --contact 1e300"
"$PLAN --workspace 1e300,1"
"$PLAN --workspace 0,0"
"$PLAN -o $T"
"$B/pullbounds-plan --table $T --start 0.3,0.3,1e300 --goal 0.5,0.3,0.5"
"$B/pullbounds-plan --table $T --start 1e300,0.3,0 --goal 0.5,0.3,0.5"
"$B/pullbounds-experiment --table $T --out-dir d --trials 1e12"
"$B/pullbounds-experiment --table $T --out-dir d --trials 0"
"$B/pullbounds-experiment --table $T --out-dir d --seed -5"
"$B/pullbounds-experiment --table $T --out-dir d --workspace 1e300,1"
"$B/pullbounds-experiment --table $T --out-dir d --figure-trial 99999"
"$B/pullbounds-report $T --out-dir d --threads 1e12"
"$B/pullbounds-report $T --out-dir d --threshold nan"
"$B/pullbounds-merge $C trunc.h5 -o o.h5"
"$B/pullbounds-merge $C -o o.h5"
"$B/pullbounds-discretize $C -o /dev/null"
"$B/pullbounds-discretize fine.yaml -o o.h5"
"$B/pullbounds-outer $C -o o.csv --every 0"
"$B/pullbounds-outer $C -o o.csv --every 1e12"
"$B/pullbounds-outer $C -o o.csv --outer-tolerance nan"
"$B/pullbounds-outer $C -o $C"
"$B/pullbounds-outer nosuch.yaml -o o.csv"
"$Q --contact 0 --rho 0.5 --outer --outer-tolerance 1e300"
"$Q --contact 0 --rho 0.5 --class fraction:1e-20"
"$Q --contact 0 --rho 0.5 --class fraction:1e-17"
"$Q --contact 0 --rho 0.5 --csv /dev/full"
"$Q --contact 0 --rho 0.5 > /dev/full"
"$Q --contact 0 --rho 0.5 >&-"
"$B/pullbounds-verify $T > /dev/full"
"$B/pullbounds-verify $T >&-"
"$B/pullbounds-query --version > /dev/full"
"$SIM --contact 0 --path ok.csv -o /dev/full"
"$B/pullbounds-outer $C -o /dev/full --every 16"
"$FULL $B/pullbounds-fit $C sm.sweep.h5 -o o.h5"
"$FULL $B/pullbounds-sweep $C -o o.h5"
"$FULL $B/pullbounds-discretize $C -o o.h5"
"$FULL $B/pullbounds-merge $C sm.sweep.h5 -o o.h5"
"$B/pullbounds-sweep dup.yaml -o o.h5"
"$B/pullbounds-sweep twodoc.yaml -o o.h5"
"$B/pullbounds-sweep noname.yaml -o o.h5"
"$B/pullbounds-sweep /dev/zero -o o.h5"
"$B/pullbounds-bench --bogus"
"$B/pullbounds-runtime-bench --bogus"
)
pass=0; fail=0
for c in "${cases[@]}"; do
  # A hang is a failure; PULLBOUNDS_HOSTILE_TIMEOUT (s) gives slow builds
  # (make sanitize) the time their honest cases take.
  timeout "${PULLBOUNDS_HOSTILE_TIMEOUT:-20}" bash -c "$c" > out.txt 2> err.txt; rc=$?
  lines=$(wc -l < err.txt); first=$(head -1 err.txt)
  left=$(ls -A | grep -E 'pullbounds-tmp|^o\.h5$|^o\.csv$|^d$' | tr '\n' ' ')
  ok=1
  if [ $rc -eq 0 ] || [ $rc -gt 123 ]; then ok=0; fi  # 124: timeout (a hang), >128: a signal
  if [ $rc -eq 1 ] && [ $lines -ne 1 ]; then ok=0; fi
  if [ -n "$left" ]; then ok=0; rm -rf o.h5 o.csv d; fi
  [ -c /dev/null ] || { echo "/dev/null replaced!"; ok=0; }
  if [ $ok -eq 1 ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL rc=$rc lines=$lines left=[$left] :: ${c#$B/} :: $first"; fi
done
echo "hostile: $pass ok, $fail not ok of ${#cases[@]}"
[ $fail -eq 0 ]
