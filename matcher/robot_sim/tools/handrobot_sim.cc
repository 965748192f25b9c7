// handrobot-sim: a simulated Barrett BH8 hand on a pseudo-terminal.
//   handrobot-sim [--object] [--log FILE.jsonl] [--frames DIR] [--duration S] ...
//     prints the pseudo-terminal's path (/dev/pts/N) on its first line, then
//     speaks the BH8 serial protocol there until SIGINT/SIGTERM or --duration.
//   handrobot-sim report --log FILE.jsonl --estimate FILE.jsonl --cam0 V --cam1 V --frames DIR
//     compares the simulated fingers with the estimate and writes a PNG strip.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "handpose/core/cli_main.h"
#include "handpose/core/default_paths.h"
#include "handpose/eval/sim_report.h"
#include "handpose/robot_sim/barrett_serial_server.h"

namespace handpose::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop = true; }

struct SimArgs {
  std::string model = ModelsDir() + "/robots/barrett_bh8.xml";
  SimObject object;
  SimServerOptions server;
};

Action AddSimulator(CLI::App& app) {
  auto a = std::make_shared<SimArgs>();
  app.add_option("--model", a->model, "MJCF of the hand")->capture_default_str();
  app.add_flag("--object", a->object.present,
               "place a cylinder under the palm, between the fingers");
  app.add_option("--object-radius", a->object.radius_m, "metres")->capture_default_str();
  app.add_option("--object-mass", a->object.mass_kg, "kilograms")->capture_default_str();
  app.add_option("--lift-on-grasp", a->server.lift_on_grasp_m,
                 "once every finger holds the object, lift the hand this far (metres)");
  app.add_option("--log", a->server.log_path, "joint states and events, JSON lines");
  app.add_option("--log-every", a->server.log_every_s, "seconds between state rows")
      ->capture_default_str();
  app.add_option("--frames", a->server.frames_dir,
                 "write PNG frames of the scene into this folder");
  app.add_option("--frame-every", a->server.frame_every_s, "seconds between frames")
      ->capture_default_str();
  app.add_option("--link", a->server.link_path, "also make the line reachable as this symlink");
  app.add_option("--duration", a->server.duration_s,
                 "stop after this many seconds (0: on a signal)")
      ->capture_default_str();
  app.add_flag("--exit-on-hangup", a->server.exit_on_hangup, "stop when the host closes the line");
  return [a]() {
    BarrettSim sim(a->model, a->object);
    BarrettSerialServer serve(&sim, a->server);
    std::printf("%s\n", serve.pty_path().c_str());
    std::fflush(stdout);
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    const SimSummary s = serve.Run(g_stop);
    std::fprintf(stderr,
                 "handrobot-sim: %lld commands (%lld errors), %lld hangups, %lld frames%s; object "
                 "rose %.3f m\n",
                 s.commands, s.errors, s.hangups, s.frames, s.lifted ? ", lifted" : "",
                 s.object_rise_m);
    return kExitOk;
  };
}

Action AddReportCommand(CLI::App& app) {
  auto report = std::make_shared<ReportOptions>();
  CLI::App* rep = app.add_subcommand("report", "how the simulated hand followed the estimate");
  rep->add_option("--log", report->log_path, "handrobot-sim's log")->required();
  rep->add_option("--estimate", report->estimate_path, "handmatch run's results (.jsonl)")
      ->required();
  rep->add_option("--cam0", report->cam0, "the input video of camera 0")->required();
  rep->add_option("--cam1", report->cam1, "the input video of camera 1")->required();
  rep->add_option("--frames", report->frames_dir, "handrobot-sim's frames folder")->required();
  rep->add_option("--truth", report->truth_path,
                  "the clip's ground_truth.jsonl, to compare with the operator's true angles");
  rep->add_option("--out", report->strip_path, "the PNG strip")->required();
  report->mapping_path = DefaultMappingPath();
  rep->add_option("--mapping", report->mapping_path,
                  "the run's mapping (which human finger drives F1, F2, F3)")
      ->capture_default_str();
  rep->add_option("--columns", report->columns, "moments shown")->capture_default_str();
  return [report]() {
    std::printf("%s", WriteSimReport(*report).c_str());
    return kExitOk;
  };
}

}  // namespace
}  // namespace handpose::cli

int main(int argc, char** argv) {
  return handpose::cli::RunTool(
      "handrobot-sim", "handrobot-sim: a MuJoCo Barrett BH8 hand behind a pseudo-terminal",
      {handpose::cli::AddReportCommand}, argc, argv, handpose::cli::AddSimulator);
}
