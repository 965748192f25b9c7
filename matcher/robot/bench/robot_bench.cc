// The robot side per frame and over the line, single thread.
//   build/bin/bench_robot [--benchmark_repetitions=3]
// Per frame: the two mappings (forward kinematics included) and the safety guard,
// against the frame budget they share with the estimator (~1 ms at 1,000 fps).
// Over the line: one FGET P round trip to handrobot-sim's pseudo-terminal paced at
// 9600 and at 115200 baud, and unpaced (the pty's own speed, the baseline), so the
// figures read as the cost of the baud rate the driver honours.
#include <benchmark/benchmark.h>

#include <atomic>
#include <random>
#include <thread>

#include "handpose/core/default_paths.h"
#include "handpose/robot/barrett_serial_link.h"
#include "handpose/robot/hand_to_barrett.h"
#include "handpose/robot/safety_guard.h"
#include "handpose/robot_sim/barrett_serial_server.h"

namespace handpose {
namespace {

std::vector<HandPose> Poses() {
  std::mt19937 rng(5);
  std::vector<HandPose> poses(256);
  for (HandPose& p : poses) {
    for (int d = 0; d < kNumDofs; ++d) {
      p.deg[d] =
          std::uniform_real_distribution<double>(DofTable()[d].min_deg, DofTable()[d].max_deg)(rng);
    }
  }
  return poses;
}

void Map(benchmark::State& state, const char* file) {
  const HandModel model = HandModel::Load(DefaultMeshPath());
  const BarrettMapping mapping = BarrettMapping::Load(ModelsDir() + "/robots/" + file);
  const HandToBarrett map(mapping, model, Handedness::kRight);
  const auto poses = Poses();
  size_t i = 0;
  for (auto _ : state) {
    const HandPose& p = poses[i++ % poses.size()];
    benchmark::DoNotOptimize(map.Map(p, model.JointPositions(p, Handedness::kRight)));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(Map, fingertip, "bh8_fingertip.yaml")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Map, direct, "bh8_direct.yaml")->Unit(benchmark::kMicrosecond);

void BM_SafetyGuard(benchmark::State& state) {
  SafetyGuard guard{BarrettMapping{}};
  double t = 0;
  int q = 0;
  for (auto _ : state) {
    t += 1.0 / 30;
    q = (q + 997) % 17500;
    benchmark::DoNotOptimize(guard.Step(t, q % 7 != 0, 0.8, {q, q, q, q % 3150}));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SafetyGuard)->Unit(benchmark::kMicrosecond);

// arg 0: unpaced; otherwise the baud rate the exchange is paced to, as the driver does.
void BM_LineRoundTrip(benchmark::State& state) {
  BarrettSim sim(ModelsDir() + "/robots/barrett_bh8.xml", SimObject{});
  BarrettSerialServer server(&sim, SimServerOptions{});
  std::atomic<bool> stop{false};
  std::thread thread([&] { server.Run(stop); });
  SerialPort port;
  port.Open(server.pty_path(), 115200);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  port.DiscardInput();
  const int baud = static_cast<int>(state.range(0));
  const std::string command = "FGET P";
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(BarrettSerialLink::Exchange(&port, command, 2));
    if (baud > 0) {
      const double bytes = 2.0 * (command.size() + 2) + 16 + kBarrettPrompt.size();
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                std::chrono::duration<double>(bytes * 10 / baud)));
    }
  }
  state.SetItemsProcessed(state.iterations());
  port.Close();
  stop = true;
  thread.join();
}
BENCHMARK(BM_LineRoundTrip)
    ->Arg(0)
    ->Arg(115200)
    ->Arg(9600)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace handpose

BENCHMARK_MAIN();
