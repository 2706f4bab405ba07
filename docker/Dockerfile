# isa-service on Debian 12: build with the project's own set-up script, install, run.
#   docker build -f docker/Dockerfile -t isa-service .
#   docker run --rm isa-service            # the plant demo (the service arrives later)
FROM debian:12
COPY . /src
RUN bash /src/tools/setup.sh \
 && cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DISA_BUILD_TESTS=OFF -DISA_BUILD_BENCHMARKS=OFF \
 && cmake --build /build -j "$(nproc)" \
 && cmake --install /build \
 && rm -rf /build
CMD ["isa-plant-demo"]
