#pragma once
// The comparison's runs as IOHprofiler data, the format IOHanalyzer imports (its data-format
// page: IOHanalyzer's inst/shiny-server/markdown/dataformat.md, "Supported Data Format",
// https://rdrr.io/cran/IOHanalyzer/f/inst/shiny-server/markdown/dataformat.md):
//   <algorithm>/IOHprofiler_f<F>_i1.info              meta-data, one 3-line block per dimension
//   <algorithm>/data_f<F>/IOHprofiler_f<F>_DIM<D>_i1.dat  raw data, one block per run
// One function per (objective, media instance): F = objective * instances + instance + 1;
// one algorithm (folder, algId) per optimizer label; the runs of a function are its seeds
// (all IOH instance 1: the medium instance is part of the function). f(x) is the objective's
// value (tortuosity), maximised (maximization = "T" in the header, as IOHexperimenter writes it).
#include <string>
#include <vector>

#include "experiments/compare/compare.hpp"
#include "experiments/compare/compare_config.hpp"

namespace droptort {

struct IohFile {
    std::string path;  // relative to the IOH folder
    std::string text;
};

// Every file of the IOH folder (the .info and .dat files and functions.csv, the map from
// funcId to objective and instance). results are indexed by run id, as compare_outputs takes them.
std::vector<IohFile> ioh_files(const CompareConfig& c, const std::vector<RunResult>& results);

}  // namespace droptort
