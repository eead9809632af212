# cablelash::plot — figures from plain series on OpenCV's drawing primitives (optional:
# CABLELASH_WITH_PLOTS). OpenCV stays private: the public headers are plain C++. PNG through
# libpng, not OpenCV's imgcodecs (its Debian build loads ~120 libraries at start-up).
cablelash_module(plot
  SOURCES src/figure.cpp src/ticks.cpp src/fonts.cpp src/raster_canvas.cpp src/svg_canvas.cpp src/render_scale.cpp
          src/render_colour.cpp src/render_stroke.cpp src/render_legend.cpp src/render_layout.cpp src/render_encode.cpp
          src/figures_models.cpp src/figures_tracking.cpp src/figures_adaptive.cpp src/figures_heatmap.cpp
          src/figures_residuals.cpp src/png.cpp
  DEPENDS cablelash::core
  PRIVATE_DEPENDS cablelash::io opencv_core opencv_imgproc opencv_freetype PNG::PNG)
