#include "handpose/rig/camera_rig.h"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "handpose/core/error.h"
#include "handpose/core/text_file.h"

namespace handpose {

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p_hand) const {
  const Eigen::Vector3d p = camera_from_hand * p_hand;
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Isometry3d PinholeCamera::LookAt(const Eigen::Vector3d& position,
                                        const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - position).normalized();  // forward
  const Eigen::Vector3d x = z.cross(up).normalized();          // right (image x)
  const Eigen::Vector3d y = z.cross(x);                        // down (image y)
  Eigen::Isometry3d camera_from_hand = Eigen::Isometry3d::Identity();
  camera_from_hand.linear().row(0) = x;
  camera_from_hand.linear().row(1) = y;
  camera_from_hand.linear().row(2) = z;
  camera_from_hand.translation() = -(camera_from_hand.linear() * position);
  return camera_from_hand;
}

PinholeCamera Scaled(const PinholeCamera& camera, double scale) {
  PinholeCamera c = camera;
  c.width = std::max(1, static_cast<int>(std::lround(camera.width * scale)));
  c.height = std::max(1, static_cast<int>(std::lround(camera.height * scale)));
  // Pixel centres sit at integer coordinates: the image's corner is at -0.5.
  c.fx = camera.fx * scale;
  c.fy = camera.fy * scale;
  c.cx = (camera.cx + 0.5) * scale - 0.5;
  c.cy = (camera.cy + 0.5) * scale - 0.5;
  return c;
}

namespace {

Eigen::Vector3d ReadVector(const YAML::Node& node, const std::string& what,
                           const std::string& source) {
  if (!node || !node.IsSequence() || node.size() != 3) {
    throw InputError(source, fmt::format("{} must be a list of 3 numbers", what));
  }
  return {node[0].as<double>(), node[1].as<double>(), node[2].as<double>()};
}

}  // namespace

CameraRig CameraRig::Parse(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, fmt::format("line {}: {}", e.mark.line + 1, e.msg));
  }
  if (root["version"] &&
      (root["version"].as<std::string>() != "1" && root["version"].as<std::string>() != "2")) {
    throw InputError(source, fmt::format("rig version {} is not one this program reads (1, 2)",
                                         root["version"].as<std::string>()));
  }
  const YAML::Node cams = root["cameras"];
  if (!cams || !cams.IsSequence() || cams.size() != kNumCameras) {
    throw InputError(source, "a rig needs a 'cameras' list of exactly 2 cameras");
  }
  CameraRig rig;
  for (int i = 0; i < kNumCameras; ++i) {
    const YAML::Node c = cams[i];
    const std::string where = fmt::format("camera {} (line {})", i, c.Mark().line + 1);
    try {
      PinholeCamera& cam = rig.cameras[i];
      cam.name = c["name"] ? c["name"].as<std::string>() : fmt::format("camera{}", i);
      cam.width = c["width"].as<int>();
      cam.height = c["height"].as<int>();
      cam.fx = c["fx"].as<double>();
      cam.fy = c["fy"].as<double>();
      cam.cx = c["cx"].as<double>();
      cam.cy = c["cy"].as<double>();
      if (cam.width < 16 || cam.height < 16 || cam.width > 8192 || cam.height > 8192) {
        throw InputError(source, fmt::format("{}: image size {}x{} is out of range", where,
                                             cam.width, cam.height));
      }
      if (!(cam.fx > 0 && cam.fy > 0)) {
        throw InputError(source, fmt::format("{}: focal lengths must be positive", where));
      }
      if (const YAML::Node d = c["distortion"]) {
        if (!d.IsSequence() || d.size() != cam.distortion.size()) {
          throw InputError(source, fmt::format("{}: distortion must be 5 numbers (k1, k2, p1, "
                                               "p2, k3)",
                                               where));
        }
        for (size_t k = 0; k < cam.distortion.size(); ++k) {
          cam.distortion[k] = d[k].as<double>();
          if (!std::isfinite(cam.distortion[k]) || std::abs(cam.distortion[k]) > 100) {
            throw InputError(source, fmt::format("{}: distortion is out of range", where));
          }
        }
      }
      if (c["rotation"]) {
        // Canonical form: row-major camera_from_hand rotation and translation.
        const YAML::Node r = c["rotation"];
        if (!r.IsSequence() || r.size() != 9) {
          throw InputError(source, fmt::format("{}: rotation must be 9 numbers", where));
        }
        Eigen::Matrix3d m;
        for (int k = 0; k < 9; ++k) m(k / 3, k % 3) = r[k].as<double>();
        if ((m * m.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
            m.determinant() < 0) {
          throw InputError(source, fmt::format("{}: rotation is not a rotation matrix", where));
        }
        cam.camera_from_hand.linear() = m;
        cam.camera_from_hand.translation() =
            ReadVector(c["translation"], where + " translation", source);
      } else {
        const Eigen::Vector3d position = ReadVector(c["position"], where + " position", source);
        const Eigen::Vector3d target = ReadVector(c["look_at"], where + " look_at", source);
        const Eigen::Vector3d up = ReadVector(c["up"], where + " up", source);
        if ((target - position).norm() < 1e-6 ||
            (target - position).normalized().cross(up.normalized()).norm() < 1e-3) {
          throw InputError(
              source,
              fmt::format("{}: look_at must differ from position and not be along up", where));
        }
        cam.camera_from_hand = PinholeCamera::LookAt(position, target, up);
      }
    } catch (const YAML::Exception& e) {
      throw InputError(source, fmt::format("{}: {}", where, e.msg));
    }
  }
  if (rig.cameras[0].width != rig.cameras[1].width ||
      rig.cameras[0].height != rig.cameras[1].height) {
    throw InputError(source, "both cameras must have the same image size");
  }
  return rig;
}

CameraRig CameraRig::Load(const std::string& path) {
  return Parse(ReadTextFile(path, "rig"), path);
}

std::string CameraRig::ToYaml() const {
  std::string out = "format: handpose-rig\nversion: 2\ncameras:\n";
  for (const PinholeCamera& c : cameras) {
    const Eigen::Matrix3d& r = c.camera_from_hand.linear();
    const Eigen::Vector3d& t = c.camera_from_hand.translation();
    out += fmt::format("  - name: {}\n    width: {}\n    height: {}\n", c.name, c.width, c.height);
    out += fmt::format("    fx: {:.17g}\n    fy: {:.17g}\n    cx: {:.17g}\n    cy: {:.17g}\n", c.fx,
                       c.fy, c.cx, c.cy);
    out += fmt::format(
        "    rotation: [{:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, "
        "{:.17g}]\n",
        r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
    out += fmt::format("    translation: [{:.17g}, {:.17g}, {:.17g}]\n", t.x(), t.y(), t.z());
    const auto& d = c.distortion;
    out += fmt::format("    distortion: [{:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}]\n", d[0],
                       d[1], d[2], d[3], d[4]);
  }
  return out;
}

}  // namespace handpose
