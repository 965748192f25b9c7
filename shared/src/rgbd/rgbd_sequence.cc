#include "handpose/rgbd/rgbd_sequence.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <sstream>

#include "handpose/core/error.h"
#include "handpose/core/image_io.h"
#include "handpose/core/text_file.h"

namespace handpose {

void RgbdIntrinsics::Check(const std::string& source) const {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw InputError(source, fmt::format("image size {}x{} is out of range", width, height));
  if (!(fx > 0) || !(fy > 0) || !(cx >= 0 && cx < width) || !(cy >= 0 && cy < height))
    throw InputError(source, "the focal lengths must be positive, the principal point inside");
  if (!(depth_units_per_m > 0) || !(fps > 0))
    throw InputError(source, "depth_units_per_m and fps must be positive");
}

RgbdSequence RgbdSequence::Open(const std::string& dir) {
  RgbdSequence s;
  s.dir_ = dir;
  const std::string meta_path = dir + "/rgbd.json";
  if (!std::filesystem::is_directory(dir)) throw InputError(dir, "no such RGB-D folder");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadTextFile(meta_path, "RGB-D description"));
    if (j.value("format", "") != "handpose-rgbd")
      throw InputError(meta_path,
                       "not a handpose-rgbd description (\"format\" is missing or other)");
    const int version = j.at("version").get<int>();
    if (version != kRgbdFormatVersion)
      throw InputError(meta_path, fmt::format("format version {} (this build reads {})", version,
                                              kRgbdFormatVersion));
    RgbdIntrinsics& k = s.intrinsics_;
    k.width = j.at("width").get<int>();
    k.height = j.at("height").get<int>();
    k.fx = j.at("fx").get<double>();
    k.fy = j.at("fy").get<double>();
    k.cx = j.at("cx").get<double>();
    k.cy = j.at("cy").get<double>();
    k.depth_units_per_m = j.value("depth_units_per_m", 1000.0);
    k.fps = j.value("fps", 30.0);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(meta_path, fmt::format("malformed: {}", e.what()));
  }
  s.intrinsics_.Check(meta_path);

  const std::string list_path = dir + "/associations.txt";
  std::istringstream lines(ReadTextFile(list_path, "RGB-D frame list"));
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Entry e;
    double depth_time = 0;
    if (!(fields >> e.time_s >> e.rgb >> depth_time >> e.depth))
      throw InputError(fmt::format("{}:{}", list_path, n),
                       "expected \"TIME rgb/FILE.png TIME depth/FILE.png\"");
    s.entries_.push_back(std::move(e));
  }
  if (s.entries_.empty()) throw InputError(list_path, "lists no frames");
  return s;
}

RgbdFrame RgbdSequence::Read(size_t i) const {
  HANDPOSE_CHECK(i < entries_.size());
  const Entry& e = entries_[i];
  RgbdFrame f;
  f.index = static_cast<long long>(i);
  f.time_s = e.time_s;
  const std::string rgb_path = dir_ + "/" + e.rgb, depth_path = dir_ + "/" + e.depth;
  f.bgr = ToBgr8(ReadImage(rgb_path, cv::IMREAD_UNCHANGED), rgb_path);
  f.depth = ReadImage(depth_path, cv::IMREAD_UNCHANGED);
  if (f.depth.type() != CV_16UC1)
    throw InputError(depth_path, "a depth image must be one 16-bit channel");
  const cv::Size size(intrinsics_.width, intrinsics_.height);
  for (const auto& [image, path] : {std::pair{&f.bgr, rgb_path}, std::pair{&f.depth, depth_path}}) {
    if (image->size() != size)
      throw InputError(path, fmt::format("is {}x{}, rgbd.json says {}x{}", image->cols, image->rows,
                                         size.width, size.height));
  }
  return f;
}

RgbdSequenceWriter::RgbdSequenceWriter(const std::string& dir, const RgbdIntrinsics& k)
    : dir_(dir), intrinsics_(k) {
  k.Check("RGB-D writer");
  for (const char* sub : {"rgb", "depth"}) {
    std::error_code ec;
    std::filesystem::create_directories(dir + "/" + sub, ec);
    if (ec) throw InputError(dir + "/" + sub, "cannot create the folder: " + ec.message());
  }
  nlohmann::ordered_json j = {{"format", "handpose-rgbd"},
                              {"version", kRgbdFormatVersion},
                              {"width", k.width},
                              {"height", k.height},
                              {"fx", k.fx},
                              {"fy", k.fy},
                              {"cx", k.cx},
                              {"cy", k.cy},
                              {"depth_units_per_m", k.depth_units_per_m},
                              {"fps", k.fps}};
  WriteTextFile(dir + "/rgbd.json", j.dump(2) + "\n");
  associations_ = "# time rgb time depth (TUM RGB-D association format)\n";
}

void RgbdSequenceWriter::Write(const RgbdFrame& f) {
  HANDPOSE_CHECK(f.bgr.type() == CV_8UC3 && f.depth.type() == CV_16UC1);
  const std::string rgb = fmt::format("rgb/{:06d}.png", f.index);
  const std::string depth = fmt::format("depth/{:06d}.png", f.index);
  WriteImage(dir_ + "/" + rgb, f.bgr);
  WriteImage(dir_ + "/" + depth, f.depth);
  associations_ += fmt::format("{:.6f} {} {:.6f} {}\n", f.time_s, rgb, f.time_s, depth);
}

void RgbdSequenceWriter::Finish() { WriteTextFile(dir_ + "/associations.txt", associations_); }

}  // namespace handpose
