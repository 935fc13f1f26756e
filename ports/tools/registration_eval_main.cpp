// skyray_registration_eval: accuracy of the built-in registration on simulated
// drives (docs/registration.md). Library: ports/report/registration_eval.hpp.
#include "ports/report/registration_eval.hpp"

int main(int argc, char** argv) { return skyray::ports::run_registration_eval(argc, argv); }
