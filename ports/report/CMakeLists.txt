# ports/report: the run driver (dataset -> run folder) and the evaluation report writers.
add_library(skyray_report STATIC
  run_outputs.cpp
  map_outputs.cpp
  run_faults.cpp
  run_driver.cpp
  run_inputs.cpp
  svg_plot.cpp
  svg_skyplot.cpp
  svg_top_view.cpp
  eval_figures.cpp
  eval_report.cpp
  registration_eval.cpp
  run_compare.cpp
)
target_link_libraries(skyray_report PUBLIC skyray_streams skyray_lidar_io skyray_dataset skyray_ports skyray_pipeline)
skyray_target_options(skyray_report)
