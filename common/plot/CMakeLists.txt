# flydar_plot: raster canvas, bitmap font, PNG files, line/point/bar figures and occupancy-grid maps.
# Depends on libpng only, so every service, tool and evaluation can draw pictures.
flydar_add_library(flydar_plot
  SOURCES
    src/canvas.cpp src/font.cpp src/png_io.cpp src/ticks.cpp src/figure.cpp src/figure_render.cpp
    src/map_render.cpp
  PRIVATE_DEPS PNG::PNG)

flydar_add_gtest(plot
  SOURCES
    src/canvas_test.cpp src/font_test.cpp src/png_io_test.cpp src/ticks_test.cpp src/figure_test.cpp
    src/map_render_test.cpp demo/demo_pictures.cpp
  DEPS flydar_plot PNG::PNG)

flydar_add_executable(plot-demo SOURCES demo/plot_demo_main.cpp demo/demo_pictures.cpp
  DEPS flydar_plot flydar_common)

flydar_add_bench(plot SOURCES bench/plot_bench.cpp DEPS flydar_plot)
