# isa-service on Debian 12: build with the project's own set-up script, install, run the
# service on the simulated plant with the installed sample configuration (DDS domain 0).
#   docker build -f docker/Dockerfile -t isa-service .
#   docker run --rm --name isa isa-service                     # the service
#   docker exec isa isactl list                                # a client in the same container
#   docker exec isa isactl --actuator 1 run claim enable activate "move --to-mm 30" hold
# With --network host, clients on the host's domain 0 see it too. The container stops the
# service cleanly on `docker stop` (SIGTERM: decelerate, hold, disable, exit 0).
FROM debian:12
COPY . /src
RUN bash /src/tools/setup.sh \
 && cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DISA_BUILD_TESTS=OFF -DISA_BUILD_BENCHMARKS=OFF \
 && cmake --build /build -j "$(nproc)" \
 && cmake --install /build \
 && rm -rf /build
CMD ["isa-service"]
