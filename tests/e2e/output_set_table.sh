#!/usr/bin/env bash
# End-to-end: every command that writes files keeps the output set's promises
# (docs/output-set.md, docs/reliability.md), through one table of cases:
#   onto-input   each output onto each input: exit 2 naming both, the input unchanged
#   same-file    two outputs on one file: exit 2, nothing written
#   two-stdout   two outputs on stdout ('-'): exit 2 naming both flags
#   later-fails  the last output cannot be written (nodir/x, or a folder there): exit 73,
#                the earlier files that existed survive byte for byte
#   sigterm      SIGTERM while the set is half renamed (CABLELASH_TEST_PAUSE_IN_COMMIT):
#                exit 143, every file as it was, no temporary left
#   dev-null     -o /dev/null: exit 0 and /dev/null stays a device
#   dev-stdout   -o /dev/stdout: exit 0 and the result on stdout
#   fifo         -o a FIFO: exit 0 and the reader gets the result
#   symlink      -o a symbolic link: exit 0, the link stays, its target is replaced
#   output_set_table.sh CABLELASH SCRATCH
# Everything happens inside SCRATCH; the only devices used are /dev/null and /dev/stdout.
set -u
unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_COUNT SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_STEP
cablelash=$1
scratch=$2
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
failures=0
fail() { echo "output_set_table: $*" >&2; failures=$((failures + 1)); }
run() { "$cablelash" "$@" >out.txt 2>err.txt; }
no_temporaries() {
  if find . -name '.*cablelash.tmp-*' -o -name '.*cablelash.old-*' | grep -q .; then
    fail "$1: temporaries left: $(find . -name '.*cablelash.*' | tr '\n' ' ')"
  fi
}

# --- fixtures: small, fast inputs of every kind ---
"$cablelash" simulate --duration 12 --rate 100 -o log.csv -q || { echo "simulate fixture failed" >&2; exit 1; }
"$cablelash" identify log.csv --input-col motor --output-col output -o params.json -q ||
  { echo "identify fixture failed" >&2; exit 1; }
"$cablelash" compensate --trajectory sine:amp=5,freq=0.5 --duration 2 --rate 100 --params params.json \
  -o desired.csv -q || { echo "compensate fixture failed" >&2; exit 1; }
loop=(--params params.json --trajectory sine:amp=5,freq=0.5 --duration 2 --rate 200 --settle 0.5)
grid=(--zeta 0.5:1:2 --omega 10:20:2 --zhou-k none --threads 1)
"$cablelash" sweep "${loop[@]}" "${grid[@]}" --shard 0/2 -o s0.csv -q && \
  "$cablelash" sweep "${loop[@]}" "${grid[@]}" --shard 1/2 -o s1.csv -q || { echo "shard fixtures failed" >&2; exit 1; }
"$cablelash" evaluate "${loop[@]}" -o run.csv -q || { echo "evaluate fixture failed" >&2; exit 1; }
for f in log.csv params.json desired.csv s0.csv s1.csv run.csv; do cp "$f" "$f.orig"; done
inputs_unchanged() {
  for f in log.csv params.json desired.csv s0.csv s1.csv run.csv; do
    cmp -s "$f" "$f.orig" || { fail "$1: the input $f changed"; cp "$f.orig" "$f"; }
  done
}

