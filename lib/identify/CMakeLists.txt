# cablelash::identify — io + Ceres: moving detection, batch regression, output error,
# windowed re-fit, RLS.
cablelash_module(identify
  SOURCES src/moving.cpp src/identify.cpp src/identify_log.cpp src/rls.cpp
  DEPENDS cablelash::io
  PRIVATE_DEPENDS Ceres::ceres TBB::tbb)
