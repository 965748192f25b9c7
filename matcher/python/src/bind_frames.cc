// handpose.FrameSource (the streams handmatch run reads), handpose.features (the
// feature step of renders and frames alike) and handpose.read_ground_truth.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "handpose/eval/error_report.h"
#include "handpose/features/feature_extractor.h"
#include "handpose/matcher/frame_source.h"
#include "numpy_image.h"

namespace py = pybind11;

namespace handpose::python {
namespace {

py::dict FeaturesDict(const HandFeatures& f) {
  py::dict d;
  d["status"] = FeatureStatusName(f.status);
  d["proportions"] = py::array_t<float>(kNumProportions, f.proportions.data());
  d["cells"] = py::array_t<float>(kNumCells, f.cells.data());
  d["component_area"] = f.component_area;
  d["hand_area"] = f.hand_area;
  d["forearm_found"] = f.forearm_found;
  d["inclination_deg"] = f.inclination_deg;
  d["reference_point"] = py::make_tuple(f.reference_point.x, f.reference_point.y);
  d["reference_radius"] = f.reference_radius;
  d["cutout_size"] = py::make_tuple(f.cutout_size.width, f.cutout_size.height);
  return d;
}

py::array_t<double> AnglesArray(const HandPose& pose) {
  return py::array_t<double>(kNumDofs, pose.deg.data());
}

}  // namespace

void BindFrames(py::module_& m) {
  py::class_<FrameSource>(m, "FrameSource",
                          "A camera stream as handmatch run reads it: a video file, an image "
                          "pattern (%04d), a device (/dev/video0) or a GStreamer pipeline. "
                          "Iterating yields (frame, time): BGR uint8 (H, W, 3), or None for a "
                          "frame that cannot be decoded, and seconds from the start.")
      .def(py::init([](const std::string& spec, double fps, std::pair<int, int> max_size) {
             FrameSourceOptions o;
             o.fps = fps;
             o.max_size = {max_size.first, max_size.second};
             o.Check();
             return FrameSource(spec, o);
           }),
           py::arg("spec"), py::arg("fps") = 0.0, py::arg("max_size") = std::pair<int, int>{0, 0},
           "fps: for sources without a rate (0: the default); max_size (w, h): frames larger "
           "are scaled down, as handmatch run scales them to the database's image size")
      .def_property_readonly(
          "size",
          [](const FrameSource& s) { return py::make_tuple(s.size().width, s.size().height); })
      .def_property_readonly("fps", &FrameSource::fps)
      .def_property_readonly("end_reason", &FrameSource::end_reason)
      .def("__iter__", [](FrameSource& s) -> FrameSource& { return s; })
      .def("__next__", [](FrameSource& s) {
        cv::Mat frame;
        double time_s = 0;
        if (!s.Read(&frame, &time_s)) throw py::stop_iteration();
        return py::make_tuple(frame.empty() ? py::object(py::none()) : ArrayOf(frame), time_s);
      });

  m.def(
      "features",
      [](const py::array_t<uint8_t, py::array::c_style>& mask) {
        static const FeatureExtractor extractor;
        return FeaturesDict(extractor.Extract(MatOf(mask, "mask", 1)));
      },
      py::arg("mask"),
      "The silhouette features of a hand mask (uint8 (H, W), non-zero = hand), as the builder "
      "stores them and the matcher computes them: status, 3 proportions, 64 cell fractions.");

  m.def(
      "read_ground_truth",
      [](const std::string& path) {
        py::dict out;
        for (const auto& [frame, pose] : ReadGroundTruth(path))
          out[py::int_(frame)] = AnglesArray(pose);
        return out;
      },
      py::arg("path"),
      "A clip's or test-set clip's ground_truth.jsonl (handdb clip, handdb testset): "
      "{frame: float64 (21,) degrees}.");
}

}  // namespace handpose::python
