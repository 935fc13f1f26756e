// skyray_compare_runs: two run folders of one dataset side by side (class
// agreement, mean 2D error per method). Library: ports/report/run_compare.hpp.
#include "ports/report/run_compare.hpp"

int main(int argc, char** argv) { return skyray::ports::run_compare_runs(argc, argv); }
