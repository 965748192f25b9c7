// Test helper: a video's frames (or one image) in the pixel formats and sizes
// users' cameras and tools produce, to feed handmatch what it must accept.
//   convert_frames IN.avi OUTDIR --type bgr8|gray8|bgra8|bgr16 [--scale S] [--first N]
//     writes OUTDIR/0000.png, 0001.png, ... (numbered from --first)
//   convert_frames IN.png OUT.png --type ...   (one image)
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

namespace {

cv::Mat Convert(const cv::Mat& bgr, const std::string& type, double scale) {
  cv::Mat out = bgr;
  if (scale != 1) cv::resize(bgr, out, {}, scale, scale, cv::INTER_NEAREST);
  cv::Mat converted;
  if (type == "gray8") {
    cv::cvtColor(out, converted, cv::COLOR_BGR2GRAY);
  } else if (type == "bgra8") {
    cv::cvtColor(out, converted, cv::COLOR_BGR2BGRA);
  } else if (type == "bgr16") {
    out.convertTo(converted, CV_16UC3, 257.0);  // exactly back to 8 bits by 1/257
  } else {
    converted = out;
  }
  return converted;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"convert_frames"};
  std::string in, out, type = "bgr8";
  double scale = 1;
  int first = 0;
  app.add_option("in", in)->required();
  app.add_option("out", out)->required();
  app.add_option("--type", type)->check(CLI::IsMember({"bgr8", "gray8", "bgra8", "bgr16"}));
  app.add_option("--scale", scale);
  app.add_option("--first", first);
  CLI11_PARSE(app, argc, argv);
  if (in.size() > 4 && in.substr(in.size() - 4) == ".png") {
    return cv::imwrite(out, Convert(cv::imread(in, cv::IMREAD_COLOR), type, scale)) ? 0 : 1;
  }
  std::filesystem::create_directories(out);
  cv::VideoCapture capture(in, cv::CAP_FFMPEG);
  cv::Mat frame;
  int n = first;
  while (capture.read(frame)) {
    char name[64];
    std::snprintf(name, sizeof name, "/%04d.png", n++);
    if (!cv::imwrite(out + name, Convert(frame, type, scale))) return 1;
  }
  std::printf("%d frames\n", n - first);
  return n > first ? 0 : 1;
}
