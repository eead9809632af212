# cablelash::plot — figures from plain series on OpenCV's drawing primitives (optional:
# CABLELASH_WITH_PLOTS). OpenCV stays private: the public headers are plain C++.
cablelash_module(plot
  SOURCES src/figure.cpp src/ticks.cpp src/fonts.cpp src/raster_canvas.cpp src/svg_canvas.cpp src/render.cpp
          src/figures.cpp
  DEPENDS cablelash::core
  PRIVATE_DEPENDS cablelash::io opencv_core opencv_imgproc opencv_imgcodecs opencv_freetype)
