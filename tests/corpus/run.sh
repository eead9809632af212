#!/usr/bin/env bash
# The bad-input corpus, run through every command that reads each kind of input
# (README, "Reliability").
#   run.sh CABLELASH SCRATCH [I/N]
# With I/N (ctest runs N shards at once: tests/CMakeLists.txt), only every N-th command
# table entry and flag line from the I-th (0-based): the N shards together run every case.
# For each case and command: the exit code is the documented one (2 flag, 65 bad data,
# 66 missing input; never 0, 70 or a signal), stderr is short (at most 400 characters a
# line, 2000 in all, no control bytes) and names the file or flag, no output file
# appears, nothing that existed changes, and no temporary is left.
set -u
cablelash=$1
scratch=$2
shard=${3:-0/1}
shard_i=${shard%/*} shard_n=${shard#*/} item=-1
# in_shard: the next command entry or flag line is this shard's.
in_shard() { item=$((item + 1)); [ $((item % shard_n)) -eq "$shard_i" ]; }
corpus=$(cd "$(dirname "$0")" && pwd)

# The commands and how each reads a kind of input: NAME|KIND|ARGUMENTS, with @IN@ the
# corpus file and @OUT@ the output file. Add a command here and it runs the whole corpus.
# Kinds: csv and json (bad files of any use), log:COLUMNS (a good log with runs of
# corrupt rows in one of the COLUMNS the command fits: bad for it).
COMMANDS=(
  "compensate|csv|compensate --desired @IN@ --time-col t --value-col u_d --m 1 --c-r 1 --c-l -1 -o @OUT@"
  "compensate|json|compensate --trajectory sine:amp=1,freq=1 --duration 1 --params @IN@ -o @OUT@"
  "simulate|csv|simulate --command @IN@ --time-col t --command-col command --duration 0.1 -o @OUT@"
  "simulate|json|simulate --scenario @IN@ --duration 0.1 -o @OUT@"
  "identify|csv|identify @IN@ --time-col t --input-col motor --output-col output -o @OUT@"
  "identify|log:1,3,4|identify @IN@ --time-col t --input-col motor --output-col output -o @OUT@"
  "evaluate|csv|evaluate --params params.json --desired @IN@ --time-col t --value-col u_d --settle 0 -o @OUT@"
  "evaluate|json|evaluate --params @IN@ --trajectory sine:amp=1,freq=1 --duration 1 --settle 0 -o @OUT@"
  "sweep|csv|sweep --params params.json --desired @IN@ --time-col t --value-col u_d --settle 0 --zeta 1:2:2 --omega 10:20:2 -q -o @OUT@"
  "sweep|json|sweep --params @IN@ --trajectory sine:amp=1,freq=1 --duration 1 --settle 0 --zeta 1:2:2 --omega 10:20:2 -q -o @OUT@"
  "identify-actuator|csv|identify-actuator @IN@ --time-col t --command-col command --motor-col motor -o @OUT@"
  "identify-actuator|log:1,2,3|identify-actuator @IN@ --time-col t --command-col command --motor-col motor -o @OUT@"
  "merge|csv|merge @IN@ -o @OUT@"
  "plot|csv|plot loop params.json @IN@ -o @OUT@.png"
  "report|json|report --params @IN@ -o @OUT@"
)

rm -rf "$scratch" && mkdir -p "$scratch/cases" && cd "$scratch" || exit 2
failures=0 runs=0
declare -A per_command=()
fail() { echo "corpus: $*" >&2; failures=$((failures + 1)); }

# Good inputs for the flag cases, and a file that must survive every run.
"$cablelash" compensate --trajectory sine:amp=5,freq=1 --duration 1 --rate 100 --m 1 --c-r 1 --c-l -1 \
  -o desired.csv -q || { echo "corpus: cannot make desired.csv" >&2; exit 1; }
"$cablelash" simulate --duration 2 --rate 100 -o log.csv --meta log.meta.json -q ||
  { echo "corpus: cannot make log.csv" >&2; exit 1; }
printf '{"m": 1, "c_r": 1, "c_l": -1}\n' >params.json
: >stdout.txt
: >stderr.txt
state() { ls -A | grep -Ev '^input\.' | sort; cat desired.csv log.csv params.json | cksum; }
before=$(state)

