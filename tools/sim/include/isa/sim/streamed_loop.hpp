// The service's closed loop on the simulated plant, driven by a planned setpoint stream: how
// isa-sim's runner and the control tests run it. The loop closes at the start (HOLD, then
// ACTIVE), each period's setpoint is sent one period ahead (so the interpolator hands the
// planned value over exactly, setpoint_interpolator.hpp), and after each period the plant is
// brought to its end, for its true state (the loop's next read finds the period done:
// catch-up is the backend's, nothing is left to integrate). Not real-time.
#pragma once

#include <cstdint>
#include <functional>

#include "isa/loop/closed_loop.hpp"
#include "isa/motion/setpoint_interpolator.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::sim {

class StreamedLoop {
 public:
  // The setpoint that applies at loop time `time_ns`.
  using SetpointAt = std::function<motion::TimedSetpoint(std::int64_t time_ns)>;

  // Activates `plant` (the loop's backend); both must outlive this.
  StreamedLoop(plant::SimulatedPlant& plant, loop::ClosedLoop& loop, SetpointAt setpoint_at);

  // Period `i` (from 0, in order): the loop's sample; the plant is then at the period's end.
  const loop::LoopSample& step(long i);
  std::int64_t period_ns() const { return period_ns_; }

 private:
  plant::SimulatedPlant& plant_;
  loop::ClosedLoop& loop_;
  SetpointAt setpoint_at_;
  std::int64_t period_ns_;
};

}  // namespace isa::sim
