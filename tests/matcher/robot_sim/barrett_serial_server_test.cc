// handrobot-sim's serial server (matcher/src/robot_sim) against the serial
// driver, over a real pseudo-terminal, with the MuJoCo hand stepping in real time
// on another thread.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <thread>

#include "handpose/robot/barrett_serial_link.h"
#include "handpose/robot_sim/barrett_serial_server.h"
#include "test_paths.h"

namespace handpose {
namespace {

const std::string kModel = std::string(HANDPOSE_MODELS_DIR) + "/robots/barrett_bh8.xml";

struct RunningSim {
  explicit RunningSim(const SimObject& object = {}, const SimServerOptions& options = {})
      : sim(kModel, object),
        server(&sim, options),
        thread([this] { summary = server.Run(stop); }) {}
  ~RunningSim() { Finish(); }
  void Finish() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  BarrettSim sim;
  BarrettSerialServer server;
  std::atomic<bool> stop{false};
  SimSummary summary;
  std::thread thread;
};

void Wait(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

// Driver options that retry quickly, for tests that take the hand away.
BarrettLinkOptions QuickRetry(const std::string& device) {
  BarrettLinkOptions o;
  o.device = device;
  o.retry_s = 0.2;
  return o;
}

// A host on the simulator's line, past its greeting; initialised unless told not to.
void Connect(const RunningSim& s, SerialPort* port, bool initialise = true) {
  port->Open(s.server.pty_path(), 9600);
  Wait(0.1);
  port->DiscardInput();
  if (initialise) {
    ASSERT_EQ(BarrettSerialLink::Exchange(port, "HI", 5).error, kErrNone);
  }
}

TEST(BarrettLinkSimTest, ProtocolEchoPromptAndErrors) {
  RunningSim s;
  SerialPort port;
  Connect(s, &port, false);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "1M 100", 2).error, kErrNotInitialised);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "HI", 5).error, kErrNone);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "XM 5", 2).error, kErrBadPrefix);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "2M 99999", 2).error, kErrOutOfRange);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "FGET Q", 2).error, kErrUnknownProperty);
  // Line noise inside a number is no number; a step must move, a position be reachable.
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, std::string("1M 100\0junk", 11), 2).error,
            kErrUnknownCommand);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "FSET DS -5", 2).error, kErrOutOfRange);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "FSET DS 0", 2).error, kErrOutOfRange);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "1FSET DP 99999", 2).error, kErrOutOfRange);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "2M 5000", 5).error, kErrNone);
  EXPECT_EQ(BarrettSerialLink::Exchange(&port, "SIC 300", 5).error, kErrNone);
  const BarrettReply p = BarrettSerialLink::Exchange(&port, "FGET P", 2);
  ASSERT_EQ(p.lines.size(), 1u);
  EXPECT_EQ(p.lines[0], "0 5000 0 300");  // M waits for the motor: the move is complete
  const BarrettReply one = BarrettSerialLink::Exchange(&port, "2FGET P", 2);
  EXPECT_EQ(one.lines, std::vector<std::string>{"5000"});
}

TEST(BarrettLinkSimTest, DriverFollowsTargetsAndSurvivesADrop) {
  auto s = std::make_unique<RunningSim>();
  BarrettSerialLink link(QuickRetry(s->server.pty_path()));
  RobotFrame f;
  f.command.counts = {6000, 7000, 8000, 1000};
  link.Publish(f);
  for (int i = 0; i < 100 && s->server.Snapshot().counts != f.command.counts; ++i) Wait(0.05);
  EXPECT_EQ(s->server.Snapshot().counts, f.command.counts);
  EXPECT_TRUE(link.connected());
  // The hand goes away: publishing must not block, and the link reports the drop.
  s.reset();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 50; ++i) {
    f.command.counts[kF1] = 6000 + 100 * i;
    link.Publish(f);
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.05);
  for (int i = 0; i < 40 && link.connected(); ++i) Wait(0.05);
  EXPECT_FALSE(link.connected());
  EXPECT_NE(link.Summary().find("1 link drops"), std::string::npos) << link.Summary();
}

TEST(BarrettLinkSimTest, HangupStopsMotion) {
  RunningSim s;
  {
    SerialPort port;
    Connect(s, &port);
    port.Write("GM 17500\r", 1);  // a full close takes about a second
    Wait(0.3);
  }  // the host hangs up mid-motion
  Wait(0.3);
  const int at_drop = s.server.Snapshot().counts[kF1];
  Wait(0.5);
  EXPECT_GT(at_drop, 1000);
  EXPECT_LT(at_drop, 17000);
  EXPECT_EQ(s.server.Snapshot().counts[kF1], at_drop);  // stopped, not finishing the move
}

TEST(BarrettLinkSimTest, ClosedFingersHoldTheCylinderWhenLifted) {
  SimObject object;
  object.present = true;
  SimServerOptions options;
  options.lift_on_grasp_m = 0.1;
  RunningSim s(object, options);
  SerialPort port;
  Connect(s, &port);
  BarrettSerialLink::Exchange(&port, "GC", 5);
  Wait(2.0);  // grip detected, then a 1 s lift
  s.Finish();
  EXPECT_TRUE(s.summary.lifted);
  EXPECT_GT(s.summary.object_rise_m, 0.04);  // carried up with the hand, not left behind
}

TEST(BarrettLinkSimTest, OpenCommandOpensTheFingers) {
  RunningSim s;
  SerialPort port;
  Connect(s, &port);
  BarrettSerialLink::Exchange(&port, "GM 12000", 5);
  EXPECT_GT(s.server.Snapshot().joints.fingers[0].inner_deg, 80);
  BarrettSerialLink::Exchange(&port, "GO", 5);
  Wait(0.2);
  for (int f = 0; f < kBarrettFingers; ++f)
    EXPECT_LT(s.server.Snapshot().joints.fingers[f].inner_deg, 6);
}

