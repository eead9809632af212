# Issue 28's message findings, each a case: options used or ignored silently, wording, and
# repeated keys (docs/model-checks.md). The bounds past their limits: corpus.bounds; every
# model kind through every command: corpus.models.
set(_log ${PROJECT_SOURCE_DIR}/data/logs/laprotek.csv)
set(_params ${PROJECT_SOURCE_DIR}/data/params/laprotek.json)
set(_id identify ${_log} --input-col motor --output-col output)
# A key given twice in --set (across repeated flags), or a key and one inside it: refused
# naming the flag and the key (the later one won silently).
cablelash_e2e(model_checks.set_key_twice EXIT 2 STDERR "--set: sets plant\\.mu twice \\(also \"plant\\.mu=0\\.2\"\\)"
  NO_FILE run.csv
  COMMAND evaluate --params ${_params} --trajectory sine:amp=5,freq=1 --duration 1 --settle 0
          --set plant.mu=0.2 --set plant.mu=0.3 -o run.csv)
cablelash_e2e(model_checks.set_key_inside_another EXIT 2 STDERR "--set: sets plant, which overlaps \"plant\\.mu=0\\.2\""
  NO_FILE x.csv COMMAND simulate --duration 1 --set plant.mu=0.2 --set plant=3 -o x.csv)
cablelash_e2e(model_checks.sweep_set_key_twice EXIT 2 STDERR "--set: sets solver\\.rtol twice"
  NO_FILE s.csv
  COMMAND sweep --params ${_params} --trajectory sine:amp=5,freq=1 --duration 1 --settle 0 --zeta 1:2:2 --omega 10:20:2
          --set solver.rtol=1e-6 --set solver.rtol=1e-7 -o s.csv)
# A key given twice in a trajectory spec names the flag (it named "trajectory", exit 65).
cablelash_e2e(model_checks.evaluate_trajectory_key_twice EXIT 2 STDERR "--trajectory: term 1 \\(sine\\): key 'amp' given twice"
  NO_FILE run.csv
  COMMAND evaluate --params ${_params} --trajectory sine:amp=1,freq=1,amp=2 --duration 1 --settle 0 -o run.csv)
cablelash_e2e(model_checks.model_key_twice EXIT 2 STDERR "--model: .*\"window=0\\.2\" is none of .*or repeated"
  NO_FILE p.json COMMAND ${_id} --model pi:rate,window=0.1,window=0.2 -o p.json)
# --thresholds: beside pi:n=K, or with a bad value named as the flag's entry.
# (--thresholds '': an empty argument CMake cannot pass; in corpus/models.sh.)
cablelash_e2e(model_checks.thresholds_beside_n EXIT 2 STDERR "--thresholds: gives the operators itself; --model pi:n=3"
  NO_FILE p.json COMMAND ${_id} --model pi:n=3 --thresholds 0,0.5 -o p.json)
cablelash_e2e(model_checks.thresholds_entry_named_as_the_flag EXIT 2
  STDERR "--thresholds\\[1\\]: must be > thresholds\\[0\\] \\(0\\.5\\)"
  NO_FILE p.json COMMAND ${_id} --model pi --thresholds 0.5,0.2 -o p.json)
cablelash_e2e(model_checks.thresholds_backlash EXIT 2 STDERR "--thresholds: is used by --model pi or auto only"
  NO_FILE p.json COMMAND ${_id} --thresholds 0,0.5 -o p.json)
# Flags that did nothing for these inputs.
cablelash_e2e(model_checks.compensate_params_angle_units EXIT 2
  STDERR "--angle-units: is the unit of --m, --c-r, --c-l; --params .*laprotek\\.json records its own units"
  NO_FILE c.csv
  COMMAND compensate --trajectory sine:amp=1,freq=1 --duration 1 --params ${_params} --angle-units rad -o c.csv)
cablelash_e2e(model_checks.objective_over_plants_one_plant EXIT 2
  STDERR "--objective-over-plants: chooses over a list of plants"
  NO_FILE s.csv
  COMMAND sweep --params ${_params} --trajectory sine:amp=5,freq=1 --duration 1 --settle 0 --zeta 1:2:2 --omega 10:20:2
          --objective-over-plants mean -o s.csv)
# Wording: a flag named as a flag.
cablelash_e2e(model_checks.to_below_from EXIT 2 STDERR "--to: must be above --from \\(2 s\\), got 1"
  NO_FILE p.json COMMAND ${_id} --from 2 --to 1 -o p.json)
# --model auto with a fit part too short for a candidate: the candidate is dropped and
# said, the others compared (it ended the run).
cablelash_e2e(model_checks.auto_drops_what_the_fit_part_cannot_identify EXIT 0
  STDERR "--model auto: the backlash candidate is dropped: its fit on the first 1501 samples failed: .*c_l cannot be identified"
  FILE p.json COMMAND ${_id} --model auto --holdout 0.95 -o p.json)
