# Real-time building blocks of isa-service: lock-free hand-offs, an eventfd wake-up and the
# periodic loop. No DDS, no controller knowledge.
find_package(Threads REQUIRED)
isa_add_library(rt SOURCES src/wakeup.cpp src/latency_histogram.cpp src/realtime_setup.cpp
                src/periodic_loop.cpp
                LINK Threads::Threads)