# --- the table: per command, its arguments without outputs, its inputs (as given), its
# output flags (the first is the main one; "" where it has one output), and the file
# name endings its outputs need ---
commands=(simulate identify compensate evaluate sweep merge identify-actuator plot report)
declare -A base inputs out1 out2 ext
base[simulate]="simulate --command desired.csv --command-col v --duration 0.2 -q"
inputs[simulate]="desired.csv";                  out1[simulate]="-o"; out2[simulate]="--meta"; ext[simulate]=csv
base[identify]="identify log.csv --input-col motor --output-col output --method rls -q"
inputs[identify]="log.csv";                      out1[identify]="-o"; out2[identify]="--trace"; ext[identify]=json
base[compensate]="compensate --desired desired.csv --params params.json -q"
inputs[compensate]="desired.csv params.json";    out1[compensate]="-o"; out2[compensate]=""; ext[compensate]=csv
base[evaluate]="evaluate ${loop[*]} -q"
inputs[evaluate]="params.json";                  out1[evaluate]="-o"; out2[evaluate]="--metrics"; ext[evaluate]=csv
base[sweep]="sweep ${loop[*]} ${grid[*]} -q"
inputs[sweep]="params.json";                     out1[sweep]="-o"; out2[sweep]="--summary"; ext[sweep]=csv
base[merge]="merge s0.csv s1.csv -q"
inputs[merge]="s0.csv s1.csv";                   out1[merge]="-o"; out2[merge]="--summary"; ext[merge]=csv
base[identify-actuator]="identify-actuator log.csv --max-iterations 3 -q"
inputs[identify-actuator]="log.csv";             out1[identify-actuator]="-o"; out2[identify-actuator]=""
ext[identify-actuator]=json
base[plot]="plot inverses params.json -q"
inputs[plot]="params.json";                      out1[plot]="-o"; out2[plot]=""; ext[plot]=png
base[report]="report --params params.json --evaluation run.csv --no-figures -q"
inputs[report]="params.json run.csv";            out1[report]="-o"; out2[report]=""; ext[report]=dir

expect() {  # expect CASE WANT_RC [REGEX]: checks the last run
  local what=$1 want=$2 re=${3:-}
  [ "$rc" = "$want" ] || fail "$what: exit $rc, expected $want ($(head -c 300 err.txt))"
  if [ -n "$re" ]; then grep -Eq -- "$re" err.txt || fail "$what: stderr does not match /$re/: $(head -c 300 err.txt)"; fi
}

