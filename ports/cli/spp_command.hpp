#pragma once

namespace skyray::cli {

/// `skyray spp <obs> <nav>... [options] --out solution.csv`; returns the exit status.
int run_spp(int argc, char** argv);

}  // namespace skyray::cli