TEST(BarrettLinkSimTest, DriverReconnectsWhenTheHandComesBack) {
  SimServerOptions options;
  options.link_path = test::TempPath("bh8_link");
  auto s = std::make_unique<RunningSim>(SimObject{}, options);
  BarrettSerialLink link(QuickRetry(options.link_path));  // a stable name, as udev gives
  RobotFrame f;
  f.command.counts = {3000, 3000, 3000, 0};
  link.Publish(f);
  for (int i = 0; i < 100 && s->server.Snapshot().counts != f.command.counts; ++i) Wait(0.05);
  MotorCounts actual;
  EXPECT_TRUE(link.TakeReconnected(&actual));
  s.reset();  // the hand goes away ...
  link.Publish(f);
  for (int i = 0; i < 40 && link.connected(); ++i) Wait(0.05);
  EXPECT_FALSE(link.connected());
  s = std::make_unique<RunningSim>(SimObject{}, options);  // ... and comes back, homed at 0
  for (int i = 0; i < 60 && !link.connected(); ++i) Wait(0.05);
  ASSERT_TRUE(link.connected());
  ASSERT_TRUE(link.TakeReconnected(&actual));
  EXPECT_EQ(actual, (MotorCounts{0, 0, 0, 0}));  // read back, for the safety guard to start from
  f.command.counts = {5000, 5000, 5000, 0};
  link.Publish(f);
  for (int i = 0; i < 100 && s->server.Snapshot().counts != f.command.counts; ++i) Wait(0.05);
  EXPECT_EQ(s->server.Snapshot().counts, f.command.counts);
}

}  // namespace
}  // namespace handpose

namespace handpose {
namespace {

TEST(BarrettLinkSimTest, SpreadTurnsBothFingersAndTLetsTheFingersGoLimp) {
  RunningSim s;
  SerialPort port;
  Connect(s, &port);
  BarrettSerialLink::Exchange(&port, "SM 1575", 5);
  EXPECT_NEAR(s.server.Snapshot().joints.spread_deg, 90, 1.0);
  BarrettSerialLink::Exchange(&port, "GM 2000", 5);
  const double held = s.server.Snapshot().joints.fingers[0].inner_deg;
  EXPECT_NEAR(held, InnerDegFromCounts(2000), 2.0);
  BarrettSerialLink::Exchange(&port, "GT", 2);
  Wait(1.0);
  // Palm down, a limp finger swings down under its own weight.
  EXPECT_GT(s.server.Snapshot().joints.fingers[0].inner_deg, held + 20);
  BarrettSerialLink::Exchange(&port, "GM 2000", 5);
  Wait(0.3);
  EXPECT_NEAR(s.server.Snapshot().joints.fingers[0].inner_deg, held, 2.0);
}

}  // namespace
}  // namespace handpose

namespace handpose {
namespace {

TEST(BarrettLinkSimTest, LineNoiseGetsErrorsNotAStuckHand) {
  RunningSim s;
  SerialPort port;
  Connect(s, &port);
  std::mt19937 rng(7);
  for (int burst = 0; burst < 20; ++burst) {
    std::string noise;
    for (int i = 0; i < 300; ++i) {
      char c = static_cast<char>(std::uniform_int_distribution<int>(1, 255)(rng));
      if (c == '\r') c = 'x';
      noise += c;
    }
    port.Write(noise + "\r", 1);
    const std::string reply = port.ReadUntil(kBarrettPrompt, 2);
    EXPECT_NE(reply.find("ERR "), std::string::npos);
  }
  const BarrettReply p = BarrettSerialLink::Exchange(&port, "FGET P", 2);
  EXPECT_EQ(p.error, kErrNone);
  EXPECT_EQ(p.lines, std::vector<std::string>{"0 0 0 0"});
}

}  // namespace
}  // namespace handpose

namespace handpose {
namespace {

// The MJCF and the kinematics the driver maps with must describe one hand:
// every simulated fingertip where eq. 19 puts it, from the simulated joints.
TEST(BarrettLinkSimTest, SimulatedFingertipsAreWhereEquation19PutsThem) {
  RunningSim s;
  SerialPort port;
  Connect(s, &port);
  for (const char* move : {"GM 0", "1M 4000", "2M 9000", "3M 15000", "SM 1050", "SM 3150"}) {
    ASSERT_EQ(BarrettSerialLink::Exchange(&port, move, 5).error, kErrNone);
    Wait(0.2);
    const SimSnapshot snap = s.server.Snapshot();
    for (int f = 0; f < kBarrettFingers; ++f) {
      const FingerJoints& j = snap.joints.fingers[f];
      const Eigen::Vector3d local = FingertipPosition(0, j.inner_deg, j.outer_deg);
      const double dir = FingerDirectionDeg(f, snap.joints.spread_deg) * 3.14159265358979 / 180;
      const Eigen::Vector2d base = FingerBaseMm(f);
      const Eigen::Vector3d expected(base.x() + std::cos(dir) * local.x(),
                                     base.y() + std::sin(dir) * local.x(), local.z());
      EXPECT_LT((snap.tips_mm[f] - expected).norm(), 1.0)
          << move << " finger " << f + 1 << ": simulated " << snap.tips_mm[f].transpose()
          << ", eq. 19 " << expected.transpose();
    }
  }
}

}  // namespace
}  // namespace handpose
