# Sizes and rates bounded before work starts (docs/reliability.md): sample counts in
# floating point, memory estimated against --max-memory, periods and windows the data can
# resolve, frequencies below Nyquist, parameters where the numerics mean something.
set(_p --m 1 --c-r 1 --c-l -1)
cablelash_e2e(bounds.simulate_1e21_samples EXIT 2
  STDERR "--max-memory: --duration and --rate ask for about .* EB of memory \\(1e\\+21 samples"
  NO_FILE x.csv x.csv.meta.json
  COMMAND simulate --duration 1e12 --rate 1e9 -o x.csv)
cablelash_e2e(bounds.simulate_rate_1e12 EXIT 2
  STDERR "--duration and --rate ask for about .* PB of memory"
  NO_FILE x.csv COMMAND simulate --rate 1e12 -o x.csv)
cablelash_e2e(bounds.simulate_truth_counts_more_columns EXIT 2
  STDERR "1001 samples x 533 B\\), more than the limit of 100 kB"
  NO_FILE x.csv COMMAND simulate --duration 1 --rate 1000 --truth --max-memory 100kB -o x.csv)
cablelash_e2e(bounds.compensate_40_gb EXIT 2
  STDERR "--max-memory: --duration and --rate ask for about 216 GB of memory \\(900000001 samples x 240 B\\)"
  NO_FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 9e5 --rate 1000 ${_p} -o c.csv)
cablelash_e2e(bounds.compensate_max_memory_flag EXIT 2
  STDERR "more than the limit of 1.05 MB"
  NO_FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 10 --rate 1000 ${_p} --max-memory 1M -o c.csv)
cablelash_e2e(bounds.compensate_max_memory_allows EXIT 0
  FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 10 --rate 1000 ${_p} --max-memory 3MB -o c.csv)
cablelash_e2e(bounds.max_memory_bad_size EXIT 2
  STDERR "--max-memory: must be a size in bytes > 0.*got 1X"
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 1 ${_p} --max-memory 1X -o c.csv)
cablelash_e2e(bounds.simulate_above_nyquist EXIT 2
  STDERR "--trajectory: has a frequency of 1e\\+09 Hz, above the Nyquist frequency 500 Hz of the log \\(--rate 1000 Hz\\)"
  NO_FILE x.csv
  COMMAND simulate --trajectory sine:amp=1,freq=1e9 --duration 1 -o x.csv)
cablelash_e2e(bounds.simulate_chirp_above_nyquist EXIT 2
  STDERR "--trajectory: has a frequency of 80 Hz, above the Nyquist frequency 50 Hz"
  NO_FILE x.csv
  COMMAND simulate --trajectory chirp:amp=1,f0=1,f1=80,duration=1 --rate 100 --duration 1 -o x.csv)
cablelash_e2e(bounds.compensate_above_nyquist EXIT 2
  STDERR "--trajectory: has a frequency of 600 Hz, above the Nyquist frequency 500 Hz of --rate 1000 Hz"
  NO_FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=600 --duration 1 ${_p} -o c.csv)
cablelash_e2e(bounds.compensate_omega_above_nyquist EXIT 2
  STDERR "--omega: with --zeta, puts the filter's fastest pole .* at 1e\\+10 rad/s, above 100 x the Nyquist rate pi x 1000 Hz of the desired samples \\(314159 rad/s\\)"
  NO_FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 1 ${_p} --omega 1e10 -o c.csv)
cablelash_e2e(bounds.compensate_zeta_1e308 EXIT 2
  STDERR "--zeta: with --omega, puts the filter's fastest pole .* at inf rad/s.*got 1e\\+308"
  NO_FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 1 ${_p} --zeta 1e308 -o c.csv)
cablelash_e2e(bounds.compensate_m_subnormal EXIT 2
  STDERR "--m: must be in \\[1e-12, 1e12\\], got 1e-320"
  NO_FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 1 --m 1e-320 --c-r 1 --c-l -1 -o c.csv)
set(_log ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv)
cablelash_e2e(bounds.windowed_window_below_samples EXIT 2
  STDERR "--window: must cover at least 10 sample intervals \\(10 x 0.002 s of .*laprotek.csv\\), got 1e-07"
  NO_FILE p.json
  COMMAND identify ${_log} --input-col motor --output-col output --method windowed --window 1e-7 -o p.json)
cablelash_e2e(bounds.windowed_step_below_samples EXIT 2
  STDERR "--window-step: must be at least the sample interval 0.002 s"
  NO_FILE p.json
  COMMAND identify ${_log} --input-col motor --output-col output --method windowed --window 1 --window-step 1e-5 -o p.json)
cablelash_e2e(bounds.windowed_memory EXIT 2
  STDERR "--max-memory: --window and --window-step ask for about .* windows x 200 B of trace"
  NO_FILE p.json
  COMMAND identify ${_log} --input-col motor --output-col output --method windowed --window 1 --window-step 0.002
          --max-memory 10k -o p.json)
cablelash_e2e(bounds.rls_reset_period EXIT 2
  STDERR "--reset-period: must be 0 \\(never\\) or at least the sample interval 0.002 s.*got 1e-09"
  NO_FILE p.json
  COMMAND identify ${_log} --input-col motor --output-col output --method rls --reset-period 1e-9 -o p.json)
cablelash_e2e(bounds.rls_initial_covariance EXIT 2
  STDERR "--initial-covariance: must be at most 1e12, got 1e\\+308"
  NO_FILE p.json
  COMMAND identify ${_log} --input-col motor --output-col output --method rls --initial-covariance 1e308 -o p.json)
# Issue 28: every model kind's bounds before the work (the matrix is tests/corpus/models.sh).
cablelash_e2e(bounds.identify_rate_window_below_the_period EXIT 2
  STDERR "--model window: is below half the sample period \\(0\\.002 s\\)"
  NO_FILE p.json
  COMMAND identify ${_log} --input-col motor --output-col output --model pi:rate,window=1e-9 -o p.json)
cablelash_e2e(bounds.identify_rate_window_1e9 EXIT 2
  STDERR "--model window: is longer than the log.s span"
  NO_FILE p.json
  COMMAND identify ${_log} --input-col motor --output-col output --model pi:rate,window=1e9 -o p.json)
cablelash_e2e(bounds.servo_zeta_100_runs EXIT 0 FILE run.csv
  COMMAND evaluate --params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json --servo bandwidth=5,zeta=100
          --trajectory sine:amp=5,freq=0.5 --duration 2 --settle 0 -o run.csv -q)
cablelash_e2e(bounds.servo_repeated_key EXIT 2 STDERR "--servo: .*gives zeta twice"
  NO_FILE run.csv
  COMMAND evaluate --params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json --servo bandwidth=5,zeta=0.7,zeta=0.8
          --trajectory sine:amp=5,freq=0.5 --duration 2 --settle 0 -o run.csv)
