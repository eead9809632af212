# cablelash::identify — io + Ceres: moving detection, batch regression, output error,
# windowed re-fit, RLS.
cablelash_module(identify
  SOURCES src/moving.cpp src/identify.cpp src/rls.cpp src/actuator.cpp
  DEPENDS cablelash::io
  PRIVATE_DEPENDS Ceres::ceres TBB::tbb)
