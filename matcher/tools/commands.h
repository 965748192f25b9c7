// The handmatch subcommands: each registers its options on the app and runs when chosen.
#pragma once

#include "handpose/core/cli_main.h"
#include "handpose/matcher/hand_extractor.h"
#include "handpose/matcher/pose_estimator.h"
#include "handpose/matcher/pose_search.h"

namespace handpose::cli {
Action AddRunCommand(CLI::App& app);
Action AddEvalFileCommand(CLI::App& app);
Action AddEvalCommand(CLI::App& app);
Action AddCalibrateCommand(CLI::App& app);
#ifdef HANDPOSE_WITH_RGBD
Action AddRgbdCommand(CLI::App& app);
Action AddRgbdEvalCommand(CLI::App& app);
#endif
// --extractor and its thresholds, for every command that extracts hands.
void AddExtractorOptions(CLI::App* cmd, ExtractorOptions* options);
// --search, --ef and --k, for every command that searches the database.
void AddSearchOptions(CLI::App* cmd, SearchOptions* options);
// --regression and its settings: how the nearest entries make the result.
void AddResultOptions(CLI::App* cmd, EstimatorOptions* options);
// --prior-weight, --min-cutoff and --beta: what the estimate takes from earlier frames.
void AddTimeOptions(CLI::App* cmd, EstimatorOptions* options);
// --refine and its settings.
void AddRefineOptions(CLI::App* cmd, RefineOptions* options);

}  // namespace handpose::cli
