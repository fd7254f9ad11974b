# Units of the host tools' libraries (host only).
if(FIDPOSE_CORE_ONLY)
  return()
endif()
fidpose_add_test(NAME test_tools HOST SOURCES test_svg_plot.cpp test_report_tables.cpp test_eval_report.cpp
  LIBS fidpose_tool_eval fidpose::metrology)
