#include "isa/sim/streamed_loop.hpp"

#include <cmath>
#include <utility>

namespace isa::sim {

StreamedLoop::StreamedLoop(plant::SimulatedPlant& plant, loop::ClosedLoop& loop,
                           SetpointAt setpoint_at)
    : plant_(plant),
      loop_(loop),
      setpoint_at_(std::move(setpoint_at)),
      period_ns_(std::llround(plant.control_period_s() * 1e9)) {
  plant_.activate();
  loop_.inbox().try_push(loop::ModeCommand{service::State::kHold, 1, 0.0});
  loop_.inbox().try_push(loop::ModeCommand{service::State::kActive, 2, 0.0});
  loop_.inbox().try_push(loop::SetpointCommand{setpoint_at_(0), 0});
}

const loop::LoopSample& StreamedLoop::step(long i) {
  const std::int64_t now_ns = i * period_ns_;
  loop_.inbox().try_push(loop::SetpointCommand{setpoint_at_(now_ns + period_ns_), now_ns});
  rt::CycleInfo cycle;
  cycle.cycle = static_cast<std::uint64_t>(i);
  cycle.scheduled_ns = now_ns;
  const loop::LoopSample& sample = loop_.step(cycle);
  plant_.advance();
  return sample;
}

}  // namespace isa::sim
