# cablelash::eval — identify + plant: closed-loop evaluation of an inverse.
cablelash_module(eval
  SOURCES src/closed_loop.cpp src/backlash_plant.cpp src/evaluation.cpp src/sweep_grid.cpp src/sweep_settings.cpp src/sweep_run.cpp src/sweep_table.cpp src/sweep_table_reader.cpp
          src/sweep_merge.cpp src/sweep_summary_document.cpp src/sweep_summary.cpp src/sweep_confirm.cpp src/refine.cpp src/adaptive.cpp src/causal_moving_detector.cpp src/adaptive_drift.cpp src/adaptive_estimates_csv.cpp src/servo.cpp src/cable_plant_check.cpp
          src/closed_loop_request.cpp src/adaptive_request.cpp src/evaluate_run.cpp src/offset_observer.cpp
  DEPENDS cablelash::identify cablelash::plant
  PRIVATE_DEPENDS TBB::tbb NLopt::nlopt)
