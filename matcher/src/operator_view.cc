#include "handpose/matcher/operator_view.h"

#include <opencv2/imgproc.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <string>
#include <vector>

#include "handpose/core/error.h"
#include "handpose/hand/fingers.h"

namespace handpose {
namespace {

constexpr int kStatusHeight = 24;  // view pixels
constexpr int kSideWidth = 320;    // the angles' and the robot's column
constexpr int kAngleRow = 20;      // one bar
constexpr int kRobotHeight = 250;  // the robot's part of the side column
// The side column's height: a caption, the 21 bars, the robot.
constexpr int kSideHeight = 24 + kNumDofs * kAngleRow + 8 + kRobotHeight;
const cv::Scalar kInk(235, 235, 235), kDim(130, 130, 130), kPanel(40, 40, 40);
const cv::Scalar kOutline(0, 255, 0), kSilhouette(90, 110, 140), kWarn(0, 200, 255);
// One colour per finger (thumb to little), the wrist's bones white: BGR.
const std::array<cv::Scalar, kNumFingers> kFingerColours = {
    cv::Scalar(60, 60, 255), cv::Scalar(60, 200, 255), cv::Scalar(80, 255, 80),
    cv::Scalar(255, 200, 60), cv::Scalar(255, 80, 200)};

void Text(cv::Mat* image, const std::string& text, cv::Point at, const cv::Scalar& colour,
          double size = 0.42) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 1, cv::LINE_AA);
}

// A pixel of a camera image (pixel-centre coordinates) in a panel `scale` times larger.
cv::Point ToPanel(double x, double y, double scale, const cv::Rect& panel) {
  return {panel.x + cvRound((x + 0.5) * scale - 0.5), panel.y + cvRound((y + 0.5) * scale - 0.5)};
}

// The affine map from camera pixels to a panel of `panel` size that shows
// the box of `points` (grown by a third: the joints lie inside the skin)
// whole and centred, at one scale both ways. Not rounded to pixels: a
// mirrored camera's picture is the mirror image.
cv::Matx23d ZoomToHand(const std::vector<cv::Point2f>& points, cv::Size panel) {
  cv::Point2f lo = points[0], hi = points[0];
  for (const cv::Point2f& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const cv::Rect2d box(lo, hi);
  if (box.empty()) return {1, 0, 0, 0, 1, 0};
  const double margin = 0.33 * std::max(box.width, box.height);
  const double s =
      std::min(panel.width / (box.width + 2 * margin), panel.height / (box.height + 2 * margin));
  const double cx = box.x + box.width / 2.0, cy = box.y + box.height / 2.0;
  // About the panel's centre in pixel-centre coordinates, so that mirror images stay mirrored.
  return {s, 0, (panel.width - 1) / 2.0 - s * cx, 0, s, (panel.height - 1) / 2.0 - s * cy};
}

}  // namespace

void OperatorViewOptions::Check() const {
  if (!(scale >= 0.5 && scale <= 4)) {
    throw InputError("--view-scale", fmt::format("{} is outside [0.5, 4]", scale));
  }
}

OperatorView::OperatorView(const OperatorViewOptions& options, const HandModel& model,
                           const CameraRig& rig, const std::array<bool, 2>& mirror)
    : o_(options), model_(model), rig_(rig), mirror_(mirror) {
  o_.Check();
  const PinholeCamera& c = rig_.cameras[0];
  panel_ = {cvRound(c.width * o_.scale), cvRound(c.height * o_.scale)};
  for (int cam = 0; cam < 2; ++cam) {
    frame_panels_[cam] = {cam * panel_.width, kStatusHeight, panel_.width, panel_.height};
    estimate_panels_[cam] = frame_panels_[cam] + cv::Point(0, panel_.height);
  }
  const int side_x = 2 * panel_.width;
  // Small panels leave the side column taller than the cameras' two rows.
  const int height = kStatusHeight + std::max(2 * panel_.height, kSideHeight);
  status_ = {0, 0, side_x + kSideWidth, kStatusHeight};
  robot_ = {side_x, height - kRobotHeight, kSideWidth, kRobotHeight};
  angles_ = {side_x, kStatusHeight, kSideWidth, robot_.y - kStatusHeight};
  picture_.create(height, side_x + kSideWidth, CV_8UC3);
}

