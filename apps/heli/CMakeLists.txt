# The `heli` command line: one executable linking the libraries; the commands of each
# library live in their own directory and register themselves (commands.h).
add_executable(heli
  main.cc
  plots.cc
  simulation/campaign_command.cc
  simulation/derivatives_command.cc
  simulation/excitation_command.cc
  simulation/gust_sweep_command.cc
  simulation/model_info_command.cc
  simulation/options_command.cc
  simulation/register.cc
  simulation/run_summary.cc
  simulation/sim_command.cc
  simulation/trim_command.cc
  simulation/tune_command.cc
  identification/check_log_command.cc
  identification/cli_support.cc
  identification/freq_fit_command.cc
  identification/freq_response_command.cc
  identification/identify_command.cc
  identification/log_info_command.cc
  identification/register.cc
  identification/replay_command.cc
  identification/validate_command.cc)
target_link_libraries(heli PRIVATE heli_runtime heli_campaign heli_identification CLI11::CLI11
  nlohmann_json::nlohmann_json Threads::Threads)
if(TARGET heli_campaign_mpi)
  target_link_libraries(heli PRIVATE heli_campaign_mpi)
endif()
heli_warnings(heli)
# The command line parses options and calls the libraries, which carry the -O3 code; its
# own translation units are dominated by compiling the header-only CLI11 (about 16 s each
# at -O3, 9.5 s at -O1, measured), so they are optimised less.
target_compile_options(heli PRIVATE $<$<CONFIG:Release>:-O1>)
target_compile_definitions(heli PRIVATE HELI_PLOT_PYTHON="${HELI_PLOT_PYTHON}")
heli_sanitize_fast_compile(heli)
