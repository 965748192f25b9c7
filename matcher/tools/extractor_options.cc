#include <map>
#include <string>

#include "commands.h"

namespace handpose::cli {

void AddExtractorOptions(CLI::App* cmd, ExtractorOptions* x) {
  static const std::map<std::string, ExtractionMethod> kMethods{
      {"statistical", ExtractionMethod::kStatistical}, {"hsv", ExtractionMethod::kHsv}};
  cmd->add_option("--extractor", x->method,
                  "hand extraction: statistical (background statistics, shadows, clutter) or "
                  "hsv (the paper's section 3.1)")
      ->transform(CLI::CheckedTransformer(kMethods, CLI::ignore_case))
      ->default_str("statistical");
  cmd->add_option("--strong-sigmas", x->strong_sigmas,
                  "statistical: colour distortion, in noise sd, that makes a pixel hand")
      ->capture_default_str();
  cmd->add_option("--weak-sigmas", x->weak_sigmas,
                  "statistical: colour distortion that makes a pixel hand next to the hand")
      ->capture_default_str();
  cmd->add_option("--hue-threshold", x->hue_threshold, "hsv: hue difference")
      ->capture_default_str();
  cmd->add_option("--saturation-threshold", x->saturation_threshold, "hsv: saturation difference")
      ->capture_default_str();
  cmd->add_option("--value-threshold", x->value_threshold, "hsv: brightness difference")
      ->capture_default_str();
  cmd->add_option("--opening", x->opening_size, "hsv: opening kernel size, pixels")
      ->capture_default_str();
}

}  // namespace handpose::cli
