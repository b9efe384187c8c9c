// lcsn by-example fitting: the HTML report of `lcsn fit --report DIR` (docs/by-example.md, "Reading the
// report"). A self-contained folder: index.html and PNG images (example, structure image, fitted kernels,
// reconstruction, synthesis, the two spectra, the per-block PSNR heat map), plus the metric table.
#pragma once

#include <string>

#include "lcsn/fit/fit.hpp"
#include "lcsn/fit/metrics.hpp"
#include "lcsn/render.hpp"

namespace lcsn::fit {

struct ReportInput {
    const FitResult* fit = nullptr;
    const Image* synthesis = nullptr;        // same size as the (cropped) example; grey or RGB
    Metrics metrics;                         // example vs synthesis
    StructureMetrics structure;              // example vs synthesis, with its baselines
    const Plane* random_phase = nullptr;     // the example's random-phase version (same size)
    std::string image_path;                  // as given on the command line
    std::vector<std::string> asset_paths;
};

// Writes the report into a new temporary folder beside `dir` and returns its path; nothing is put at
// `dir` yet. Throws FitError (removing the temporary folder) when it cannot be written.
std::string write_report_staged(const std::string& dir, const ReportInput& in);

// Checks up front that `dir` can be (re)placed: absent, an empty folder, or an earlier lcsn report
// (its index.html carries the lcsn marker); and that its parent folder is writable. FitError otherwise.
void check_report_target(const std::string& dir);

// Moves a staged report into place (replacing an earlier report at `dir`). FitError on failure.
void commit_report(const std::string& staged, const std::string& dir);

// Removes a staged folder (best effort).
void discard_staged(const std::string& staged);

}  // namespace lcsn::fit
