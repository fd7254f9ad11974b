# SPDX-License-Identifier: Apache-2.0
# Units of the host tools' libraries (host only).
if(FIDPOSE_CORE_ONLY)
  return()
endif()
fidpose_add_test(NAME test_tools HOST SOURCES test_svg_plot.cpp test_report_tables.cpp test_eval_report.cpp
  test_json_value.cpp test_output_dir.cpp
  LIBS fidpose_tool_eval fidpose::metrology)
# The node's poses from LCM logs and live: `fidpose eval --lcm-log` and `fidpose monitor`.
fidpose_add_test(NAME test_tools_lcm HOST SOURCES test_lcm_log.cpp test_monitor_session.cpp
  LIBS fidpose_tool_eval fidpose_tool_monitor fidpose::metrology)
if(TARGET test_tools_lcm)
endif()