const cv::Mat& OperatorView::Compose(const FrameResult& r, double pairs_per_second) {
  picture_.setTo(cv::Scalar(20, 20, 20));
  for (int cam = 0; cam < 2; ++cam) {
    DrawCamera(r, cam, frame_panels_[cam]);
    DrawEstimate(r, cam, estimate_panels_[cam]);
  }
  DrawAngles(r, angles_);
  DrawRobot(r, robot_);
  DrawStatus(r, pairs_per_second, status_);
  return picture_;
}

void OperatorView::DrawCamera(const FrameResult& r, int cam, const cv::Rect& panel) {
  cv::Mat area = picture_(panel);
  const StereoFrame& in = *r.input;
  if (!in.usable || in.images[cam].empty()) {
    area.setTo(kPanel);
    Text(&picture_, fmt::format("camera {}: {}", cam, in.problem), panel.tl() + cv::Point(8, 20),
         kWarn);
    return;
  }
  cv::resize(in.images[cam], area, panel.size(), 0, 0, cv::INTER_LINEAR);
  if (r.masks != nullptr && !(*r.masks)[cam].empty()) {
    // The outline as extraction found it, whatever the estimate made of it.
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours((*r.masks)[cam], contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
    const double s = static_cast<double>(panel.width) / in.images[cam].cols;
    for (auto& contour : contours) {
      for (cv::Point& p : contour) p = ToPanel(p.x, p.y, s, panel);
    }
    cv::polylines(picture_, contours, true, kOutline, 2, cv::LINE_AA);
  }
  Text(&picture_, fmt::format("camera {}{}", cam, mirror_[cam] ? " (mirrored)" : ""),
       panel.tl() + cv::Point(6, 16), kInk);
}

void OperatorView::DrawEstimate(const FrameResult& r, int cam, const cv::Rect& panel) {
  cv::Mat area = picture_(panel);
  area.setTo(kPanel);
  const Estimate& e = r.estimate;
  if (!e.hand) {
    Text(&picture_, "no hand", panel.tl() + cv::Point(8, 20), kWarn, 0.5);
    Text(&picture_, e.note.substr(0, 60), panel.tl() + cv::Point(8, 42), kDim, 0.38);
    return;
  }
  // The database holds right hands (a left one is a mirrored camera), so the
  // estimate is drawn as a right hand seen by the database's camera, flipped
  // as the live camera sees it.
  const PinholeCamera& camera = rig_.cameras[cam];
  const auto joints = model_.JointPositions(e.pose, Handedness::kRight);
  std::vector<cv::Point2f> pixels(kNumMeshJoints);
  for (int j = 0; j < kNumMeshJoints; ++j) {
    const Eigen::Vector2d p = camera.Project(joints[j]);
    pixels[j] = cv::Point2f(mirror_[cam] ? camera.width - 1 - p.x() : p.x(), p.y());
  }
  // Zoomed to the hand (its joints' box and a margin), the forearm cut off.
  const cv::Matx23d to_panel = ZoomToHand(pixels, panel.size());
  // The silhouette rendered near the panel's scale (k times the camera's
  // pixels), so that its edge is not a staircase.
  const int k = std::clamp(cvRound(to_panel(0, 0)), 1, 4);
  model_.Pose(e.pose, Handedness::kRight, &posed_);
  rasterizer_.Render(posed_, Scaled(camera, k), &silhouette_);
  if (mirror_[cam]) cv::flip(silhouette_, silhouette_, 1);
  // Pixel x of the k-times render is camera pixel (x + 0.5) / k - 0.5.
  const double s = to_panel(0, 0), shift = s * (0.5 / k - 0.5);
  const cv::Matx23d from_render(s / k, 0, to_panel(0, 2) + shift, 0, s / k, to_panel(1, 2) + shift);
  cv::warpAffine(silhouette_, scaled_, from_render, panel.size(), cv::INTER_LINEAR);
  area.setTo(kSilhouette, scaled_ > 127);
  std::array<cv::Point, kNumMeshJoints> at;
  for (int j = 0; j < kNumMeshJoints; ++j) {
    const cv::Vec2d q = to_panel * cv::Vec3d(pixels[j].x, pixels[j].y, 1);
    at[j] = panel.tl() + cv::Point(cvRound(q[0]), cvRound(q[1]));
  }
  for (int f = 0; f < kNumFingers; ++f) {
    const Finger finger = static_cast<Finger>(f);
    cv::line(picture_, at[0], at[BaseJoint(finger)], kInk, 1, cv::LINE_AA);
    for (int j = BaseJoint(finger); j < TipJoint(finger); ++j) {
      cv::line(picture_, at[j], at[j + 1], kFingerColours[f], 2, cv::LINE_AA);
    }
  }
  for (const cv::Point& p : at) cv::circle(picture_, p, 2, kInk, cv::FILLED, cv::LINE_AA);
  Text(&picture_, fmt::format("estimate as camera {} sees it", cam), panel.tl() + cv::Point(6, 16),
       kInk);
}

void OperatorView::DrawAngles(const FrameResult& r, const cv::Rect& area) {
  const Estimate& e = r.estimate;
  Text(&picture_, e.hand ? "angles (degrees)" : "angles: no estimate", area.tl() + cv::Point(8, 16),
       e.hand ? kInk : kDim);
  const int name_width = 130, bar_width = 130;
  for (int d = 0; d < kNumDofs; ++d) {
    const DofInfo& info = DofTable()[d];
    const int y = area.y + 24 + d * kAngleRow;
    Text(&picture_, info.name, {area.x + 8, y + 14}, kDim, 0.36);
    const cv::Rect bar(area.x + name_width, y + 4, bar_width, kAngleRow - 8);
    cv::rectangle(picture_, bar, kPanel, cv::FILLED);
    const auto x_of = [&](double deg) {
      const double t = (deg - info.min_deg) / (info.max_deg - info.min_deg);
      return bar.x + cvRound(std::clamp(t, 0.0, 1.0) * (bar.width - 1));
    };
    const int zero = x_of(0);
    cv::line(picture_, {zero, bar.y - 2}, {zero, bar.br().y + 1}, kDim);
    if (!e.hand) continue;
    const double value = e.pose.deg[d];
    const int x = x_of(value);
    cv::rectangle(picture_, cv::Point(std::min(zero, x), bar.y + 2),
                  cv::Point(std::max(zero, x), bar.br().y - 3), kOutline, cv::FILLED);
    Text(&picture_, fmt::format("{:6.1f}", value), {bar.br().x + 6, y + 14}, kInk, 0.36);
  }
}

void OperatorView::DrawRobot(const FrameResult& r, const cv::Rect& area) {
  cv::line(picture_, area.tl(), {area.br().x, area.y}, kPanel);
  if (!r.robot) {
    Text(&picture_, "robot: none (--robot)", area.tl() + cv::Point(8, 20), kDim);
    return;
  }
  const RobotFrame& f = *r.robot;
  Text(&picture_,
       fmt::format("robot: {}{}", SafetyStateName(f.command.state),
                   f.command.limited ? ", speed-limited" : ""),
       area.tl() + cv::Point(8, 20), f.command.state == SafetyState::kTracking ? kOutline : kWarn);
  Text(&picture_, "motor    target     sent   read back", area.tl() + cv::Point(8, 46), kDim, 0.38);
  static constexpr std::array<const char*, kBarrettMotors> kNames = {"F1", "F2", "F3", "spread"};
  for (int m = 0; m < kBarrettMotors; ++m) {
    const std::string back = f.read_back ? fmt::format("{:7d}", (*f.read_back)[m]) : "      -";
    Text(&picture_,
         fmt::format("{:<6} {:8d} {:8d}   {}", kNames[m], f.mapped.counts[m], f.command.counts[m],
                     back),
         area.tl() + cv::Point(8, 68 + 20 * m), kInk, 0.38);
  }
}

void OperatorView::DrawStatus(const FrameResult& r, double pairs_per_second, const cv::Rect& area) {
  const Estimate& e = r.estimate;
  const std::string what =
      e.hand ? fmt::format("hand, confidence {:.2f}, camera {} first", e.confidence, e.camera)
             : fmt::format("no hand: {}", e.note.substr(0, 70));
  Text(&picture_,
       fmt::format("frame {}  t {:.2f} s  {}   |  {:.0f} pairs/s, pipeline {:.1f} ms",
                   r.input->index, r.input->time_s, what, pairs_per_second, r.latency_us / 1000),
       area.tl() + cv::Point(8, 17), e.hand ? kInk : kWarn);
}

}  // namespace handpose
