# reports/pages: the run reports (`size`, `replay`, `fit plant` / `fit admittance`) and the render job (`forcebot render`),
# built from the jobs' results with reports/draw/ (MathGL figures, OSMesa renders, HTML + Markdown pages).
# The sizing page's torque-speed panel, a library of its own so the drawing kit's demo and benchmark can draw it.
add_library(forcebot_torque_speed_panel torque_speed_panel.cpp)
forcebot_target(forcebot_torque_speed_panel)
target_link_libraries(forcebot_torque_speed_panel PUBLIC forcebot_plot)
forcebot_test(report_jobs_torque_speed_panel_test SOURCES torque_speed_panel_test.cpp
              LIBS forcebot_torque_speed_panel forcebot_image)

add_library(forcebot_report_jobs report_common.cpp sizing_report.cpp sizing_markdown.cpp population_report.cpp
            replay_report.cpp fit_report.cpp render_job.cpp)
forcebot_target(forcebot_report_jobs)
target_link_libraries(forcebot_report_jobs
  PUBLIC forcebot_size_run forcebot_replay forcebot_fit forcebot_fit_job forcebot_runtime forcebot_profile forcebot_report forcebot_plot
         forcebot_torque_speed_panel
         forcebot_render forcebot_progress nlohmann_json::nlohmann_json
  PRIVATE forcebot_control_core)

forcebot_test(report_jobs_common_test SOURCES report_common_test.cpp LIBS forcebot_report_jobs)
forcebot_test(report_jobs_sizing_test SOURCES sizing_report_test.cpp report_check.cpp LIBS forcebot_report_jobs)
forcebot_test(report_jobs_replay_test SOURCES replay_report_test.cpp report_check.cpp LIBS forcebot_report_jobs)
forcebot_test(report_jobs_fit_test SOURCES fit_report_test.cpp report_check.cpp LIBS forcebot_report_jobs)
forcebot_test(report_jobs_render_test SOURCES render_job_test.cpp LIBS forcebot_report_jobs)

forcebot_bench(bench_sizing_report SOURCES sizing_report_bench.cpp LIBS forcebot_report_jobs)
