# reports/draw: figures (MathGL), offscreen gantry renders (OSMesa), the page builder (HTML + Markdown), progress.
# Knows no solver: takes plain numbers. Must not link design/, Simbody or Ceres.
find_package(PNG REQUIRED)
find_package(OpenMP REQUIRED)  # only to cap MathGL's OpenMP team while drawing
# MathGL's exported target lists every static dependency it was built with (libltdl.so, hdf5, ...),
# which need -dev packages nobody else uses; its shared library carries those as DT_NEEDED already,
# so link the library file itself.
find_library(FORCEBOT_MGL_LIBRARY NAMES mgl PATHS /usr/lib REQUIRED)
find_path(FORCEBOT_MGL_INCLUDE mgl2/mgl.h REQUIRED)
add_library(forcebot_mathgl INTERFACE)
target_include_directories(forcebot_mathgl SYSTEM INTERFACE ${FORCEBOT_MGL_INCLUDE})
target_link_libraries(forcebot_mathgl INTERFACE ${FORCEBOT_MGL_LIBRARY})

add_library(forcebot_image image.cpp)
forcebot_target(forcebot_image)
target_link_libraries(forcebot_image PUBLIC forcebot_common PRIVATE PNG::PNG)

add_library(forcebot_plot plot.cpp plot_layout.cpp clip.cpp text_metrics.cpp)
forcebot_target(forcebot_plot)
target_link_libraries(forcebot_plot PUBLIC forcebot_image PRIVATE forcebot_mathgl OpenMP::OpenMP_CXX)

forcebot_test(reports_image_test SOURCES image_test.cpp LIBS forcebot_image)
forcebot_test(reports_plot_test SOURCES plot_test.cpp LIBS forcebot_plot)
forcebot_test(reports_clip_test SOURCES clip_test.cpp LIBS forcebot_plot)
forcebot_test(reports_text_metrics_test SOURCES text_metrics_test.cpp LIBS forcebot_plot)

add_executable(report_demo report_demo.cpp)
forcebot_target(report_demo)
# (report_demo and reports_bench also draw the sizing page's torque-speed panel, reports/pages.)
target_link_libraries(report_demo PRIVATE forcebot_plot forcebot_render forcebot_report forcebot_progress
                      forcebot_torque_speed_panel)

# Offscreen renders. gl_scene.cpp is plain GL 1.x against whatever context is current; only
# osmesa_renderer.cpp knows OSMesa (an EGL surfaceless renderer would replace that file only).
add_library(forcebot_render gl_scene.cpp osmesa_renderer.cpp render_strip.cpp render_sequence.cpp)
forcebot_target(forcebot_render)
target_link_libraries(forcebot_render PUBLIC forcebot_image PRIVATE forcebot_plot PkgConfig::OSMESA)
forcebot_test(reports_render_test SOURCES render_test.cpp LIBS forcebot_render)

add_library(forcebot_report report.cpp)
forcebot_target(forcebot_report)
target_link_libraries(forcebot_report PUBLIC forcebot_image PRIVATE forcebot_plot)
forcebot_test(reports_report_test SOURCES report_test.cpp LIBS forcebot_report forcebot_plot)

add_library(forcebot_progress progress.cpp)
forcebot_target(forcebot_progress)
target_link_libraries(forcebot_progress PUBLIC Threads::Threads)
forcebot_test(reports_progress_test SOURCES progress_test.cpp LIBS forcebot_progress)

forcebot_bench(reports_bench SOURCES reports_bench.cpp LIBS forcebot_plot forcebot_render forcebot_report
               forcebot_torque_speed_panel)
