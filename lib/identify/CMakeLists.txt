# cablelash::identify — io + Ceres: moving detection, batch regression, output error,
# windowed re-fit, RLS.
cablelash_module(identify
  SOURCES src/moving.cpp src/identify_options.cpp src/identify_common.cpp src/regression.cpp
          src/output_error.cpp src/windowed.cpp src/identify_json.cpp src/identify_log.cpp src/rls.cpp
          src/actuator_model.cpp src/actuator_fit.cpp src/actuator_file.cpp src/solver_messages.cpp src/outliers.cpp src/validate.cpp src/identify_logs.cpp src/validate_logs.cpp src/validate_options.cpp
          src/nnls.cpp src/pi_fit.cpp src/rate_pi_fit.cpp src/model_choice.cpp src/offset_score.cpp src/joint_fit.cpp src/joint_document.cpp
  DEPENDS cablelash::io
  PRIVATE_DEPENDS Ceres::ceres TBB::tbb)
