#include "handpose/matcher/view_plausibility.h"

#include <bit>

#include "handpose/core/error.h"
#include "handpose/features/hand_region.h"

namespace handpose {

const char* ViewCheckName(ViewCheck c) {
  switch (c) {
    case ViewCheck::kPlausible:
      return "plausible";
    case ViewCheck::kNoHand:
      return "no_hand";
    case ViewCheck::kTooSmall:
      return "too_small";
    case ViewCheck::kTooLarge:
      return "too_large";
    case ViewCheck::kFramesImage:
      return "frames_image";
    case ViewCheck::kNoBorder:
      return "no_border";
    case ViewCheck::kTooManyBorders:
      return "too_many_borders";
    case ViewCheck::kLightingChanged:
      return "lighting_changed";
    case ViewCheck::kNotSkin:
      return "not_skin";
  }
  return "unknown";
}

const char* ViewCheckDescription(ViewCheck c) {
  switch (c) {
    case ViewCheck::kPlausible:
      return "a hand";
    case ViewCheck::kNoHand:
      return "no hand in view";
    case ViewCheck::kTooSmall:
      return "only a speck in view";
    case ViewCheck::kTooLarge:
      return "the mask covers too much of the image (lens cap, glare or a lighting change?)";
    case ViewCheck::kFramesImage:
      return "the mask spans the whole image (lens cap, glare or a lighting change?)";
    case ViewCheck::kNoBorder:
      return "the shape floats inside the image: no forearm enters it";
    case ViewCheck::kTooManyBorders:
      return "the shape touches three or four image borders";
    case ViewCheck::kLightingChanged:
      return "the lighting changed since the background was taken (take it again)";
    case ViewCheck::kNotSkin:
      return "the shape does not have the colour of skin (an object?)";
  }
  return "unknown";
}

void PlausibilityOptions::Check() const {
  if (!(min_area_fraction >= 0 && min_area_fraction < max_area_fraction &&
        max_area_fraction <= 1)) {
    throw InputError("plausibility", "need 0 <= min area fraction < max area fraction <= 1");
  }
  if (!(max_box_fraction > 0 && max_box_fraction <= 1)) {
    throw InputError("plausibility", "the box fraction must be in (0, 1]");
  }
  if (max_border_sides < 1 || max_border_sides > 4) {
    throw InputError("plausibility", "border sides must be 1 to 4");
  }
  if (!(max_lighting_change > 1))
    throw InputError("plausibility", "the lighting change must be > 1");
  if (!(min_skin_fraction >= 0 && min_skin_fraction <= 1)) {
    throw InputError("plausibility", "the skin fraction must be in [0, 1]");
  }
}

ViewCheck CheckView(const HandFeatures& f, const ViewEvidence& evidence,
                    const PlausibilityOptions& o) {
  const double brightness_ratio = evidence.brightness_ratio;
  if (o.enabled && !(brightness_ratio <= o.max_lighting_change &&
                     brightness_ratio >= 1.0 / o.max_lighting_change)) {
    return ViewCheck::kLightingChanged;
  }
  if (f.status == FeatureStatus::kNoHand) return ViewCheck::kNoHand;
  if (!o.enabled) return f.ok() ? ViewCheck::kPlausible : ViewCheck::kTooSmall;
  const double image = static_cast<double>(f.image_size.area());
  const double fraction = f.component_area / image;
  if (fraction > o.max_area_fraction) return ViewCheck::kTooLarge;
  if (f.component_box.width >= o.max_box_fraction * f.image_size.width &&
      f.component_box.height >= o.max_box_fraction * f.image_size.height) {
    return ViewCheck::kFramesImage;
  }
  if (!f.ok() || fraction < o.min_area_fraction) return ViewCheck::kTooSmall;
  const int sides = std::popcount(static_cast<unsigned>(f.border_sides));
  if (sides > o.max_border_sides) return ViewCheck::kTooManyBorders;
  if (o.require_border && sides == 0) return ViewCheck::kNoBorder;
  if (evidence.skin_fraction < o.min_skin_fraction) return ViewCheck::kNotSkin;
  return ViewCheck::kPlausible;
}

}  // namespace handpose