# Generated cases (too big or too binary to keep in the repository).
gen=cases
seq 0 999999 | sed 's/^/c/' | paste -sd, >"$gen/wide_header_1M_columns.csv"
seq 0 999999 | sed 's/.*/1/' | paste -sd, >>"$gen/wide_header_1M_columns.csv"
{ printf 't,u_d,command,motor,output\r'; seq 0 5000 | awk '{ printf "%d,1,2,3,4\r", $1 }'; } >"$gen/cr_only_line_ends.csv"
awk 'BEGIN { srand(1); for (i = 0; i < 8192; ++i) printf "%c", int(rand() * 255) + 1 }' >"$gen/binary_garbage.csv"
cp "$gen/binary_garbage.csv" "$gen/binary_garbage.json"
{ printf 't,u_d,command,motor,output\n'; for i in $(seq 0 11); do printf '%d,1,1,1,1\n' "$i"; done; } >"$gen/nul.csv"
printf '0.5,1\0002,3,4,5\n' >>"$gen/nul.csv"
{ printf 't,u_d,command,motor,output\n0,1,1,1,'; head -c 1000000 /dev/zero | tr '\0' 7; printf 'x\n'; } >"$gen/megabyte_cell.csv"
{ printf '{"m": '; head -c 100000 /dev/zero | tr '\0' '['; } >"$gen/deep_nesting.json"
{ printf '{"m": 1, "c_r": 1, "c_l": -1, "note": "'; head -c 1000000 /dev/zero | tr '\0' a; printf '"\n'; } >"$gen/megabyte_string.json"
printf '{"m": 1, "c_r": 1, "c_l": -1, "x": "\001\033[2J\r"}\n{' >"$gen/escape_sequences.json"
# Runs of 1, 2, 3 and 10 corrupt rows (1e100, -1e100, 1e30) at the first row, in the
# middle and at the last row of each column of log.csv (t, command, motor, output); the
# message must name the file, the first corrupt line and its column:
# LOG_LINE[name] = "input.log:LINE:COL:".
mkdir -p "$gen/log"
declare -A LOG_LINE=()
log_rows=$(grep -cv '^#' log.csv) log_rows=$((log_rows - 1))  # data rows
header_line=$(grep -n '^t,' log.csv | head -1 | cut -d: -f1)
for value in 1e100 -1e100 1e30; do
  for count in 1 2 3 10; do
    for where in first middle last; do
      case $where in first) from=0 ;; middle) from=$((log_rows / 2)) ;; last) from=$((log_rows - count)) ;; esac
      for col in 1 2 3 4; do
        name="outlier_${count}x${value}_col${col}_${where}"
        awk -F, -v OFS=, -v h="$header_line" -v a="$from" -v n="$count" -v c="$col" -v x="$value" \
          'NR > h && NR - h - 1 >= a && NR - h - 1 < a + n { $c = x } { print }' log.csv >"$gen/log/$name.csv"
        LOG_LINE[$name]="input.log:$((header_line + 1 + from)):$col:"
      done
    done
  done
done

# check NAME WANT_EXIT MUST_NAME COMMAND...: one run and every rule above.
check() {
  local name=$1 want=$2 must_name=$3; shift 3
  runs=$((runs + 1))
  rm -f out.* .out.*
  timeout 60 "$cablelash" "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  [ "$rc" = "$want" ] || fail "$name: exit $rc, expected $want: $(head -c 300 stderr.txt)"
  local longest=0 n line
  while IFS= read -r line; do
    n=$(printf '%s' "$line" | wc -m)
    [ "$n" -gt "$longest" ] && longest=$n
  done <stderr.txt
  [ "$longest" -le 400 ] || fail "$name: a stderr line of $longest characters"
  [ "$(wc -c <stderr.txt)" -le 2000 ] || fail "$name: $(wc -c <stderr.txt) bytes on stderr"
  if LC_ALL=C grep -q '[[:cntrl:]]' <(tr -d '\n\t' <stderr.txt); then fail "$name: control bytes on stderr"; fi
  grep -qF -- "$must_name" stderr.txt || fail "$name: stderr does not name '$must_name': $(head -c 300 stderr.txt)"
  ls -A | grep -Eq '^out\.' && fail "$name: an output file appeared: $(ls -A | grep -E '^out\.' | tr '\n' ' ')"
  ls -A | grep -Eq 'cablelash\.(tmp|old)-' && fail "$name: a temporary was left"
  [ "$(state)" = "$before" ] ||
    fail "$name: a file that existed changed (or one appeared)"
}

# Every file case through every command that reads its kind.
files_of() {
  case $1 in
    log:*) local cols=${1#log:}; for col in ${cols//,/ }; do printf '%s\n' "$gen"/log/*_col"$col"_*.csv; done ;;
    *) printf '%s\n' "$corpus/$1"/*."$1" "$gen"/*."$1" "missing.$1" "cases" ;;
  esac
}
for entry in "${COMMANDS[@]}"; do
  IFS='|' read -r command kind template <<<"$entry"
  in_shard || continue
  while IFS= read -r file; do
    case "$file" in
      missing.*) want=66 ;;
      cases) want=66 ;;  # a folder
      *) want=65 ;;
    esac
    [ -e "$file" ] || [ "$file" = "missing.$kind" ] || continue
    # Work on a copy, so "the input did not change" is checked too.
    input=$file
    if [ -f "$file" ]; then input="input.${kind%%:*}"; cp "$file" "$input"; fi
    read -r -a args <<<"${template//@IN@/$input}"
    args=("${args[@]//@OUT@/out.result}")
    must_name=$input
    case $kind in log:*) must_name=${LOG_LINE[$(basename "$file" .csv)]} ;; esac
    check "$command $(basename "$file")" "$want" "$must_name" "${args[@]}"
    if [ -f "$file" ]; then cmp -s "$file" "$input" || fail "$command $(basename "$file"): the input changed"; rm -f "$input"; fi
    per_command[$command]=$(( ${per_command[$command]:-0} + 1 ))
  done < <(files_of "$kind")
done

# Bad flag values.
while IFS='|' read -r want flag line; do
  case "$want" in ''|'#'*) continue ;; esac
  in_shard || continue
  line=${line//@LOG@/log.csv}
  line=${line//@DESIRED@/desired.csv}
  line=${line//@PARAMS@/params.json}
  line=${line//@OUT@/out.result}
  read -r -a args <<<"$line"
  check "flag $flag: $line" "$want" "$flag" "${args[@]}"
  per_command[${args[0]}]=$(( ${per_command[${args[0]}]:-0} + 1 ))
done <"$corpus/flags.txt"

summary=""
for c in "${!per_command[@]}"; do summary+=" $c ${per_command[$c]},"; done
echo "corpus: shard $shard: $runs runs (${summary%,} ), $failures failures"
[ "$runs" -gt 0 ] || { echo "corpus: shard $shard ran no case" >&2; exit 1; }
[ "$failures" = 0 ]
