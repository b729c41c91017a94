#pragma once
// The loop's time base: the wall clock (steady, for a real robot and the DDS
// mode), or a simulated clock that jumps to each next period at once (a
// simulated robot tracking a plan file as fast as the machine allows).

#include <chrono>

namespace vsplan::robot {

class LoopClock {
 public:
  virtual ~LoopClock() = default;
  virtual double NowS() const = 0;             // seconds since the clock started
  virtual void SleepUntil(double time_s) = 0;  // returns at or after time_s
};

class SteadyClock : public LoopClock {
 public:
  SteadyClock() : start_(std::chrono::steady_clock::now()) {}
  double NowS() const override;
  void SleepUntil(double time_s) override;

 private:
  std::chrono::steady_clock::time_point start_;
};

class SimulatedClock : public LoopClock {
 public:
  double NowS() const override { return now_s_; }
  void SleepUntil(double time_s) override {
    if (time_s > now_s_) now_s_ = time_s;
  }

 private:
  double now_s_ = 0.0;
};

}  // namespace vsplan::robot
