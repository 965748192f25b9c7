// Is a camera's mask a hand at all? A failed camera (lens cap, glare, a sudden
// lighting change, noise) makes a mask too, and the features of any blob find
// some database entry. These gates, on the largest component before the search,
// say "no hand" instead: a hand with its forearm covers a bounded part of the
// image, does not fill or frame it, and enters across one border (or a corner).
// The bounds are calibrated on test sets by bench_confidence (docs/matcher.md).
#pragma once

#include "handpose/features/hand_features.h"

namespace handpose {

enum class ViewCheck : uint8_t {
  kPlausible = 0,
  kNoHand,           // nothing (or too little) in the mask
  kTooSmall,         // the component is a speck
  kTooLarge,         // the component covers too much of the image
  kFramesImage,      // its bounding box spans (nearly) the whole image
  kNoBorder,         // it floats inside the image: no forearm enters
  kTooManyBorders,   // it touches three or four borders
  kLightingChanged,  // the frame is much darker or brighter than the background
  kNotSkin           // too little of the mask has the colour of skin (an object)
};
const char* ViewCheckName(ViewCheck c);         // e.g. "too_large"
const char* ViewCheckDescription(ViewCheck c);  // a phrase for the output's note

struct PlausibilityOptions {
  double min_area_fraction = 0.004;  // component area / image area
  double max_area_fraction = 0.45;
  double max_box_fraction = 0.97;  // box width and height / image's, both above: frames it
  bool require_border = true;      // the forearm must cross a border
  int max_border_sides = 2;        // one border, or two at a corner
  // The background no longer fits when the frame, away from the mask, is this
  // many times darker or brighter than it (1.3: 23% darker or 30% brighter).
  double max_lighting_change = 1.3;
  // At least this share of the mask must be skin-coloured (skin_colour.h): a
  // sleeve may cover much of the forearm, an object has no skin at all.
  double min_skin_fraction = 0.3;
  bool enabled = true;  // false: every mask with a hand component passes
  void Check() const;   // throws InputError
};

// What the frame says of a view beyond its mask's shape.
struct ViewEvidence {
  double brightness_ratio = 1;  // the frame over the background, away from the mask
  double skin_fraction = 1;     // the mask's share of skin colour (1 for a mask alone)
};

// The gate of one view: its features (FeatureExtractor) and the frame's evidence.
ViewCheck CheckView(const HandFeatures& features, const ViewEvidence& evidence,
                    const PlausibilityOptions& options);

}  // namespace handpose
