#!/usr/bin/env bash
# End-to-end: `sweep --adaptive rls` of a PI params file. Each grid row's final estimate
# (final_w_1..final_w_3, final_g, final_d) is the last row in use of `evaluate --adaptive
# rls`'s estimates CSV (w_1..w_3, g, d) at the same zeta, omega and lambda, byte for byte,
# and near the plant's weights (0.40, 0.30, 0.25; g 0.10, d 0.5 deg).
#   sweep_adaptive_pi.sh CABLELASH PLANT_PI.json INITIAL_PI.json SCRATCH
set -u
cablelash=$1
plant=$2
initial=$3
scratch=$4
rm -rf "$scratch" && mkdir -p "$scratch" && cd "$scratch" || exit 2
fail() { echo "sweep_adaptive_pi: $*" >&2; exit 1; }
loop=(--params "$plant" --initial-params "$initial" --adaptive rls --load none --trajectory 'sine:amp=10,freq=0.1'
      --duration 30 --settle 20)
"$cablelash" sweep "${loop[@]}" --zeta 1:1:1 --omega 50:50:1 --forgetting 0.999,0.9999 -q -o s.csv --summary s.json \
  2>sweep.err || fail "sweep exited with $?: $(cat sweep.err)"
header=$(grep '^run,' s.csv)
case "$header" in
  *,covariance_resets,final_w_1,final_w_2,final_w_3,final_g,final_d,message) ;;
  *) fail "unexpected columns: $header" ;;
esac
grep -q '^# adaptive: .*final_w_1 .. final_w_3, final_g \[deg/deg\], final_d \[deg\]' s.csv || fail "no units of the PI's columns"
n=$(echo "$header" | tr ',' '\n' | wc -l)
for lambda in 0.999 0.9999; do
  row=$(grep "^[0-9]*,smooth,,1,50,0,0,$lambda," s.csv) || fail "no grid row for lambda $lambda"
  got=$(echo "$row" | cut -d, -f$((n - 5))-$((n - 1)))
  "$cablelash" evaluate "${loop[@]}" --inverse smooth --zeta 1 --omega 50 --forgetting "$lambda" -q \
    -o "run-$lambda.csv" 2>"evaluate-$lambda.err" || fail "evaluate exited with $?: $(cat "evaluate-$lambda.err")"
  want=$(grep -v '^#' "run-$lambda.csv.estimates.csv" | tail -n 1 | cut -d, -f2-6)
  [ "$got" = "$want" ] || fail "lambda $lambda: the sweep's final estimate $got is not evaluate's last estimate $want"
  # The plant's weights approached (the estimate's tolerance of docs/models.md).
  echo "$got" | awk -F, '{ w[1] = 0.40; w[2] = 0.30; w[3] = 0.25; w[4] = 0.10;
    for (i = 1; i <= 4; ++i) if ($i - w[i] > 0.03 || w[i] - $i > 0.03) exit 1;
    if ($5 - 0.5 > 0.2 || 0.5 - $5 > 0.2) exit 1 }' || fail "lambda $lambda: $got is not near the plant's 0.4,0.3,0.25,0.1,0.5"
  echo "lambda $lambda: final w_1..w_3, g, d = $got (evaluate's: the same)"
done
grep -q '"final_pi"' s.json || fail "the summary's best has no final_pi"
exit 0
