// The simulator's one scenario (internal): once the fingers hold the object,
// lift the hand, so a test can tell a grip that holds from one that does not.
#pragma once

#include "handpose/robot_sim/barrett_sim.h"

namespace handpose::internal {

class LiftOnGrasp {
 public:
  explicit LiftOnGrasp(double lift_m) : lift_m_(lift_m) {}
  // One step of the simulation; true when the lift starts now. Held: the
  // object pinched between F3 and one of F1, F2, with two finger motors
  // stopped blocked against it, for 0.3 s.
  bool Step(BarrettSim* sim) {
    if (lift_m_ <= 0 || lifted_) return false;
    const auto touch = sim->FingerContacts();
    int stalled = 0;
    for (int f = 0; f < kBarrettFingers; ++f) stalled += sim->motor(f).stalled ? 1 : 0;
    const bool gripping = stalled >= 2 && touch[kF3] && (touch[kF1] || touch[kF2]);
    grip_since_ = gripping ? (grip_since_ < 0 ? sim->time() : grip_since_) : -1;
    if (grip_since_ < 0 || sim->time() - grip_since_ < 0.3) return false;
    sim->Lift(lift_m_, 1.0);
    lifted_ = true;
    return true;
  }

 private:
  double lift_m_;
  double grip_since_ = -1;  // sim time the object has been gripped since (< 0: not)
  bool lifted_ = false;
};

}  // namespace handpose::internal
