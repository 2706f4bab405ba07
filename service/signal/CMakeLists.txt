# isa::signal: analysis of sampled responses (step metrics and the instability criterion, the
# streaming sine fit, -3 dB / phase crossings of a sweep). A leaf: it depends on nothing of
# ours, so clients, the service's motion code and the study share it without pulling in the
# plant or the controllers.
isa_add_library(signal
  SOURCES src/step_metrics.cpp src/frequency_response.cpp src/frequency_response_fit.cpp)