for c in "${commands[@]}"; do
  read -r -a args <<<"${base[$c]}"
  o1=${out1[$c]} o2=${out2[$c]} e=${ext[$c]}
  rm -rf work && mkdir work

  # onto-input: every output flag onto every input
  for in in ${inputs[$c]}; do
    for flag in $o1 $o2; do
      other=()
      [ -n "$o2" ] && { [ "$flag" = "$o1" ] && other=("$o2" work/other.x) || other=("$o1" "work/other.$e"); }
      [ "$e" = dir ] && continue
      run "${args[@]}" "${other[@]}" "$flag" "$in"; rc=$?
      expect "$c $flag onto $in" 2 "$flag $in is the input"
      inputs_unchanged "$c $flag onto $in"
    done
  done
  if [ "$e" = dir ]; then  # report: a folder whose report.md is an input
    mkdir -p rdir && cp run.csv rdir/report.md && cp rdir/report.md rdir.orig
    run "${args[@]}" --evaluation rdir/report.md -o rdir; rc=$?
    expect "$c: report.md onto the input --evaluation" 2 "is the input --evaluation rdir/report.md"
    cmp -s rdir/report.md rdir.orig || fail "$c: the input rdir/report.md changed"
    rm -rf rdir rdir.orig
  fi
  no_temporaries "$c onto-input"

  # same-file and two-stdout
  if [ -n "$o2" ]; then
    run "${args[@]}" "$o1" "work/same.$e" "$o2" "work/same.$e"; rc=$?
    expect "$c same-file" 2 "are the same file"
    [ -e "work/same.$e" ] && fail "$c same-file: a file was written"
    run "${args[@]}" "$o1" - "$o2" -; rc=$?
    expect "$c two-stdout" 2 "both go to stdout"
    [ -s out.txt ] && fail "$c two-stdout: something went to stdout"
  fi

  # later-fails: the earlier outputs exist and must survive byte for byte
  if [ "$e" = dir ]; then
    mkdir -p work/rep/index.html && echo precious >work/rep/report.md
    run "${args[@]}" -o work/rep; rc=$?
    expect "$c later-fails" 73 "index.html"
    [ "$(cat work/rep/report.md)" = precious ] || fail "$c later-fails: report.md changed"
  elif [ -n "$o2" ]; then
    echo precious >"work/old.$e"
    run "${args[@]}" "$o1" "work/old.$e" "$o2" nodir/x; rc=$?
    expect "$c later-fails" 73 "nodir"
    [ "$(cat "work/old.$e")" = precious ] || fail "$c later-fails: work/old.$e changed"
  else
    run "${args[@]}" "$o1" "nodir/x.$e"; rc=$?
    expect "$c unwritable" 73 "nodir"
  fi
  [ -e nodir ] && fail "$c later-fails: made nodir"
  no_temporaries "$c later-fails"

  # sigterm: half renamed, then put back
  rm -rf work && mkdir work
  if [ "$e" = dir ]; then
    mkdir -p work/rep && echo old-md >work/rep/report.md && echo old-html >work/rep/index.html
    outs=(-o work/rep); kept=(work/rep/report.md work/rep/index.html)
  elif [ -n "$o2" ]; then
    second=work/b.json; [ "$c" = simulate ] && second=work/b.meta.json
    echo old-a >"work/a.$e" && echo old-b >"$second"
    outs=("$o1" "work/a.$e" "$o2" "$second"); kept=("work/a.$e" "$second")
  else
    printf 'old-a\n' >"work/a.$e"; outs=("$o1" "work/a.$e"); kept=("work/a.$e")
  fi
  for f in "${kept[@]}"; do cp "$f" "$f.before"; done
  CABLELASH_TEST_PAUSE_IN_COMMIT=60 "$cablelash" "${args[@]}" "${outs[@]}" >out.txt 2>err.txt &
  pid=$!
  for _ in $(seq 1 600); do grep -q "paused in commit" err.txt && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done
  grep -q "paused in commit" err.txt || fail "$c sigterm: never paused ($(head -c 300 err.txt))"
  kill -TERM $pid 2>/dev/null
  wait $pid; rc=$?
  expect "$c sigterm" 143
  for f in "${kept[@]}"; do cmp -s "$f" "$f.before" || fail "$c sigterm: $f changed"; done
  [ "$e" = dir ] || [ -z "$o2" ] || [ "$(ls work | grep -vc '\.partial$')" = 4 ] || fail "$c sigterm: files were added: $(ls work)"
  no_temporaries "$c sigterm"

  # dev-null, dev-stdout, fifo, symlink
  rm -rf work && mkdir work
  case $e in
    dir) ;;
    png) ;;
    *)
      run "${args[@]}" "$o1" /dev/null; rc=$?
      expect "$c dev-null" 0
      [ -c /dev/null ] || fail "$c dev-null: /dev/null is no longer a device"
      "$cablelash" "${args[@]}" "$o1" /dev/stdout >work/stdout.txt 2>err.txt; rc=$?
      expect "$c dev-stdout" 0
      [ -s work/stdout.txt ] || fail "$c dev-stdout: nothing on stdout"
      ;;
  esac
  if [ "$e" != dir ]; then
    mkfifo "work/f.$e"
    (cat "work/f.$e" >work/from_fifo) &
    reader=$!
    run "${args[@]}" "$o1" "work/f.$e"; rc=$?
    [ "$rc" = 0 ] || { exec 3>"work/f.$e"; exec 3>&-; }  # release the reader
    wait $reader
    expect "$c fifo" 0
    [ -s work/from_fifo ] || fail "$c fifo: the reader got nothing"
    [ -p "work/f.$e" ] || fail "$c fifo: no longer a FIFO"
    echo precious >"work/real.$e" && ln -s "real.$e" "work/link.$e"
    run "${args[@]}" "$o1" "work/link.$e"; rc=$?
    expect "$c symlink" 0
    [ -L "work/link.$e" ] || fail "$c symlink: the link was replaced"
    echo precious | cmp -s - "work/real.$e" && fail "$c symlink: the link's target was not written"
  else
    mkdir work/realdir && ln -s realdir work/linkdir
    run "${args[@]}" -o work/linkdir; rc=$?
    expect "$c symlink" 0
    [ -L work/linkdir ] && [ -f work/realdir/report.md ] || fail "$c symlink: the report is not in the link's folder"
    run "${args[@]}" -o /dev/null; rc=$?
    expect "$c dev-null" 73 "not a folder"
  fi
  if [ "$e" = png ]; then
    run "${args[@]}" -o /dev/null; rc=$?
    expect "$c dev-null" 2 "ending"
  fi
  no_temporaries "$c devices"
  inputs_unchanged "$c"
done

[ "$failures" = 0 ] || { echo "output_set_table: $failures failures" >&2; exit 1; }
echo "output_set_table: ${#commands[@]} commands through every case"
