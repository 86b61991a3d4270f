# implab_ui: the Qt 6 widgets of the desktop program; links the Qt-free core.
qt_add_library(implab_ui STATIC
  app_settings.cpp app_settings.h
  arm_view.cpp arm_view.h
  bode_figure.cpp bode_figure.h
  chart_style.cpp chart_style.h
  energy_plot.cpp energy_plot.h
  export.cpp export.h
  field_shortcuts.cpp field_shortcuts.h
  figure.cpp figure.h
  figure_legend.cpp figure_legend.h
  frame_renderer.cpp frame_renderer.h
  flow_layout.cpp flow_layout.h
  help_overlay.cpp help_overlay.h
  kept_runs.cpp kept_runs.h
  labeled_slider.cpp labeled_slider.h
  main_window.cpp main_window.h
  measure_dialog.cpp measure_dialog.h
  parameter_panel.cpp parameter_panel.h
  overlay_trace.h
  plot_buffers.h
  plot_panel.cpp plot_panel.h
  reference_mapping_dialog.cpp reference_mapping_dialog.h
  reference_panel.cpp reference_panel.h
  run_recorder.cpp run_recorder.h
  runs_table.cpp runs_table.h
  stability_panel.cpp stability_panel.h
  display_unit.h sweep_map_view.cpp sweep_map_view.h
  sweep_panel.cpp sweep_panel.h
  video_export_dialog.cpp video_export_dialog.h
  video_recorder.cpp video_recorder.h
  scenario_command.cpp scenario_command.h
  scenario_history.cpp scenario_history.h
  time_window_bar.cpp time_window_bar.h
  timeline_bar.cpp timeline_bar.h
  undo_history_dock.cpp undo_history_dock.h
  view_transform.h
  xy_path_plot.cpp xy_path_plot.h
  zoom_chart_view.cpp zoom_chart_view.h)
target_include_directories(implab_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(implab_ui PUBLIC implab_core Qt6::Widgets Qt6::Charts Qt6::Svg
  PRIVATE implab_warnings)
set_target_properties(implab_ui PROPERTIES AUTOMOC ON)
implab_unity_build(implab_ui)
# No LTO for the widgets: they call the core for what takes time (the simulation runs in core's
# SimRunner), so link-time inlining across them buys nothing, while their LTO form made the
# programs' LTO links longer. Measured from a cold cache: the GUI's link 37.5 s -> 21.7 s, the
# CLI's 38.0 s -> 28.6 s, the widgets' own compile about 5% shorter. The core keeps LTO.
set_target_properties(implab_ui PROPERTIES INTERPROCEDURAL_OPTIMIZATION_RELEASE OFF
  INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO OFF)
# The Qt and Eigen headers nearly every widget includes, compiled once per build instead of once per
# file: they are most of a widget's compile time (and CI builds the widgets three times).
set(IMPLAB_UI_COMMON_HEADERS
  <QWidget> <QLabel> <QVBoxLayout> <QHBoxLayout> <QPainter> <QString> <QDoubleSpinBox> <QCheckBox>
  <QPushButton> <QComboBox> <QLineEdit> <QFormLayout> <QFileDialog> <QtCharts/QChartView>
  <QtCharts/QChart> <QtCharts/QLineSeries> <QtCharts/QValueAxis> <Eigen/Core> <string> <vector>)
set(IMPLAB_UI_COMMON_HEADERS ${IMPLAB_UI_COMMON_HEADERS} PARENT_SCOPE)
target_precompile_headers(implab_ui PRIVATE ${IMPLAB_UI_COMMON_HEADERS})
